#include "geometry/primitives.h"

#include "geometry/math.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <map>
#include <utility>

namespace lw {

namespace {


Mesh with_defaults(Mesh mesh, const std::string& name) {
  mesh.object_ids.assign(mesh.triangles.size(), 0);
  mesh.material_ids.assign(mesh.triangles.size(), 0);
  mesh.object_names = {name};
  mesh.materials = {Material{}};
  mesh.source = name;
  return mesh;
}

void add_quad(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  m.triangles.push_back({a, b, c});
  m.triangles.push_back({a, c, d});
}

// Latitude-longitude grid on the unit sphere with single-vertex poles; `radius_at` gives the
// radius for each unit direction (a sphere, or a bumpy blob).
template <typename RadiusFn>
Mesh lat_long_mesh(const glm::dvec3& center, int rings, int segments, RadiusFn radius_at) {
  Mesh m;
  rings = std::max(rings, 2);
  segments = std::max(segments, 3);
  auto add_vertex = [&](const glm::dvec3& dir) {
    m.positions.push_back(glm::vec3(center + dir * radius_at(dir)));
  };
  add_vertex({0, 1, 0});
  for (int r = 1; r < rings; ++r) {
    const double theta = kPi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2.0 * kPi * s / segments;
      add_vertex({std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi)});
    }
  }
  add_vertex({0, -1, 0});
  const auto south = std::uint32_t(m.positions.size() - 1);
  auto ring_vertex = [&](int r, int s) { return std::uint32_t(1 + (r - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) m.triangles.push_back({0, ring_vertex(1, s), ring_vertex(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s)
      add_quad(m, ring_vertex(r, s), ring_vertex(r + 1, s), ring_vertex(r + 1, s + 1), ring_vertex(r, s + 1));
  for (int s = 0; s < segments; ++s)
    m.triangles.push_back({south, ring_vertex(rings - 1, s + 1), ring_vertex(rings - 1, s)});
  return m;
}

std::uint64_t mix_bits(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return x;
}

}  // namespace

Mesh make_box(const glm::dvec3& lo, const glm::dvec3& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back(glm::vec3((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z));
  // Vertex i has bit 0 = x, bit 1 = y, bit 2 = z; faces wound counter-clockwise from outside.
  add_quad(m, 0, 4, 6, 2);  // -x
  add_quad(m, 1, 3, 7, 5);  // +x
  add_quad(m, 0, 1, 5, 4);  // -y
  add_quad(m, 2, 6, 7, 3);  // +y
  add_quad(m, 0, 2, 3, 1);  // -z
  add_quad(m, 4, 5, 7, 6);  // +z
  return with_defaults(std::move(m), "box");
}

Mesh make_uv_sphere(const glm::dvec3& center, double radius, int rings, int segments) {
  return with_defaults(lat_long_mesh(center, rings, segments, [&](const glm::dvec3&) { return radius; }),
                       "sphere");
}

Mesh make_icosphere(const glm::dvec3& center, double radius, int level) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<glm::dvec3> dirs = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                  {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& d : dirs) d = glm::normalize(d);
  std::vector<glm::uvec3> tris = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                  {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                  {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                  {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoints.try_emplace({key.first, key.second}, std::uint32_t(dirs.size()));
      if (inserted) dirs.push_back(glm::normalize(dirs[a] + dirs[b]));
      return it->second;
    };
    std::vector<glm::uvec3> next;
    next.reserve(tris.size() * 4);
    for (const auto& tri : tris) {
      const std::uint32_t ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]), ca = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], ab, ca});
      next.push_back({tri[1], bc, ab});
      next.push_back({tri[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    tris = std::move(next);
  }
  Mesh m;
  for (const auto& d : dirs) m.positions.push_back(glm::vec3(center + radius * d));
  m.triangles = std::move(tris);
  return with_defaults(std::move(m), "icosphere");
}

Mesh make_cylinder(double radius, double y0, double y1, int segments, bool open) {
  Mesh m;
  segments = std::max(segments, 3);
  for (int ring = 0; ring < 2; ++ring)
    for (int s = 0; s < segments; ++s) {
      const double phi = 2.0 * kPi * s / segments;
      m.positions.push_back(glm::vec3(radius * std::sin(phi), ring ? y1 : y0, radius * std::cos(phi)));
    }
  auto v = [&](int ring, int s) { return std::uint32_t(ring * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) add_quad(m, v(0, s), v(0, s + 1), v(1, s + 1), v(1, s));
  if (!open) {
    const auto bottom = std::uint32_t(m.positions.size());
    m.positions.push_back(glm::vec3(0.0, y0, 0.0));
    m.positions.push_back(glm::vec3(0.0, y1, 0.0));
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({bottom, v(0, s + 1), v(0, s)});
      m.triangles.push_back({bottom + 1, v(1, s), v(1, s + 1)});
    }
  }
  return with_defaults(std::move(m), open ? "open_cylinder" : "cylinder");
}

Mesh make_torus(double major_radius, double minor_radius, int major_segments, int minor_segments) {
  Mesh m;
  for (int i = 0; i < major_segments; ++i) {
    const double u = 2.0 * kPi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double w = 2.0 * kPi * j / minor_segments;
      const double r = major_radius + minor_radius * std::cos(w);
      m.positions.push_back(glm::vec3(r * std::sin(u), minor_radius * std::sin(w), r * std::cos(u)));
    }
  }
  auto v = [&](int i, int j) {
    return std::uint32_t((i % major_segments) * minor_segments + (j % minor_segments));
  };
  for (int i = 0; i < major_segments; ++i)
    for (int j = 0; j < minor_segments; ++j) add_quad(m, v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
  return with_defaults(std::move(m), "torus");
}

Mesh make_plane(double cx, double cy, double z, double size, int n) {
  Mesh m;
  n = std::max(n, 1);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.positions.push_back(glm::vec3(cx + size * (double(i) / n - 0.5), cy + size * (double(j) / n - 0.5), z));
  auto v = [&](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) add_quad(m, v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
  return with_defaults(std::move(m), "plane");
}

Mesh make_blob(std::uint64_t triangles, std::uint32_t seed) {
  // A cube-sphere: six n x n grids pushed onto the sphere, 12 n^2 triangles, no poles (a
  // lat-long grid's pole fans make needle triangles and contour starbursts).
  const int n = std::max(2, int(std::lround(std::sqrt(double(triangles) / 12.0))));
  auto radius_at = [&](const glm::dvec3& d) {
    const double bumps = 0.12 * std::sin(3.0 * d.x + seed) * std::cos(2.0 * d.y) +
                         0.08 * std::sin(5.0 * d.z + 2.0 * d.x) + 0.05 * std::cos(7.0 * d.y + d.z);
    const std::uint64_t h = mix_bits(std::uint64_t(std::llround(d.x * 1e7)) * 73856093ULL ^
                                     std::uint64_t(std::llround(d.y * 1e7)) * 19349663ULL ^
                                     std::uint64_t(std::llround(d.z * 1e7)) * 83492791ULL ^ seed);
    // Noise of a few percent of an edge: a scanned look without turning edges into creases.
    const double noise = 0.06 / n * (double(h % 10000) / 10000.0 - 0.5);
    return 1.0 + bumps + noise;
  };
  // Vertices are shared along cube edges through a map from integer grid points on the cube.
  Mesh m;
  std::map<std::array<int, 3>, std::uint32_t> index_of;
  auto vertex = [&](const std::array<int, 3>& g) {
    auto [it, inserted] = index_of.try_emplace(g, std::uint32_t(m.positions.size()));
    if (inserted) {
      const glm::dvec3 cube(2.0 * g[0] / n - 1.0, 2.0 * g[1] / n - 1.0, 2.0 * g[2] / n - 1.0);
      const glm::dvec3 d = glm::normalize(cube);
      m.positions.push_back(glm::vec3(d * radius_at(d)));
    }
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
      auto grid = [&](int i, int j) {
        std::array<int, 3> g{};
        g[std::size_t(axis)] = side ? n : 0;
        g[std::size_t(u_axis)] = i;
        g[std::size_t(v_axis)] = j;
        return vertex(g);
      };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          // u x v points along +axis, so the +side face keeps this winding and -side flips it.
          if (side)
            add_quad(m, grid(i, j), grid(i + 1, j), grid(i + 1, j + 1), grid(i, j + 1));
          else
            add_quad(m, grid(i, j), grid(i, j + 1), grid(i + 1, j + 1), grid(i + 1, j));
        }
    }
  return with_defaults(std::move(m), "blob");
}

Mesh make_hex_nut(double outer_radius, double hole_radius, double height, int points_per_side) {
  Mesh m;
  const int k = std::max(points_per_side, 1);
  const int n = 6 * k;
  std::vector<glm::dvec2> outer, inner;
  for (int side = 0; side < 6; ++side) {
    const double a0 = kPi / 3.0 * side, a1 = kPi / 3.0 * (side + 1);
    const glm::dvec2 c0(std::cos(a0), std::sin(a0)), c1(std::cos(a1), std::sin(a1));
    for (int j = 0; j < k; ++j) outer.push_back(outer_radius * glm::mix(c0, c1, double(j) / k));
  }
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    inner.push_back(hole_radius * glm::dvec2(std::cos(a), std::sin(a)));
  }
  // Rings: 0 outer bottom, 1 outer top, 2 inner bottom, 3 inner top; (x, z) from the 2D points.
  for (int ring = 0; ring < 4; ++ring)
    for (int i = 0; i < n; ++i) {
      const glm::dvec2 p = ring < 2 ? outer[std::size_t(i)] : inner[std::size_t(i)];
      m.positions.push_back(glm::vec3(p.x, (ring % 2) ? height : 0.0, -p.y));
    }
  auto v = [&](int ring, int i) { return std::uint32_t(ring * n + (i % n)); };
  for (int i = 0; i < n; ++i) {
    add_quad(m, v(0, i), v(0, i + 1), v(1, i + 1), v(1, i));  // outer wall, facing out
    add_quad(m, v(2, i), v(3, i), v(3, i + 1), v(2, i + 1));  // hole wall, facing the axis
    add_quad(m, v(1, i), v(1, i + 1), v(3, i + 1), v(3, i));  // top
    add_quad(m, v(0, i), v(2, i), v(2, i + 1), v(0, i + 1));  // bottom
  }
  return with_defaults(std::move(m), "hex_nut");
}

void set_single_object(Mesh& mesh, const std::string& name, const glm::vec3& diffuse) {
  mesh.object_ids.assign(mesh.triangles.size(), 0);
  mesh.material_ids.assign(mesh.triangles.size(), 0);
  mesh.object_names = {name};
  Material material;
  material.name = name;
  material.diffuse = diffuse;
  material.has_diffuse = true;
  mesh.materials = {material};
}

}  // namespace lw
