# Script mode (cmake -P), run after each test executable is linked: lists its GoogleTest tests
# and writes a CTest file with one test per test suite (`Suite` or `Instance/Suite`, run as
# `EXE --gtest_filter=Suite.*`).
#
# One CTest test per suite instead of one per TEST: each process of a sanitized test executable
# costs about 0.1 CPU s to start and stop (shadow memory, leak check at exit), and there are
# about six times as many TESTs as suites (AllBuiltins/KernelProperties alone has 210). A failing
# suite's output names the failing TEST, and any one TEST runs with `EXE --gtest_filter=...`.
#
# Inputs: -D EXE=<test executable> -D OUT=<CTest file to write> -D LABEL=<CTest label>
#         -D WORKDIR=<working directory of the tests>
#         -D COSTS=<file of "Suite seconds" lines> (optional): the suites that run longest, as
#           CTest COST, so that `ctest -j` starts them first and does not end on one of them
#           while the other cores idle (a new build has no timing history of its own; once
#           ctest has run, its measured times take over).
execute_process(COMMAND "${EXE}" --gtest_list_tests OUTPUT_VARIABLE listing ERROR_VARIABLE errors
                RESULT_VARIABLE status TIMEOUT 60)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${EXE} --gtest_list_tests failed (${status}): ${errors}")
endif()
set(cost_of "")
if(COSTS AND EXISTS "${COSTS}")
  file(STRINGS "${COSTS}" cost_lines REGEX "^[^#]")
  foreach(cost_line IN LISTS cost_lines)
    if(cost_line MATCHES "^([^ ]+) +([0-9.]+)$")
      set("cost_of_${CMAKE_MATCH_1}" "${CMAKE_MATCH_2}")
    endif()
  endforeach()
endif()
string(REPLACE "\n" ";" lines "${listing}")
set(body "")
set(count 0)
foreach(line IN LISTS lines)
  # A suite line starts in column 0 and ends with '.' (typed suites add "  # TypeParam = ...").
  if(line MATCHES "^([^ #][^ ]*)\\.( .*)?$")
    set(suite "${CMAKE_MATCH_1}")
    set(cost "")
    if(DEFINED "cost_of_${suite}")
      set(cost " COST ${cost_of_${suite}}")
    endif()
    string(APPEND body "add_test([==[${suite}]==] [==[${EXE}]==] [==[--gtest_filter=${suite}.*]==])\n"
                       "set_tests_properties([==[${suite}]==] PROPERTIES LABELS [==[${LABEL}]==]"
                       " WORKING_DIRECTORY [==[${WORKDIR}]==]${cost})\n")
    math(EXPR count "${count} + 1")
  endif()
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "${EXE} lists no test suite")
endif()
file(WRITE "${OUT}" "${body}")
