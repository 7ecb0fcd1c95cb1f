# The C++ package: `cmake --install` puts the headers under include/linework/ (each folder as in
# the tree, so a consumer writes `#include "apps/pipeline.h"` as the tree's own files do), the
# static libraries under lib/, and lineworkConfig.cmake with the target linework::linework.
include(CMakePackageConfigHelpers)
include(GNUInstallDirs)

set(LINEWORK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/linework)

# The one target a consumer links: every library of the project, with their dependencies.
add_library(lw_package INTERFACE)
target_link_libraries(lw_package INTERFACE lw_app lw_lines lw_shading lw_geometry)
set_target_properties(lw_package PROPERTIES EXPORT_NAME linework)
add_library(linework::linework ALIAS lw_package)

set(_lw_libraries lw_geometry lw_lines lw_shading lw_app)
if(LINEWORK_GL)
  list(APPEND _lw_libraries lw_gl)
endif()
# lw_warnings is linked PRIVATE; a static library's private links still travel with it (as
# LINK_ONLY, so its flags do not reach a consumer), which needs it in the export set.
install(TARGETS ${_lw_libraries} lw_package lw_warnings EXPORT lineworkTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/linework)
install(EXPORT lineworkTargets NAMESPACE linework:: DESTINATION ${LINEWORK_CMAKE_DIR} COMPONENT devel)

# Headers: every public one. The two that name CGAL or the import internals stay behind, as
# they stay inside the .cpp files in the tree.
foreach(folder geometry lines shading apps)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/linework/${folder}
    COMPONENT devel FILES_MATCHING PATTERN "*.h"
    PATTERN "*_detail.h" EXCLUDE PATTERN "triangulate_polygon.h" EXCLUDE
    PATTERN "gl" EXCLUDE PATTERN "oiio" EXCLUDE)
endforeach()
if(LINEWORK_GL)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/shading/gl/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/linework/shading/gl
    COMPONENT devel FILES_MATCHING PATTERN "*.h")
endif()

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/lineworkConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lineworkConfig.cmake INSTALL_DESTINATION ${LINEWORK_CMAKE_DIR})
# 0.x: a minor release may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lineworkConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lineworkConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/lineworkConfigVersion.cmake
  DESTINATION ${LINEWORK_CMAKE_DIR} COMPONENT devel)

# Debian packages (`cpack -G DEB` in the build folder): linework (the command, man pages, bash
# completion), linework-oiio (the TIFF/EXR/JPEG plugin: OpenImageIO brings ffmpeg, OpenCV and
# OpenVDB, which PNG, SVG and PDF need none of) and linework-gl (the OpenGL preview, compare and
# --backend gl, with their GL, EGL and GLFW libraries), each depending on the runtime libraries
# it links, as dpkg-shlibdeps finds them. The C++ package and the Python module
# stay with `cmake --install` (components devel and python).
set(CPACK_PACKAGE_NAME linework)
set(CPACK_PACKAGE_VENDOR "Linework")
set(CPACK_PACKAGE_CONTACT "Linework maintainers <linework@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Exact line drawings and non-photorealistic shading from triangle meshes")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_COMPONENTS_ALL runtime oiio)
if(LINEWORK_GL)
  list(APPEND CPACK_COMPONENTS_ALL gl)
endif()
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)  # a third of the size, and no debug symbols in a package
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)  # xz takes minutes on the 40 MB of a static build
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME linework)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS linework-oiio)
set(CPACK_DEBIAN_OIIO_PACKAGE_NAME linework-oiio)
set(CPACK_DEBIAN_OIIO_PACKAGE_DEPENDS "linework (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_OIIO_DESCRIPTION "TIFF, EXR and JPEG output for linework, through OpenImageIO")
set(CPACK_DEBIAN_GL_PACKAGE_NAME linework-gl)
set(CPACK_DEBIAN_GL_PACKAGE_DEPENDS "linework (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_GL_DESCRIPTION "OpenGL preview window, GL outlines and their comparison (linework preview, compare, --backend gl)")
include(CPack)
