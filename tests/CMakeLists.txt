# Catch2 v2 tests under ctest: one executable per folder (DESIGN §7, STYLE §8).
find_package(Catch2 REQUIRED)
include(Catch)

# support/: the Catch2 main and helpers shared by the test folders.
file(GLOB TDV_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.c
     ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(tdv_test_support STATIC ${TDV_TEST_SUPPORT})
target_include_directories(tdv_test_support PUBLIC support)
target_compile_options(tdv_test_support PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv_test_support PUBLIC tdv_bench tdv_geom_cgal tdv_oracle tdv_core tdv_meanfield tdvcg Catch2::Catch2 gmpxx gmp)
target_compile_definitions(tdv_test_support PUBLIC
  TDV_SOURCE_DIR="${CMAKE_SOURCE_DIR}" TDV_BINARY="$<TARGET_FILE:tdv>")

foreach(folder unit bridge oracle analytic regress)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(sources)
    add_executable(tdv_test_${folder} ${sources})
    target_compile_options(tdv_test_${folder} PRIVATE ${TDV_WARNINGS})
    target_link_libraries(tdv_test_${folder} PRIVATE tdv_test_support)
    add_dependencies(tdv_test_${folder} tdv)
    catch_discover_tests(tdv_test_${folder} TEST_PREFIX "${folder}: "
                         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# Compile-only checks: the bridge header as C11 and as C++17, and every
# public core header on its own.
file(GLOB TDV_PUBLIC_HEADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core_c/include/tdv/*.h)
set(header_checks "")
foreach(h ${TDV_PUBLIC_HEADERS})
  get_filename_component(name ${h} NAME_WE)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${name}.c)
  file(WRITE ${src} "#include \"tdv/${name}.h\"\nint ${name}_compiles_alone;\n")
  list(APPEND header_checks ${src})
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/header_check/tdvcg_c.c "#include \"tdvcg/tdvcg.h\"\nint tdvcg_c_compiles;\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/header_check/tdvcg_cxx.cpp "#include \"tdvcg/tdvcg.h\"\nint tdvcg_cxx_compiles;\n")
add_library(tdv_header_checks OBJECT ${header_checks}
            ${CMAKE_CURRENT_BINARY_DIR}/header_check/tdvcg_c.c
            ${CMAKE_CURRENT_BINARY_DIR}/header_check/tdvcg_cxx.cpp)
target_include_directories(tdv_header_checks PRIVATE ${CMAKE_SOURCE_DIR}/core_c/include
                           ${CMAKE_SOURCE_DIR}/cgal_bridge/include)
target_compile_options(tdv_header_checks PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdv_header_checks PRIVATE PkgConfig::GSL)

# The mesh-level T1 cases (cases/t1): `tdv case` runs every one and exits 0
# only when each does what its expected.txt says.
add_test(NAME "regress: tdv case cases/t1 gives every expected outcome"
         COMMAND $<TARGET_FILE:tdv> case ${CMAKE_SOURCE_DIR}/cases/t1)

# The independent derivations in Python: derive.py recomputes every expected
# value of the kites exactly; make_cases.py --check confirms the T1 cases'
# files are the ones its closed forms write.  Skipped, saying why, without
# python3.
find_program(TDV_PYTHON3 python3)
set(python_tests "regress: cases/kites/derive.py re-derives every kite's expected values"
    "${CMAKE_SOURCE_DIR}/cases/kites/derive.py"
    "regress: cases/t1/make_cases.py --check finds the case files as derived"
    "${CMAKE_SOURCE_DIR}/cases/t1/make_cases.py --check")
while(python_tests)
  list(POP_FRONT python_tests name script)
  separate_arguments(script)
  if(TDV_PYTHON3)
    add_test(NAME "${name}" COMMAND ${TDV_PYTHON3} ${script})
  else()
    add_test(NAME "${name}" COMMAND ${CMAKE_COMMAND} -E echo "skipped: python3 not found")
    set_tests_properties("${name}" PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: python3 not found")
  endif()
endwhile()

# The fuzz smoke run of the input parsers (fuzz/smoke.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/smoke.cmake)

# -O0 and -O2 give byte-identical outputs (regress/o0_o2.cmake): builds only
# the `tdv` target of the O0 preset into build/O0 (reused when present), then
# runs two small scenes with both
# binaries.  Only in optimised builds, where TARGET_FILE:tdv is the -O2 one.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME "regress: -O0 and -O2 builds write byte-identical series.csv"
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                   -DBINARY_O2=$<TARGET_FILE:tdv> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/o0_o2
                   -DJOBS=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/regress/o0_o2.cmake)
  set_tests_properties("regress: -O0 and -O2 builds write byte-identical series.csv"
                       PROPERTIES TIMEOUT 1800 LABELS "regress;slow")
  # A pinned elastic patch whose solve at step 152 once crept along a
  # direction of negative curvature for 1000 iterations and failed the run
  # (docs/elastic.md, "Solver"): it must now run its 160 steps.  About a
  # minute of CPU, so not in the sanitizer build.
  add_test(NAME "regress: a pinned elastic patch converges where the Hessian stays indefinite"
           COMMAND $<TARGET_FILE:tdv> run ${CMAKE_CURRENT_SOURCE_DIR}/regress/elastic_pinned_indefinite.ini
                   --out ${CMAKE_CURRENT_BINARY_DIR}/elastic_pinned_indefinite)
  set_tests_properties("regress: a pinned elastic patch converges where the Hessian stays indefinite"
                       PROPERTIES TIMEOUT 900 LABELS "regress;slow")
endif()
