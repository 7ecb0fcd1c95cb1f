# lw_gl: the OpenGL path. The report's geometry-shader outlines (GL_TRIANGLES_ADJACENCY, one quad
# per silhouette edge) and its shading styles, headless through EGL (Mesa surfaceless) and in a
# window through GLFW; plus the functions that measure it against the exact lines.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(OPENGL REQUIRED IMPORTED_TARGET opengl)

file(GLOB lw_gl_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lw_gl STATIC ${lw_gl_sources})
# epoxy and GLFW are public: apps/preview.cpp drives the window and its input itself.
target_link_libraries(lw_gl PUBLIC lw_geometry lw_shading PkgConfig::EPOXY PkgConfig::GLFW3
  PRIVATE lw_warnings PkgConfig::EGL PkgConfig::OPENGL)
