#include "geometry/topology.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

namespace lw {

namespace {

struct CornerEdge {
  std::uint64_t key;   // (min vertex << 32) | max vertex
  std::uint32_t face;
  std::uint8_t corner; // edge from corner k to corner k+1
  bool forward;        // traversed from the smaller to the larger vertex

  bool operator<(const CornerEdge& o) const {
    return key != o.key ? key < o.key : (face != o.face ? face < o.face : corner < o.corner);
  }
};

std::vector<CornerEdge> collect_corner_edges(const Mesh& mesh) {
  std::vector<CornerEdge> corners;
  corners.reserve(mesh.triangles.size() * 3);
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const glm::uvec3& t = mesh.triangles[f];
    for (std::uint8_t k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      corners.push_back({(std::uint64_t(lo) << 32) | hi, f, k, a < b});
    }
  }
  tbb::parallel_sort(corners.begin(), corners.end());
  return corners;
}

// Dihedral angle and convexity of a manifold edge from its two face normals. When the two
// windings disagree, face1's normal is flipped so the angle measures the surface's bend, not
// the file's orientation mistake.
void set_dihedral(const Mesh& mesh, const std::vector<glm::dvec3>& normals, TopoEdge& e) {
  glm::dvec3 n0 = normals[e.face0];
  glm::dvec3 n1 = normals[e.face1];
  if (n0 == glm::dvec3(0.0) || n1 == glm::dvec3(0.0)) return;
  if (!e.consistent) n1 = -n1;
  e.dihedral = std::acos(std::clamp(glm::dot(n0, n1), -1.0, 1.0));
  const glm::dvec3 edge_point = mesh.position(e.v0);
  const glm::dvec3 other = mesh.position(opposite_vertex(mesh, e.face1, e));
  e.convex = glm::dot(other - edge_point, n0) <= 0.0;
}

}  // namespace

std::uint32_t opposite_vertex(const Mesh& mesh, std::uint32_t f, const TopoEdge& e) {
  const glm::uvec3& t = mesh.triangles[f];
  for (int k = 0; k < 3; ++k)
    if (t[k] != e.v0 && t[k] != e.v1) return t[k];
  return t[0];
}

Topology build_topology(const Mesh& mesh) {
  Topology topo;
  const std::size_t face_count = mesh.triangles.size();
  topo.face_normals.resize(face_count);
  tbb::parallel_for(std::size_t(0), face_count,
                    [&](std::size_t f) { topo.face_normals[f] = face_normal(mesh, std::uint32_t(f)); });

  const std::vector<CornerEdge> corners = collect_corner_edges(mesh);
  topo.face_edges.assign(face_count, {kNoEdge, kNoEdge, kNoEdge});
  topo.edge_faces.reserve(corners.size());
  topo.edge_face_offsets.reserve(corners.size() / 2 + 2);
  for (std::size_t i = 0; i < corners.size();) {
    std::size_t j = i;
    while (j < corners.size() && corners[j].key == corners[i].key) ++j;
    const auto e = std::uint32_t(topo.edges.size());
    TopoEdge edge;
    edge.v0 = std::uint32_t(corners[i].key >> 32);
    edge.v1 = std::uint32_t(corners[i].key & 0xffffffffu);
    edge.face_count = std::uint32_t(j - i);
    edge.face0 = corners[i].face;
    if (edge.face_count >= 2) edge.face1 = corners[i + 1].face;
    edge.consistent = edge.face_count != 2 || corners[i].forward != corners[i + 1].forward;
    topo.edge_face_offsets.push_back(std::uint32_t(topo.edge_faces.size()));
    for (std::size_t k = i; k < j; ++k) {
      topo.edge_faces.push_back(corners[k].face);
      topo.face_edges[corners[k].face][corners[k].corner] = e;
    }
    topo.edges.push_back(edge);
    i = j;
  }
  topo.edge_face_offsets.push_back(std::uint32_t(topo.edge_faces.size()));

  tbb::parallel_for(std::size_t(0), topo.edges.size(), [&](std::size_t e) {
    if (topo.edges[e].is_manifold()) set_dihedral(mesh, topo.face_normals, topo.edges[e]);
  });
  return topo;
}

std::size_t Topology::border_edge_count() const {
  return std::size_t(std::count_if(edges.begin(), edges.end(), [](const TopoEdge& e) { return e.is_border(); }));
}

std::size_t Topology::nonmanifold_edge_count() const {
  return std::size_t(
      std::count_if(edges.begin(), edges.end(), [](const TopoEdge& e) { return e.is_nonmanifold(); }));
}

}  // namespace lw
