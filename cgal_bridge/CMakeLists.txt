# tdvcg: the C++17 geometry bridge (CGAL, GMP, MPFR, Eigen) behind one C header.
file(GLOB TDVCG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tdvcg STATIC ${TDVCG_SOURCES})
target_include_directories(tdvcg PUBLIC include PRIVATE src)
target_compile_options(tdvcg PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdvcg PRIVATE CGAL::CGAL Eigen3::Eigen)
# SuiteSparse CHOLMOD (Debian libsuitesparse-dev), for the library solvers
# of spd_lib.cpp that `tdv bench` weighs against the multigrid.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
target_include_directories(tdvcg SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
set_target_properties(tdvcg PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# The C++ runtime and GMP/MPFR must reach whoever links the static library.
target_link_libraries(tdvcg INTERFACE stdc++ gmp mpfr ${CHOLMOD_LIBRARY})
