#pragma once
// Procedural scenes for the shading tests, with analytic normals and uvs set here, so the
// tests do not depend on how normals would be computed for meshes without them.
#include <cmath>

#include "geometry/camera.h"
#include "geometry/mesh.h"
#include "geometry/primitives.h"

namespace lw::shade_test {

inline void set_sphere_normals_and_uvs(Mesh& mesh, const glm::dvec3& center) {
  const double pi = 3.14159265358979323846;
  mesh.corner_normals.clear();
  mesh.corner_uvs.clear();
  for (std::size_t f = 0; f < mesh.triangle_count(); ++f) {
    glm::vec2 uv[3];
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 d = glm::normalize(mesh.corner(std::uint32_t(f), k) - center);
      mesh.corner_normals.push_back(glm::vec3(d));
      uv[k] = glm::vec2(float(0.5 + std::atan2(d.x, d.z) / (2 * pi)), float(std::acos(-d.y) / pi));
    }
    // Keep triangles across the longitude seam continuous (u may run past 1).
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        if (uv[j].x - uv[k].x > 0.5f) uv[k].x += 1.0f;
    for (const glm::vec2& t : uv) mesh.corner_uvs.push_back(t);
  }
}

inline void set_flat_normals_and_planar_uvs(Mesh& mesh, double uv_scale) {
  mesh.corner_normals.clear();
  mesh.corner_uvs.clear();
  for (std::size_t f = 0; f < mesh.triangle_count(); ++f) {
    const glm::dvec3 n = face_normal(mesh, std::uint32_t(f));
    const glm::dvec3 a = glm::abs(n);
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 p = mesh.corner(std::uint32_t(f), k) * uv_scale;
      mesh.corner_normals.push_back(glm::vec3(n));
      // Project along the dominant axis of the face.
      const glm::dvec2 uv = a.x >= a.y && a.x >= a.z ? glm::dvec2(p.z, p.y)
                            : a.y >= a.z             ? glm::dvec2(p.x, p.z)
                                                     : glm::dvec2(p.x, p.y);
      mesh.corner_uvs.push_back(glm::vec2(uv));
    }
  }
}

inline Mesh lit_sphere(const glm::vec3& color, int rings = 48) {
  Mesh m = make_uv_sphere(glm::dvec3(0.0), 1.0, rings, 2 * rings);
  set_sphere_normals_and_uvs(m, glm::dvec3(0.0));
  set_single_object(m, "sphere", color);
  return m;
}

// Looking down -Z from +Z at the origin.
inline Camera front_camera(int width, int height, double ortho_height = 0.0) {
  Camera intrinsics;
  intrinsics.width = width;
  intrinsics.height = height;
  if (ortho_height > 0) {
    intrinsics.projection = Projection::orthographic;
    intrinsics.ortho_height = ortho_height;
  } else {
    intrinsics.fov_y_degrees = 30.0;
  }
  intrinsics.near_plane = 0.1;
  intrinsics.far_plane = 100.0;
  return look_at(glm::dvec3(0, 0, 5), glm::dvec3(0.0), glm::dvec3(0, 1, 0), intrinsics);
}

// The reference scene: a smooth sphere and a box on a floor, seen from the upper right front.
inline Mesh sphere_and_box() {
  Mesh sphere = make_uv_sphere(glm::dvec3(-0.6, 0.0, 0.0), 0.7, 32, 64);
  set_sphere_normals_and_uvs(sphere, glm::dvec3(-0.6, 0.0, 0.0));
  Mesh box = make_box(glm::dvec3(0.3, -0.7, -0.5), glm::dvec3(1.2, 0.3, 0.4));
  set_flat_normals_and_planar_uvs(box, 1.0);
  Mesh floor = make_plane(0.0, 0.0, 0.0, 4.0, 1);
  transform_mesh(floor, glm::dmat4(glm::dvec4(1, 0, 0, 0), glm::dvec4(0, 0, -1, 0), glm::dvec4(0, 1, 0, 0),
                                   glm::dvec4(0, -0.7, 0, 1)));  // XY plane -> floor at y = -0.7 facing +Y
  set_flat_normals_and_planar_uvs(floor, 1.0);
  Mesh scene = sphere;
  append_mesh(scene, box);
  append_mesh(scene, floor);
  return scene;
}

inline Camera reference_camera(int size = 128) {
  Camera intrinsics;
  intrinsics.width = size;
  intrinsics.height = size;
  intrinsics.fov_y_degrees = 35.0;
  intrinsics.near_plane = 0.1;
  intrinsics.far_plane = 100.0;
  return look_at(glm::dvec3(1.5, 2.0, 4.5), glm::dvec3(0.0, -0.2, 0.0), glm::dvec3(0, 1, 0), intrinsics);
}

}  // namespace lw::shade_test
