cmake_minimum_required(VERSION 3.25)
project(tdv VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Exact-geometry tension triangulations of epithelial tissue")

# Determinism and honesty of floating point: no contraction into FMA, no fast-math.
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(TDV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TDV_MESH_CHECK "Run tdv_mesh_check after every mesh mutation" OFF)
option(TDV_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(TDV_TESTS "Build the tests" ON)

set(TDV_WARNINGS -Wall -Wextra -Werror -Wpedantic -Wshadow)
add_compile_options(-ffp-contract=off)
if(TDV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# The revision goes into every output header (DESIGN §6 rule 7).
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE TDV_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT TDV_GIT_REVISION)
  set(TDV_GIT_REVISION "unknown")
endif()

add_subdirectory(cgal_bridge)
add_subdirectory(core_c)
if(TDV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(TDV_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
