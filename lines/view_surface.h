#pragma once
// ViewSurface: the surface visibility runs on, by face, vertex and edge number: an input mesh
// with its topology, or that mesh with some faces replaced by a view mesh's patch
// (lines/view_mesh.h) without copying the input. Ids:
//   faces     [0, F) input faces (those the patch replaces are never hit, see RayScene::layered),
//             [F, F + C) the patch's new faces
//   vertices  [0, V) input vertices, [V, V + N) new ones on the smooth contour
//   edges     [0, E) input edges (their faces as the patch sees them where it touches them),
//             E + e for edge e of the patch's own topology that is no input edge
// A plain mesh is the view surface of no patch; then every accessor is the mesh's own.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <utility>

#include "geometry/mesh.h"
#include "geometry/topology.h"

namespace lw {

// The patch, in the ids above (filled by refine_for_view; see ViewMesh).
struct SurfacePatch {
  std::span<const std::uint8_t> replaced;      // #F: 1 where the patch replaces the input face
  std::span<const glm::uvec3> triangles;       // #C, in surface vertex ids
  std::span<const std::uint32_t> parents;      // #C: the input face each lies in (ascending)
  std::span<const glm::dvec3> face_normals;    // #C
  std::span<const glm::vec3> positions;        // #N new vertices
  std::span<const std::array<std::uint32_t, 3>> face_edges;  // #C, in surface edge ids
  std::span<const TopoEdge> edges;             // patch topology's edges, in surface ids
  std::span<const std::uint32_t> edge_face_offsets;  // patch topology's CSR
  std::span<const std::uint32_t> edge_faces;         // ... in surface face ids
  // Input edges the patch touches (a new face lies on them), sorted: (edge, patch edge).
  std::span<const std::pair<std::uint32_t, std::uint32_t>> input_edges;
};

class ViewSurface {
 public:
  ViewSurface(const Mesh& mesh, const Topology& topology) : mesh_(mesh), topology_(topology) {
    F_ = std::uint32_t(mesh.triangle_count());
    V_ = std::uint32_t(mesh.vertex_count());
    E_ = std::uint32_t(topology.edges.size());
  }
  ViewSurface(const Mesh& mesh, const Topology& topology, const SurfacePatch& patch)
      : ViewSurface(mesh, topology) {
    patch_ = patch;
  }

  const Mesh& input_mesh() const { return mesh_; }
  const Topology& input_topology() const { return topology_; }
  bool has_patch() const { return !patch_.triangles.empty(); }

  std::size_t face_count() const { return std::size_t(F_) + patch_.triangles.size(); }
  std::size_t vertex_count() const { return std::size_t(V_) + patch_.positions.size(); }
  std::uint32_t first_new_face() const { return F_; }
  std::uint32_t first_new_vertex() const { return V_; }
  std::uint32_t first_new_edge() const { return E_; }

  // The input face a surface face lies in (itself for an input face).
  std::uint32_t input_face(std::uint32_t f) const { return f < F_ ? f : patch_.parents[f - F_]; }
  bool replaced(std::uint32_t f) const { return f < F_ && !patch_.replaced.empty() && patch_.replaced[f]; }
  glm::uvec3 triangle(std::uint32_t f) const { return f < F_ ? mesh_.triangles[f] : patch_.triangles[f - F_]; }
  glm::dvec3 position(std::uint32_t v) const {
    return glm::dvec3(v < V_ ? mesh_.positions[v] : patch_.positions[v - V_]);
  }
  glm::dvec3 corner(std::uint32_t f, int k) const { return position(triangle(f)[k]); }
  const glm::dvec3& face_normal(std::uint32_t f) const {
    return f < F_ ? topology_.face_normals[f] : patch_.face_normals[f - F_];
  }
  std::uint32_t face_edge(std::uint32_t f, int k) const {
    return f < F_ ? topology_.face_edges[f][std::size_t(k)] : patch_.face_edges[f - F_][std::size_t(k)];
  }
  // v0, v1, face_count, consistent: as in Topology; face0 and face1 of an input edge the patch
  // touches are the input's (use faces_of).
  const TopoEdge& edge(std::uint32_t e) const { return e < E_ ? topology_.edges[e] : patch_.edges[e - E_]; }
  std::span<const std::uint32_t> faces_of(std::uint32_t e) const {
    if (e >= E_) return patch_faces(e - E_);
    if (!patch_.input_edges.empty()) {
      const auto it = std::lower_bound(patch_.input_edges.begin(), patch_.input_edges.end(), e,
                                       [](const auto& x, std::uint32_t key) { return x.first < key; });
      if (it != patch_.input_edges.end() && it->first == e) return patch_faces(it->second);
    }
    return topology_.faces_of(e);
  }
  // Calls fn(g) for each new face inside input face f.
  template <typename Fn>
  void for_each_new_face_of(std::uint32_t f, Fn&& fn) const {
    const auto [lo, hi] = std::equal_range(patch_.parents.begin(), patch_.parents.end(), f);
    for (auto it = lo; it != hi; ++it) fn(F_ + std::uint32_t(it - patch_.parents.begin()));
  }
  // Calls fn(f) for every face that is there (not replaced), in id order.
  template <typename Fn>
  void for_each_face(Fn&& fn) const {
    for (std::uint32_t f = 0; f < F_; ++f)
      if (!replaced(f)) fn(f);
    for (std::uint32_t f = F_; f < face_count(); ++f) fn(f);
  }

 private:
  std::span<const std::uint32_t> patch_faces(std::uint32_t local_edge) const {
    return {patch_.edge_faces.data() + patch_.edge_face_offsets[local_edge],
            patch_.edge_faces.data() + patch_.edge_face_offsets[local_edge + 1]};
  }

  const Mesh& mesh_;
  const Topology& topology_;
  SurfacePatch patch_;
  std::uint32_t F_ = 0, V_ = 0, E_ = 0;
};

}  // namespace lw
