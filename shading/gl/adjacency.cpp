#include "shading/gl/adjacency.h"

#include <algorithm>

#include <tbb/parallel_for.h>

#include "geometry/error.h"
#include "geometry/normals.h"
#include "shading/shade.h"

namespace lw {

namespace {

// Corner of triangle g holding neither endpoint of the edge, or -1 if g is degenerate there.
int opposite_corner(const Mesh& mesh, std::uint32_t g, const TopoEdge& edge) {
  const glm::uvec3& t = mesh.triangles[g];
  for (int k = 0; k < 3; ++k)
    if (t[k] != edge.v0 && t[k] != edge.v1) return k;
  return -1;
}

std::uint32_t adjacent_slot_index(const Mesh& mesh, const Topology& topology, std::uint32_t f, int k) {
  const std::uint32_t own_corner = 3 * f + std::uint32_t(k);
  const std::uint32_t e = topology.face_edges[f][std::size_t(k)];
  if (e == kNoEdge) return own_corner;
  for (const std::uint32_t g : topology.faces_of(e)) {
    if (g == f) continue;
    const int corner = opposite_corner(mesh, g, topology.edges[e]);
    if (corner >= 0) return 3 * g + std::uint32_t(corner);
  }
  return own_corner;  // border: a degenerate adjacent triangle (see the header)
}

}  // namespace

std::vector<GlVertex> build_gl_vertices(const Mesh& mesh, const Topology& topology, double crease_degrees) {
  const std::size_t face_count = mesh.triangle_count();
  LW_CHECK(topology.face_edges.size() == face_count);
  const std::vector<glm::vec3> normals = complete_corner_normals(mesh, topology, crease_degrees);
  LW_CHECK(normals.size() == 3 * face_count);

  std::vector<GlVertex> vertices(3 * face_count);
  tbb::parallel_for(std::size_t(0), face_count, [&](std::size_t f) {
    const std::uint32_t material = mesh.material_ids.empty() ? 0 : mesh.material_ids[f];
    const std::uint32_t object = mesh.object_ids.empty() ? 0 : mesh.object_ids[f];
    glm::vec4 color(palette_color(object), 0.0f);
    if (material < mesh.materials.size() && mesh.materials[material].has_diffuse)
      color = glm::vec4(mesh.materials[material].diffuse, 1.0f);
    for (std::size_t k = 0; k < 3; ++k) {
      GlVertex& v = vertices[3 * f + k];
      v.position = mesh.positions[mesh.triangles[f][glm::length_t(k)]];
      v.normal = normals[3 * f + k];
      v.uv = mesh.has_uvs() ? mesh.corner_uvs[3 * f + k] : glm::vec2(0.0f);
      v.color = color;
    }
  });
  return vertices;
}

std::vector<std::uint32_t> build_adjacency_indices(const Mesh& mesh, const Topology& topology) {
  const std::size_t face_count = mesh.triangle_count();
  LW_CHECK(topology.face_edges.size() == face_count);
  std::vector<std::uint32_t> indices(6 * face_count);
  tbb::parallel_for(std::size_t(0), face_count, [&](std::size_t fi) {
    const auto f = std::uint32_t(fi);
    for (int k = 0; k < 3; ++k) {
      indices[6 * fi + 2 * std::size_t(k)] = 3 * f + std::uint32_t(k);
      indices[6 * fi + 2 * std::size_t(k) + 1] = adjacent_slot_index(mesh, topology, f, k);
    }
  });
  return indices;
}

}  // namespace lw
