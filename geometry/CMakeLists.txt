# lw_geometry: Mesh, import, welding, Topology, Camera, RayScene, Polyline.
file(GLOB lw_geometry_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Eigen: the small least-squares solves of curvature.cpp (header-only, kept out of headers).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(lw_geometry STATIC ${lw_geometry_sources})
# Installed, the headers keep their folders under include/linework (cmake/package.cmake).
target_include_directories(lw_geometry PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/linework>)
target_link_libraries(lw_geometry PUBLIC glm::glm TBB::tbb Threads::Threads
  PRIVATE lw_warnings Eigen3::Eigen embree assimp::assimp nlohmann_json::nlohmann_json)
