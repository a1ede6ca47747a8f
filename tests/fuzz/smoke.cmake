# Fuzz smoke runs in the normal test command (included from tests/CMakeLists.txt):
# when clang with libFuzzer is installed, each test compiles one harness
# (ini, mesh, series) into the build dir and fuzzes it for
# TDV_FUZZ_SMOKE_SECONDS on its shipped corpus; any crash or sanitizer
# report fails it.  Without libFuzzer the tests report themselves skipped.
find_program(TDV_CLANG NAMES clang)
set(TDV_FUZZ_SMOKE_SECONDS 20 CACHE STRING "Length of each fuzz smoke run in the tests (s)")
string(REPLACE ";" "|" tdv_inih_libs "${INIH_LINK_LIBRARIES}")
foreach(target ini mesh series)
  add_test(NAME "fuzz: ${target} smoke"
           COMMAND ${CMAKE_COMMAND} -DTARGET=${target} -DCLANG=${TDV_CLANG}
                   -DOUT=${CMAKE_BINARY_DIR}/fuzz_smoke_${target}
                   -DSECONDS=${TDV_FUZZ_SMOKE_SECONDS} -DINIH_LIBS=${tdv_inih_libs}
                   -P ${CMAKE_SOURCE_DIR}/tests/fuzz/smoke_run.cmake)
  set_tests_properties("fuzz: ${target} smoke" PROPERTIES TIMEOUT 180
                       SKIP_REGULAR_EXPRESSION "fuzz smoke skipped")
endforeach()
