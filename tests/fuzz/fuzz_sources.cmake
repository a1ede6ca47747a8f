# Shared by the fuzz preset (fuzz/CMakeLists.txt) and the smoke run of the
# test command (smoke.cmake, smoke_run.cmake): the core sources each harness
# needs and the flags every fuzz build uses.  A harness fuzzing another
# parser adds that parser's sources here.
set(TDV_FUZZ_CORE_SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/common/ini.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/common/status.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/io/scene.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/io/sweep.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/cases/kite.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/cases/expected.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/dynamics/t1.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/dynamics/elastic.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/dynamics/elastic_cells.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/mesh/mesh.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/mesh/mesh_check.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/dynamics/fields.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/mesh/voronoi.c)
set(TDV_FUZZ_HARNESS ${CMAKE_CURRENT_LIST_DIR}/fuzz_ini.c)
set(TDV_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g -O1)
set(TDV_FUZZ_INCLUDES ${CMAKE_CURRENT_LIST_DIR}/../../core_c/include ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src/common)
