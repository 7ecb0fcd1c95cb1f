#pragma once
// Hostile and messy mesh files for the robustness tests (tests/geometry/test_robust*.cpp run
// them through load_mesh in-process; tests/apps/test_bad_input*.cpp through the command).
// Everything is built here from primitives and a fixed seed: no file is read from outside.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/mesh.h"
#include "geometry/primitives.h"

namespace lw::robust {

// ---- writers that say exactly what lands in the file -------------------------------------

inline std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

inline std::string obj_text(const Mesh& mesh) {
  std::string s;
  for (const glm::vec3& p : mesh.positions)
    s += "v " + number(p.x) + " " + number(p.y) + " " + number(p.z) + "\n";
  for (const glm::uvec3& t : mesh.triangles)
    s += "f " + std::to_string(t.x + 1) + " " + std::to_string(t.y + 1) + " " + std::to_string(t.z + 1) + "\n";
  return s;
}

inline std::string off_text(const Mesh& mesh) {
  std::string s = "OFF\n" + std::to_string(mesh.positions.size()) + " " + std::to_string(mesh.triangles.size()) + " 0\n";
  for (const glm::vec3& p : mesh.positions) s += number(p.x) + " " + number(p.y) + " " + number(p.z) + "\n";
  for (const glm::uvec3& t : mesh.triangles)
    s += "3 " + std::to_string(t.x) + " " + std::to_string(t.y) + " " + std::to_string(t.z) + "\n";
  return s;
}

template <typename T>
void put_le(std::string& s, T value) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  s.append(reinterpret_cast<const char*>(b), sizeof(T));
}

inline std::string ply_binary_header(std::uint64_t vertices, std::uint64_t faces) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

inline std::string ply_binary(const Mesh& mesh) {
  std::string s = ply_binary_header(mesh.positions.size(), mesh.triangles.size());
  for (const glm::vec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k) put_le<float>(s, p[k]);
  for (const glm::uvec3& t : mesh.triangles) {
    put_le<std::uint8_t>(s, 3);
    for (int k = 0; k < 3; ++k) put_le<std::int32_t>(s, std::int32_t(t[k]));
  }
  return s;
}

inline std::string stl_binary(const Mesh& mesh, std::uint32_t claimed_count) {
  std::string s(80, ' ');
  put_le<std::uint32_t>(s, claimed_count);
  for (const glm::uvec3& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) put_le<float>(s, 0.0f);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put_le<float>(s, mesh.positions[t[c]][k]);
    put_le<std::uint16_t>(s, 0);
  }
  return s;
}
inline std::string stl_binary(const Mesh& mesh) { return stl_binary(mesh, std::uint32_t(mesh.triangles.size())); }

inline std::string random_bytes(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = char(rng() & 0xff);
  return s;
}

// ---- meshes ----------------------------------------------------------------------------

inline Mesh unit_box() { return make_box({-1, -1, -1}, {1, 1, 1}); }

inline Mesh scaled(Mesh mesh, double factor) {
  for (glm::vec3& p : mesh.positions) p = glm::vec3(glm::dvec3(p) * factor);
  mesh.corner_normals.clear();
  return mesh;
}

inline Mesh one_triangle() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.3f, 0.8f, 0}};
  m.triangles = {{0, 1, 2}};
  return m;
}

// About half the faces wound the other way (fixed seed): the orientation is inconsistent.
inline Mesh with_flipped_faces(Mesh mesh, std::uint32_t seed = 3) {
  std::mt19937 rng(seed);
  for (glm::uvec3& t : mesh.triangles)
    if (rng() & 1) std::swap(t.y, t.z);
  mesh.corner_normals.clear();
  return mesh;
}

// `pages` triangles around one spine edge (0,0,0)-(0,1,0): a non-manifold fan of fins.
inline Mesh nonmanifold_book(int pages) {
  Mesh m;
  m.positions = {{0, 0, 0}, {0, 1, 0}};
  for (int k = 0; k < pages; ++k) {
    const double a = 2.0 * 3.14159265358979 * k / pages;
    m.positions.push_back({float(std::cos(a)), 0.5f, float(std::sin(a))});
    m.triangles.push_back({0, 1, std::uint32_t(m.positions.size() - 1)});
  }
  return m;
}

// Two cones meeting at one vertex (a non-manifold vertex), each a fan of `segments` faces.
inline Mesh hourglass(int segments) {
  Mesh m;
  m.positions = {{0, 0, 0}};
  for (float y : {1.0f, -1.0f}) {
    const auto first = std::uint32_t(m.positions.size());
    for (int k = 0; k < segments; ++k) {
      const double a = 2.0 * 3.14159265358979 * k / segments;
      m.positions.push_back({float(std::cos(a)), y, float(std::sin(a))});
    }
    for (int k = 0; k < segments; ++k) {
      const std::uint32_t a = first + std::uint32_t(k), b = first + std::uint32_t((k + 1) % segments);
      m.triangles.push_back(y > 0 ? glm::uvec3{0, b, a} : glm::uvec3{0, a, b});
    }
  }
  return m;
}

// Zero-area triangles only: collinear corners, and repeated corners.
inline Mesh degenerate_only() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 2, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}, {0, 0, 3}, {1, 1, 1}};
  return m;
}

// `copies` copies of one triangle, each on its own three vertices (3 * copies positions that
// are copies of 3 points): welding leaves 3 vertices and `copies` coincident triangles.
inline std::string duplicate_triangles_obj(std::size_t copies) {
  std::string s;
  s.reserve(copies * 40);
  for (std::size_t i = 0; i < copies; ++i) s += "v 0 0 0\nv 1 0 0\nv 0.3 0.8 0\nf -3 -2 -1\n";
  return s;
}

// One triangle, plus `copies` unused copies of its 3 points.
inline std::string duplicate_vertices_obj(std::size_t copies) {
  std::string s;
  s.reserve(copies * 28 + 16);
  for (std::size_t i = 0; i < copies; ++i) s += "v 0 0 0\nv 1 0 0\nv 0.3 0.8 0\n";
  return s + "f 1 2 3\n";
}

}  // namespace lw::robust
