# Tests of sphdrp/acoustics (the duct solver, issue 4), one executable per header.
foreach(t duct_config duct_scene duct_operator duct_solver prediction duct_report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.cpp)
    sphdrp_add_test(sphdrp_${t}_test SOURCES ${t}_test.cpp LIBS sphdrp::acoustics)
    target_include_directories(sphdrp_${t}_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  endif()
endforeach()
# `sphdrp duct` as a subprocess: outputs, and the one-line errors that leave no output.
if(TARGET sphdrp AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/duct_cli_test.cpp)
  sphdrp_add_test(sphdrp_duct_cli_test SOURCES duct_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
  target_include_directories(sphdrp_duct_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(sphdrp_duct_cli_test PRIVATE SPHDRP_CLI="$<TARGET_FILE:sphdrp>")
  add_dependencies(sphdrp_duct_cli_test sphdrp)
endif()
