# The Python package `sphdrp`: the extension module sphdrp._core (pybind11 from Debian) over
# sphdrp::api, assembled with the pure-Python package in <build>/python/sphdrp/ so that one
# directory on sys.path (written into a .pth file by scripts/install_python_path.sh) makes
# `import sphdrp` work under /usr/bin/python3.
#
# The .py files are symbolic links to python/sphdrp/*.py, so edits to the pure-Python part
# take effect without a rebuild (a new file needs a re-configure, which the glob triggers).

# Debian's interpreter: the one whose dist-packages hold numpy and matplotlib
# (the python3 first on PATH may be another one). Overridable by -DPython_EXECUTABLE.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python_FOUND)
  message(WARNING "sphdrp: Python development files not found; the Python module is not built")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "sphdrp: pybind11 not found (Debian: pybind11-dev); the Python module is not built")
  return()
endif()
if(NOT TARGET sphdrp::api)
  message(WARNING "sphdrp: sphdrp::api is not defined yet; the Python module is not built")
  return()
endif()

set(SPHDRP_PY_DIR ${CMAKE_CURRENT_BINARY_DIR})

# NO_EXTRAS: no link-time optimisation (it doubles the link time on 2 cores for no gain here).
pybind11_add_module(sphdrp_python MODULE NO_EXTRAS src/module.cpp src/commands.cpp src/convert.cpp src/kernel.cpp)
set_target_properties(sphdrp_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${SPHDRP_PY_DIR}/sphdrp
  CXX_VISIBILITY_PRESET hidden)
target_compile_features(sphdrp_python PRIVATE cxx_std_20)
# sphdrp::api turns option sets into result documents (shared with the command line);
# sphdrp::core gives the Kernel class bound directly. Both are static and PIC.
target_link_libraries(sphdrp_python PRIVATE sphdrp::api sphdrp::core fmt::fmt sphdrp_warnings)
foreach(area design acoustics)
  if(TARGET sphdrp::${area})
    target_link_libraries(sphdrp_python PRIVATE sphdrp::${area})
    string(TOUPPER ${area} AREA)
    target_compile_definitions(sphdrp_python PRIVATE SPHDRP_HAVE_${AREA}=1)
  endif()
endforeach()
# pybind11's headers are most of each binding file's compile time: parse them once (not needed
# when a unity build compiles the module as one batch, scripts/build.sh).
if(NOT CMAKE_UNITY_BUILD OR NOT CMAKE_UNITY_BUILD_BATCH_SIZE EQUAL 0)
  target_precompile_headers(sphdrp_python PRIVATE <pybind11/pybind11.h> <pybind11/numpy.h> <pybind11/stl.h>)
endif()
# pybind11's headers trip -Wshadow and -Wconversion; they are not ours to fix.
target_compile_options(sphdrp_python PRIVATE -Wno-shadow -Wno-conversion)

# The pure-Python part, linked next to the extension.
file(GLOB SPHDRP_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sphdrp/*.py)
file(MAKE_DIRECTORY ${SPHDRP_PY_DIR}/sphdrp)
foreach(src ${SPHDRP_PY_SOURCES})
  get_filename_component(fname ${src} NAME)
  file(CREATE_LINK ${src} ${SPHDRP_PY_DIR}/sphdrp/${fname} SYMBOLIC)
endforeach()

# Where the command line and the repository are, for the tests and the figure scripts.
if(TARGET sphdrp)
  set(SPHDRP_CLI_PATH "$<TARGET_FILE:sphdrp>")
else()
  set(SPHDRP_CLI_PATH "")
endif()
file(GENERATE OUTPUT ${SPHDRP_PY_DIR}/sphdrp/_build_info.py CONTENT
"\"\"\"Written by CMake (python/CMakeLists.txt): where this build lives.\"\"\"
CLI = \"${SPHDRP_CLI_PATH}\"
SOURCE_DIR = \"${PROJECT_SOURCE_DIR}\"
BUILD_DIR = \"${PROJECT_BINARY_DIR}\"
")
