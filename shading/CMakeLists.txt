# lw_shading: GBuffer, styles, tonal art maps, compositing, image and PDF output.
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
# OpenImageIO lives in a plugin that image_io.cpp loads with dlopen only for formats other than
# PNG: linking it would cost every process ~0.5 s of shared-library loading (see oiio_plugin.h).
# It is built beside the executable, where the loader looks first.
add_library(lw_oiio MODULE oiio/oiio_plugin.cpp)
target_link_libraries(lw_oiio PRIVATE lw_warnings OpenImageIO::OpenImageIO)
target_include_directories(lw_oiio PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(lw_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps
  CXX_VISIBILITY_PRESET hidden)
install(TARGETS lw_oiio LIBRARY DESTINATION lib/linework COMPONENT oiio)  # where image_io.cpp looks in an install

file(GLOB lw_shading_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lw_shading STATIC ${lw_shading_sources})
target_link_libraries(lw_shading PUBLIC lw_geometry ${CMAKE_DL_LIBS}
  PRIVATE lw_warnings PkgConfig::CAIRO PNG::PNG ZLIB::ZLIB TBB::tbb)
# On image_io.cpp alone: an absolute path in every file's flags would defeat ccache across clones.
set_source_files_properties(image_io.cpp PROPERTIES COMPILE_DEFINITIONS LW_OIIO_PLUGIN_BUILD_PATH="$<TARGET_FILE:lw_oiio>")
add_dependencies(lw_shading lw_oiio)
if(LINEWORK_GL)
  add_subdirectory(gl)
endif()
