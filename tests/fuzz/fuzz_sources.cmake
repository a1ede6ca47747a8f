# Shared by the fuzz preset (fuzz/CMakeLists.txt) and the smoke runs of the
# test command (smoke.cmake, smoke_run.cmake): the harnesses, the sources
# each needs, and the flags every fuzz build uses.  A harness for another
# parser adds its name to TDV_FUZZ_TARGETS and its sources here, its seed
# inputs in corpus_<name>/ (corpus/ for ini).
set(tdv_src ${CMAKE_CURRENT_LIST_DIR}/../../core_c/src)
set(TDV_FUZZ_TARGETS ini mesh series)
# The mesh, its checks and its fields: what both the ini (kites) and the
# mesh harness link.
set(tdv_fuzz_mesh_sources
    ${tdv_src}/mesh/mesh.c
    ${tdv_src}/mesh/mesh_check.c
    ${tdv_src}/mesh/mesh_exchange.c
    ${tdv_src}/dynamics/fields.c
    ${tdv_src}/mesh/voronoi.c)
set(TDV_FUZZ_ini_SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/fuzz_ini.c
    ${tdv_src}/common/ini.c
    ${tdv_src}/common/status.c
    ${tdv_src}/io/scene.c
    ${tdv_src}/io/sweep.c
    ${tdv_src}/cases/kite.c
    ${tdv_src}/cases/expected.c
    ${tdv_src}/dynamics/t1.c
    ${tdv_src}/dynamics/elastic.c
    ${tdv_src}/dynamics/elastic_cells.c
    ${tdv_fuzz_mesh_sources})
set(TDV_FUZZ_mesh_SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/fuzz_mesh.c
    ${tdv_src}/io/mesh_io.c
    ${tdv_src}/common/file.c
    ${tdv_src}/common/ini.c
    ${tdv_src}/common/status.c
    ${tdv_fuzz_mesh_sources})
set(TDV_FUZZ_series_SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/fuzz_series.c
    ${CMAKE_CURRENT_LIST_DIR}/../../core_c/app/run_series.c
    ${tdv_src}/common/ini.c
    ${tdv_src}/common/status.c)
set(TDV_FUZZ_ini_CORPUS ${CMAKE_CURRENT_LIST_DIR}/corpus)
set(TDV_FUZZ_mesh_CORPUS ${CMAKE_CURRENT_LIST_DIR}/corpus_mesh)
set(TDV_FUZZ_series_CORPUS ${CMAKE_CURRENT_LIST_DIR}/corpus_series)
set(TDV_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g -O1)
set(TDV_FUZZ_INCLUDES ${CMAKE_CURRENT_LIST_DIR}/../../core_c/include
    ${tdv_src}/common ${CMAKE_CURRENT_LIST_DIR}/../../core_c/app)
