# The C11 core, in layers (each folder of src/ one layer, README "Layout"):
#   tdv_common     status codes, INI reading, allocation and fault injection,
#                  version, the T1 threshold of LTC shape space
#   tdv_meanfield  the mean-field model (src/meanfield); links tdv_common only
#   tdv_core       the tension triangulation: mesh and geometry (src/mesh),
#                  dynamics (src/dynamics), initial conditions (src/init), file
#                  formats, pictures and sweep files (src/io), hand-built cases
#                  (src/cases), the reports of finished sweeps (src/report);
#                  links tdv_meanfield for eq:total-CE and the reports' models
#   tdv_geom_cgal  the geometry table filled from the CGAL bridge (geom_cgal/)
#   tdv_oracle     exact GMP-rational predicate signs (oracle/): tests, bench
#   tdv_bench      the benchmarks of `tdv bench` (bench/)
#   tdv            the program (app/)
set(TDV_INTERNAL_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/src/common)

# The revision goes into every output header (DESIGN §6 rule 7): taken at
# every build by revision.cmake, which rewrites revision.c only when it
# changed.
set(TDV_REVISION_C ${CMAKE_CURRENT_BINARY_DIR}/revision.c)
add_custom_target(tdv_revision
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${TDV_REVISION_C}
                          -P ${CMAKE_CURRENT_SOURCE_DIR}/revision.cmake
                  BYPRODUCTS ${TDV_REVISION_C} VERBATIM)

file(GLOB TDV_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/common/*.c)
add_library(tdv_common STATIC ${TDV_COMMON_SOURCES} ${TDV_REVISION_C})
add_dependencies(tdv_common tdv_revision)
target_include_directories(tdv_common PUBLIC include PRIVATE ${TDV_INTERNAL_INCLUDES})
target_compile_options(tdv_common PRIVATE ${TDV_WARNINGS})
target_compile_definitions(tdv_common PRIVATE TDV_VERSION_TEXT="${PROJECT_VERSION}")
target_link_libraries(tdv_common PUBLIC PkgConfig::INIH m)

file(GLOB TDV_MEANFIELD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/meanfield/*.c)
add_library(tdv_meanfield STATIC ${TDV_MEANFIELD_SOURCES})
target_include_directories(tdv_meanfield PRIVATE ${TDV_INTERNAL_INCLUDES})
target_compile_options(tdv_meanfield PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv_meanfield PUBLIC tdv_common PkgConfig::GSL)

set(TDV_CORE_LAYERS mesh dynamics init io cases report)
set(TDV_CORE_SOURCES "")
foreach(layer ${TDV_CORE_LAYERS})
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/*.c)
  list(APPEND TDV_CORE_SOURCES ${layer_sources})
endforeach()
add_library(tdv_core STATIC ${TDV_CORE_SOURCES})
target_include_directories(tdv_core PRIVATE ${TDV_INTERNAL_INCLUDES})
target_compile_options(tdv_core PRIVATE ${TDV_WARNINGS})
if(TDV_MESH_CHECK)
  target_compile_definitions(tdv_core PUBLIC TDV_MESH_CHECK=1)
endif()
target_link_libraries(tdv_core PUBLIC tdv_common tdv_meanfield PkgConfig::GSL PkgConfig::CAIRO)

# The geometric traits filled from the bridge; the only core code that sees tdvcg.h.
add_library(tdv_geom_cgal STATIC geom_cgal/geom_cgal.c)
target_include_directories(tdv_geom_cgal PRIVATE ${TDV_INTERNAL_INCLUDES})
target_compile_options(tdv_geom_cgal PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv_geom_cgal PUBLIC tdv_common PRIVATE tdvcg)

# Exact GMP-rational predicate signs, independent of CGAL: tests and `tdv bench`.
add_library(tdv_oracle STATIC oracle/oracle_gmp.c)
target_include_directories(tdv_oracle PUBLIC oracle)
target_compile_options(tdv_oracle PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv_oracle PUBLIC gmp m)

# What the subcommands and the benchmarks share: exit codes, reports, the
# arguments of the scene commands, output folders.
add_library(tdv_app_support STATIC app/app_support.c)
target_include_directories(tdv_app_support PUBLIC app)
target_compile_options(tdv_app_support PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv_app_support PUBLIC tdv_common)

# The benchmarks of `tdv bench`: a library, so that a test can run them
# (quick) without the program.  They time the geometry table against the
# oracle.
file(GLOB TDV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.c)
add_library(tdv_bench STATIC ${TDV_BENCH_SOURCES})
target_include_directories(tdv_bench PUBLIC bench)
target_compile_options(tdv_bench PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv_bench PUBLIC tdv_app_support tdv_geom_cgal tdv_oracle tdv_core
                      tdv_meanfield PRIVATE tdvcg)

# The command-line program: app/tdv.c dispatches to app/cmd_<name>.c.  tdv.c
# is the only caller of exit().
file(GLOB TDV_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/cmd_*.c
     ${CMAKE_CURRENT_SOURCE_DIR}/app/sweep_*.c ${CMAKE_CURRENT_SOURCE_DIR}/app/run_series.c)
add_executable(tdv app/tdv.c ${TDV_APP_SOURCES})
target_compile_options(tdv PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv PRIVATE tdv_bench tdv_app_support tdv_geom_cgal tdv_oracle tdv_core
                      tdv_meanfield)
set_target_properties(tdv PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
