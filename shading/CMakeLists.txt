# lw_shading: GBuffer, styles, tonal art maps, compositing, image and PDF output.
file(GLOB lw_shading_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lw_shading STATIC ${lw_shading_sources})
target_link_libraries(lw_shading PUBLIC lw_geometry
  PRIVATE lw_warnings OpenImageIO::OpenImageIO PkgConfig::CAIRO)
if(LINEWORK_GL)
  add_subdirectory(gl)
endif()
