# cmake -P script behind the "fuzz: TARGET smoke" tests (see smoke.cmake).
# In: TARGET (ini, mesh, series), CLANG (may be NOTFOUND), OUT (scratch
# dir), SECONDS, INIH_LIBS ('|'-separated).
include(${CMAKE_CURRENT_LIST_DIR}/fuzz_sources.cmake)
string(REPLACE "|" ";" inih_libs "${INIH_LIBS}")
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT}/corpus)

if(NOT CLANG)
  message("fuzz smoke skipped: no clang")
  return()
endif()
# libFuzzer is a separate runtime: probe it with an empty target first, so a
# missing runtime skips while a harness that does not compile fails.
file(WRITE ${OUT}/probe.c
     "#include <stddef.h>\n#include <stdint.h>\n"
     "int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n")
execute_process(COMMAND ${CLANG} ${TDV_FUZZ_FLAGS} ${OUT}/probe.c -o ${OUT}/probe
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 0)
  message("fuzz smoke skipped: ${CLANG} cannot link -fsanitize=fuzzer")
  return()
endif()

set(includes "")
foreach(dir ${TDV_FUZZ_INCLUDES})
  list(APPEND includes -I${dir})
endforeach()
execute_process(COMMAND ${CLANG} -std=c11 -Wall -Wextra -Werror -Wpedantic -Wshadow
                        -ffp-contract=off ${TDV_FUZZ_FLAGS} ${includes}
                        ${TDV_FUZZ_${TARGET}_SOURCES} ${inih_libs} -lm
                        -o ${OUT}/fuzz_${TARGET}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzz smoke: the ${TARGET} harness does not compile")
endif()

# New inputs go to the scratch corpus (first dir), never into the source tree;
# a fixed -seed makes the run repeatable up to its time limit.
set(dict "")
if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/fuzz_${TARGET}.dict)
  set(dict -dict=${CMAKE_CURRENT_LIST_DIR}/fuzz_${TARGET}.dict)
endif()
execute_process(COMMAND ${OUT}/fuzz_${TARGET} -max_total_time=${SECONDS} -seed=1 -timeout=10
                        -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 ${dict}
                        -artifact_prefix=${OUT}/ ${OUT}/corpus ${TDV_FUZZ_${TARGET}_CORPUS}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzz smoke: libFuzzer exit ${rc}; crashing input in ${OUT}/")
endif()
