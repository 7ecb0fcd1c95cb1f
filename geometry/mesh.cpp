#include "geometry/mesh.h"

#include <algorithm>
#include <tuple>
#include <array>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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
  if (n < 2) return duplicate;
  using Corners = std::array<std::uint32_t, 3>;
  std::vector<Corners> sorted(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t f = r.begin(); f < r.end(); ++f) {
      Corners v{mesh.triangles[f][0], mesh.triangles[f][1], mesh.triangles[f][2]};
      std::sort(v.begin(), v.end());
      sorted[f] = v;
    }
  });
  // Copies have the same smallest vertex: faces are bucketed by it (a counting sort, linear in
  // the faces, where sorting all of them was a tenth of a 1M-triangle lines run, done twice),
  // and only each bucket is compared. A vertex is the smallest of about two faces; a bucket
  // larger than a few (a stack of copies, a fan) is sorted on its own.
  std::uint32_t largest = 0;
  for (const Corners& v : sorted) largest = std::max(largest, v[0]);
  std::vector<std::uint32_t> start(std::size_t(largest) + 2, 0);
  for (const Corners& v : sorted) ++start[std::size_t(v[0]) + 1];
  for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  std::vector<std::uint32_t> faces(n);
  {
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (std::uint32_t f = 0; f < n; ++f) faces[next[sorted[f][0]]++] = f;  // ascending within a bucket
  }
  const auto same = [&](std::uint32_t f, std::uint32_t g) { return sorted[f][1] == sorted[g][1] && sorted[f][2] == sorted[g][2]; };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, start.size() - 1), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<std::uint32_t> bucket;
    for (std::size_t v = r.begin(); v < r.end(); ++v) {
      const std::uint32_t begin = start[v], end = start[v + 1];
      if (end - begin < 2) continue;
      if (end - begin <= 8) {
        for (std::uint32_t i = begin + 1; i < end; ++i)
          for (std::uint32_t j = begin; j < i; ++j)
            if (same(faces[i], faces[j])) {
              duplicate[faces[i]] = 1;  // faces[j] < faces[i]: the earlier copy stays
              break;
            }
        continue;
      }
      bucket.assign(faces.begin() + begin, faces.begin() + end);
      std::sort(bucket.begin(), bucket.end(), [&](std::uint32_t f, std::uint32_t g) {
        return std::tie(sorted[f][1], sorted[f][2], f) < std::tie(sorted[g][1], sorted[g][2], g);
      });
      for (std::size_t i = 1; i < bucket.size(); ++i)
        if (same(bucket[i], bucket[i - 1])) duplicate[bucket[i]] = 1;
    }
  });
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
