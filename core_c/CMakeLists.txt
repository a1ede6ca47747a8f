# tdv_core: the C11 dynamics core.  Sources are every src/*.c, one module each.
file(GLOB TDV_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(tdv_core STATIC ${TDV_CORE_SOURCES})
target_include_directories(tdv_core PUBLIC include PRIVATE src)
target_compile_options(tdv_core PRIVATE ${TDV_WARNINGS})
target_compile_definitions(tdv_core PRIVATE TDV_GIT_REVISION="${TDV_GIT_REVISION}")
if(TDV_MESH_CHECK)
  target_compile_definitions(tdv_core PUBLIC TDV_MESH_CHECK=1)
endif()
target_link_libraries(tdv_core PUBLIC PkgConfig::GSL PkgConfig::INIH PkgConfig::CAIRO m)

# The geometric traits filled from the bridge; the only core code that sees tdvcg.h.
add_library(tdv_geom_cgal STATIC app/geom_cgal.c)
target_compile_options(tdv_geom_cgal PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv_geom_cgal PUBLIC tdv_core PRIVATE tdvcg)

# Exact GMP-rational predicate signs, independent of CGAL: tests and `tdv bench`.
add_library(tdv_oracle STATIC app/oracle_gmp.c)
target_include_directories(tdv_oracle PUBLIC app)
target_compile_options(tdv_oracle PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv_oracle PUBLIC gmp m)

# The benchmarks of `tdv bench`, app/bench_*.c: a library, so that a test can
# run them (quick) without the program.  They time the geometry table against
# the oracle.
file(GLOB TDV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/bench_*.c)
add_library(tdv_bench STATIC ${TDV_BENCH_SOURCES})
target_include_directories(tdv_bench PUBLIC app)
target_compile_options(tdv_bench PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv_bench PUBLIC tdv_geom_cgal tdv_oracle tdv_core)

# The command-line program: app/tdv.c dispatches to app/cmd_<name>.c.  tdv.c
# is the only caller of exit().
file(GLOB TDV_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/cmd_*.c)
add_executable(tdv app/tdv.c ${TDV_APP_SOURCES})
target_include_directories(tdv PRIVATE app)
target_compile_options(tdv PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv PRIVATE tdv_bench tdv_geom_cgal tdv_oracle tdv_core)
set_target_properties(tdv PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

