# tdvcg: the C++17 geometry bridge (CGAL, GMP, MPFR, Eigen) behind one C header.
file(GLOB TDVCG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tdvcg STATIC ${TDVCG_SOURCES})
target_include_directories(tdvcg PUBLIC include PRIVATE src)
target_compile_options(tdvcg PRIVATE ${TDV_WARNINGS})
target_link_libraries(tdvcg PRIVATE CGAL::CGAL Eigen3::Eigen)
set_target_properties(tdvcg PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# The C++ runtime and GMP/MPFR must reach whoever links the static library.
target_link_libraries(tdvcg INTERFACE stdc++ gmp mpfr)
