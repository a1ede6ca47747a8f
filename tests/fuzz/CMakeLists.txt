# libFuzzer targets (cmake --preset fuzz: clang, TDV_FUZZ=ON): tdv_fuzz_ini,
# tdv_fuzz_mesh, tdv_fuzz_series.  Each harness is compiled together with
# the core sources it needs, all instrumented; the CGAL bridge is not
# involved.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TDV_FUZZ needs clang with libFuzzer (cmake --preset fuzz)")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz_sources.cmake)

foreach(target ${TDV_FUZZ_TARGETS})
  add_executable(tdv_fuzz_${target} ${TDV_FUZZ_${target}_SOURCES})
  target_include_directories(tdv_fuzz_${target} PRIVATE ${TDV_FUZZ_INCLUDES})
  target_compile_options(tdv_fuzz_${target} PRIVATE ${TDV_WARNINGS} ${TDV_FUZZ_FLAGS})
  target_link_options(tdv_fuzz_${target} PRIVATE ${TDV_FUZZ_FLAGS})
  target_link_libraries(tdv_fuzz_${target} PRIVATE PkgConfig::INIH m)
  set_target_properties(tdv_fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()
