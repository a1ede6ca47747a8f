# libFuzzer targets (cmake --preset fuzz: clang, TDV_FUZZ=ON).  The harness is
# compiled together with the core sources it needs, all instrumented; the
# CGAL bridge is not involved.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TDV_FUZZ needs clang with libFuzzer (cmake --preset fuzz)")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz_sources.cmake)

add_executable(tdv_fuzz_ini ${TDV_FUZZ_HARNESS} ${TDV_FUZZ_CORE_SOURCES})
target_include_directories(tdv_fuzz_ini PRIVATE ${TDV_FUZZ_INCLUDES})
target_compile_options(tdv_fuzz_ini PRIVATE ${TDV_WARNINGS} ${TDV_FUZZ_FLAGS})
target_link_options(tdv_fuzz_ini PRIVATE ${TDV_FUZZ_FLAGS})
target_link_libraries(tdv_fuzz_ini PRIVATE PkgConfig::INIH m)
set_target_properties(tdv_fuzz_ini PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
