#pragma once
// The invariants of an imported Mesh and of its Topology (geometry/mesh.h, geometry/topology.h),
// as checks that return a description of the first violation, or "" when all hold. Shared by
// the pathological-mesh tests (tests/geometry) and the real-mesh corpus test (tests/apps).
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "geometry/mesh.h"
#include "geometry/topology.h"

namespace lw::robust {

inline std::string mesh_violation(const Mesh& mesh) {
  const std::size_t faces = mesh.triangles.size(), vertices = mesh.positions.size();
  if (faces == 0) return "no triangles";
  for (std::size_t v = 0; v < vertices; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mesh.positions[v][k])) return "vertex " + std::to_string(v) + " is not finite";
  for (std::size_t f = 0; f < faces; ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[f][k] >= vertices) return "triangle " + std::to_string(f) + " has an index out of range";
  if (mesh.has_normals() && mesh.corner_normals.size() != 3 * faces) return "corner normals not 3 per triangle";
  for (const glm::vec3& n : mesh.corner_normals)
    if (!(std::abs(glm::length(n) - 1.0f) < 1e-3f)) return "a corner normal is not unit length";
  if (mesh.has_uvs() && mesh.corner_uvs.size() != 3 * faces) return "corner uvs not 3 per triangle";
  if (mesh.object_ids.size() != faces || mesh.material_ids.size() != faces) return "ids not one per triangle";
  for (std::size_t f = 0; f < faces; ++f)
    if (mesh.object_ids[f] >= mesh.object_names.size() || mesh.material_ids[f] >= mesh.materials.size())
      return "triangle " + std::to_string(f) + " has an id out of range";
  // Import drops vertices no triangle uses.
  std::vector<std::uint8_t> used(vertices, 0);
  for (const glm::uvec3& t : mesh.triangles) used[t.x] = used[t.y] = used[t.z] = 1;
  for (std::size_t v = 0; v < vertices; ++v)
    if (!used[v]) return "vertex " + std::to_string(v) + " is not used by any triangle";
  return "";
}

inline std::string topology_violation(const Mesh& mesh, const Topology& topo) {
  const std::size_t faces = mesh.triangles.size();
  if (topo.face_edges.size() != faces || topo.face_normals.size() != faces) return "per-face arrays not #F long";
  if (topo.edge_face_offsets.size() != topo.edges.size() + 1) return "edge_face_offsets not #E + 1 long";
  if (topo.edge_face_offsets.front() != 0 || topo.edge_face_offsets.back() != topo.edge_faces.size())
    return "edge_face_offsets do not span edge_faces";
  for (std::size_t e = 0; e < topo.edges.size(); ++e) {
    const TopoEdge& edge = topo.edges[e];
    const std::string at = "edge " + std::to_string(e) + ": ";
    if (!(edge.v0 < edge.v1)) return at + "v0 >= v1";
    if (edge.v1 >= mesh.positions.size()) return at + "vertex out of range";
    if (e > 0 && !(std::pair(topo.edges[e - 1].v0, topo.edges[e - 1].v1) < std::pair(edge.v0, edge.v1)))
      return at + "edges not sorted by (v0, v1) or listed twice";
    const auto around = topo.faces_of(std::uint32_t(e));
    if (edge.face_count < 1 || edge.face_count != around.size()) return at + "face_count does not match its faces";
    if (edge.face0 != around[0]) return at + "face0 is not the first face";
    if (edge.is_border() != (edge.face1 == kNoFace)) return at + "face1 set on a border or missing otherwise";
    if (edge.face_count >= 2 && edge.face1 != around[1]) return at + "face1 is not the second face";
    for (std::uint32_t f : around) {
      if (f >= faces) return at + "face out of range";
      const glm::uvec3& t = mesh.triangles[f];
      const bool has0 = t.x == edge.v0 || t.y == edge.v0 || t.z == edge.v0;
      const bool has1 = t.x == edge.v1 || t.y == edge.v1 || t.z == edge.v1;
      if (!has0 || !has1) return at + "a face around it does not contain both its vertices";
    }
    if (!std::isfinite(edge.dihedral) || edge.dihedral < 0.0 || edge.dihedral > 3.14159266)
      return at + "dihedral angle outside [0, pi]";
    if (!edge.is_manifold() && edge.dihedral != 0.0) return at + "dihedral set on a border or non-manifold edge";
  }
  for (std::size_t f = 0; f < faces; ++f) {
    const glm::uvec3& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3], e = topo.face_edges[f][std::size_t(k)];
      if (a == b) {
        if (e != kNoEdge) return "face " + std::to_string(f) + ": an edge between equal vertices";
        continue;
      }
      if (e >= topo.edges.size()) return "face " + std::to_string(f) + ": face_edges missing";
      if (topo.edges[e].v0 != std::min(a, b) || topo.edges[e].v1 != std::max(a, b))
        return "face " + std::to_string(f) + ": face_edges names the wrong edge";
    }
    const glm::dvec3& n = topo.face_normals[f];
    const double len = glm::length(n);
    if (!(len == 0.0 || std::abs(len - 1.0) < 1e-9)) return "face " + std::to_string(f) + ": normal neither unit nor zero";
  }
  return "";
}

}  // namespace lw::robust
