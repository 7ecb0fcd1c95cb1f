#include "geometry/mesh.h"

#include <algorithm>
#include <tuple>
#include <array>
#include <cmath>

#include <tbb/parallel_sort.h>

namespace lw {

Bounds3 mesh_bounds(const Mesh& mesh) {
  Bounds3 bounds;
  for (const glm::vec3& p : mesh.positions) bounds.extend(glm::dvec3(p));
  return bounds;
}

glm::dvec3 face_normal(const Mesh& mesh, std::uint32_t f) {
  const glm::dvec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double len = glm::length(n);
  return len > 0.0 ? n / len : glm::dvec3(0.0);
}

double face_area(const Mesh& mesh, std::uint32_t f) {
  const glm::dvec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
  return 0.5 * glm::length(glm::cross(b - a, c - a));
}

std::vector<std::uint8_t> duplicate_triangles(const Mesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  std::vector<std::uint8_t> duplicate(n, 0);
  struct Key {
    std::array<std::uint32_t, 3> v;
    std::uint32_t face;
  };
  std::vector<Key> keys(n);
  for (std::uint32_t f = 0; f < n; ++f) {
    std::array<std::uint32_t, 3> v{mesh.triangles[f][0], mesh.triangles[f][1], mesh.triangles[f][2]};
    std::sort(v.begin(), v.end());
    keys[f] = {v, f};
  }
  // Element by element: std::array's == and < go through memcmp, which was most of the sort.
  const auto same = [](const Key& a, const Key& b) { return a.v[0] == b.v[0] && a.v[1] == b.v[1] && a.v[2] == b.v[2]; };
  tbb::parallel_sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return std::tie(a.v[0], a.v[1], a.v[2], a.face) < std::tie(b.v[0], b.v[1], b.v[2], b.face);
  });
  for (std::size_t i = 1; i < n; ++i)
    if (same(keys[i], keys[i - 1])) duplicate[keys[i].face] = 1;
  return duplicate;
}

namespace {

// Per-corner attributes are all-or-nothing per mesh; when one side lacks them, fill with a
// neutral value so the arrays stay #F*3 (normals are recomputed later where they are zero).
template <typename T>
void append_corners(std::vector<T>& a, std::size_t a_faces, const std::vector<T>& b,
                    std::size_t b_faces) {
  if (a.empty() && b.empty()) return;
  if (a.empty()) a.assign(a_faces * 3, T(0));
  if (b.empty())
    a.insert(a.end(), b_faces * 3, T(0));
  else
    a.insert(a.end(), b.begin(), b.end());
}

}  // namespace

void append_mesh(Mesh& a, const Mesh& b) {
  const auto vertex_offset = std::uint32_t(a.positions.size());
  const auto object_offset = std::uint32_t(a.object_names.size());
  const auto material_offset = std::uint32_t(a.materials.size());
  const std::size_t a_faces = a.triangles.size();
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (const glm::uvec3& t : b.triangles) a.triangles.push_back(t + glm::uvec3(vertex_offset));
  append_corners(a.corner_normals, a_faces, b.corner_normals, b.triangles.size());
  append_corners(a.corner_uvs, a_faces, b.corner_uvs, b.triangles.size());
  for (std::uint32_t id : b.object_ids) a.object_ids.push_back(id + object_offset);
  for (std::uint32_t id : b.material_ids) a.material_ids.push_back(id + material_offset);
  a.object_names.insert(a.object_names.end(), b.object_names.begin(), b.object_names.end());
  a.materials.insert(a.materials.end(), b.materials.begin(), b.materials.end());
  a.cameras.insert(a.cameras.end(), b.cameras.begin(), b.cameras.end());
}

glm::dmat4 rigid_part(const glm::dmat4& m) {
  const glm::dvec3 back = glm::normalize(glm::dvec3(m[2]));  // +Z: the camera looks down -Z
  const glm::dvec3 right = glm::normalize(glm::cross(glm::dvec3(m[1]), back));
  const glm::dvec3 up = glm::cross(back, right);
  glm::dmat4 r(1.0);
  r[0] = glm::dvec4(right, 0.0);
  r[1] = glm::dvec4(up, 0.0);
  r[2] = glm::dvec4(back, 0.0);
  r[3] = m[3];
  return r;
}

void transform_mesh(Mesh& mesh, const glm::dmat4& world_from_object) {
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(world_from_object)));
  for (glm::vec3& p : mesh.positions)
    p = glm::vec3(glm::dvec3(world_from_object * glm::dvec4(glm::dvec3(p), 1.0)));
  for (glm::vec3& n : mesh.corner_normals) {
    const glm::dvec3 m = normal_matrix * glm::dvec3(n);
    const double len = glm::length(m);
    n = len > 0.0 ? glm::vec3(m / len) : n;
  }
  const double determinant = glm::determinant(glm::dmat3(world_from_object));
  for (FileCamera& c : mesh.cameras) {
    c.world_from_camera = rigid_part(world_from_object * c.world_from_camera);
    c.ortho_height *= std::cbrt(std::abs(determinant));
  }
  // A mirroring transform flips the winding; swap two corners so fronts stay fronts.
  if (determinant < 0.0) {
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);
      if (!mesh.corner_normals.empty()) std::swap(mesh.corner_normals[3 * f + 1], mesh.corner_normals[3 * f + 2]);
      if (!mesh.corner_uvs.empty()) std::swap(mesh.corner_uvs[3 * f + 1], mesh.corner_uvs[3 * f + 2]);
    }
  }
}

}  // namespace lw
