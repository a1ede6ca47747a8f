# Fuzz smoke run in the normal test command (included from tests/CMakeLists.txt):
# when clang with libFuzzer is installed, the test compiles the INI harness
# into the build dir and fuzzes it for TDV_FUZZ_SMOKE_SECONDS on the shipped
# corpus; any crash or sanitizer report fails it.  Without libFuzzer the test
# reports itself skipped.
find_program(TDV_CLANG NAMES clang)
set(TDV_FUZZ_SMOKE_SECONDS 20 CACHE STRING "Length of the fuzz smoke run in the tests (s)")
string(REPLACE ";" "|" tdv_inih_libs "${INIH_LINK_LIBRARIES}")
add_test(NAME "fuzz: ini smoke"
         COMMAND ${CMAKE_COMMAND} -DCLANG=${TDV_CLANG} -DOUT=${CMAKE_BINARY_DIR}/fuzz_smoke
                 -DSECONDS=${TDV_FUZZ_SMOKE_SECONDS} -DINIH_LIBS=${tdv_inih_libs}
                 -P ${CMAKE_SOURCE_DIR}/tests/fuzz/smoke_run.cmake)
set_tests_properties("fuzz: ini smoke" PROPERTIES TIMEOUT 180
                     SKIP_REGULAR_EXPRESSION "fuzz smoke skipped")
