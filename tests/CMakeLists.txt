include(GoogleTest)

# sphdrp_add_test(NAME SOURCES... [LIBS libs...]): one GoogleTest executable, its tests
# registered with CTest under the label of its folder.
function(sphdrp_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE sphdrp::core GTest::gtest GTest::gtest_main fmt::fmt sphdrp_warnings ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    SPHDRP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPHDRP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  # NO_PRETTY_VALUES: the suites name their parameters (INSTANTIATE_TEST_SUITE_P name generators),
  # so the CTest name needs no "# GetParam() = 24-byte object <...>" dump appended.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES LABELS unit)
endfunction()

foreach(area kernels lattice dispersion design acoustics plan apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
