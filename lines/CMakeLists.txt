# lw_lines: feature extraction, visibility, chaining, stylize, SVG writer. CGAL stays private.
file(GLOB lw_lines_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lw_lines STATIC ${lw_lines_sources})
target_link_libraries(lw_lines PUBLIC lw_geometry PRIVATE lw_warnings CGAL::CGAL)
