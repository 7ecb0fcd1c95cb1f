#pragma once
// ViewMesh: a per-view refinement of a mesh whose own contour is the contour of the smooth
// surface the mesh stands for (ConTesse's structure: fix the mesh, then run the ordinary
// mesh-contour extraction and exact visibility on it).
//
// The smooth surface is the one the corner normals describe: n.v interpolated linearly over
// each face (Hertzmann and Zorin 2000), g(p) = n(p).(eye - p) (orthographic: n.(-forward)).
// Its contour, g = 0, crosses a face whose corners disagree in sign. refine_for_view splits
// every such face along that curve:
//   - each edge where g changes sign gets one new vertex, where g = 0 along the edge lifted
//     onto the Phong surface of its two end normals, with shape factor 1/2 (the midpoint
//     then lies on a circle through the two ends with those normals to second order: flat
//     edges undershoot a curved surface by L^2 k / 8, full Phong overshoots by as much);
//     seams (edges where the corner normals jump) and non-manifold edges are split flat;
//   - a face with two split edges becomes a triangle on one side of the new contour edge and
//     two on the other (the diagonal chosen so their planes face the eye as g says, where
//     either does), one split edge gives two triangles, three give four.
// The view mesh's contour under the field rule (extract.h, ContourMode::smooth: a smooth
// face faces the eye when its corners' g do) is then the chain of new edges, one per face the
// smooth contour crosses, with vertices on the smooth surface, so the visibility rays start
// from the surface they are tested against, not from inside the polygons.
//
// Invariants:
//   mesh.triangles[f] lies inside input face parent_faces[f] (same winding), faces in input
//   order; input vertices keep their indices, new ones follow
//   mesh.corner_normals is complete (#F*3); corner uvs are dropped (lines do not use them)
//   topology.edges[e].dihedral is the input edge's (0 inside an input face), so creases,
//   material and object lines are those of the input mesh
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "geometry/camera.h"
#include "geometry/mesh.h"
#include "geometry/polyline.h"
#include "geometry/topology.h"

namespace lw {

struct ViewMeshStats {
  std::size_t crossed_faces = 0;       // input faces the smooth contour crosses
  std::size_t split_edges = 0;         // input edges given a vertex on the contour
  std::size_t faces = 0;               // faces of the view mesh
  // View-mesh faces whose plane faces the other way than their corners' g: where the mesh is
  // too coarse for the contour's shape (ConTesse refines further there). Counted, not fixed.
  std::size_t inconsistent_faces = 0;
};

struct ViewMesh {
  Mesh mesh;
  Topology topology;
  std::vector<std::uint32_t> parent_faces;  // #F of mesh: the input face each lies in
  std::uint32_t first_new_vertex = 0;       // vertices from here on lie on the smooth contour
  // #F: 1 where the input face is flat-shaded (is_faceted), for ExtractOptions::faceted_faces:
  // a small face of the view mesh can look flat-shaded without being so.
  std::vector<std::uint8_t> faceted_faces;
  ViewMeshStats stats;
};

// Corner normals that differ by more than about 0.8 degrees count as a jump (a seam).
inline constexpr double kSameNormalCos = 0.9999;

// Whether face f is flat-shaded: its corner normals all equal its plane's normal (or it is
// degenerate). n.v is then the plane's own facing, so such faces keep the mesh rule.
bool is_faceted(const Mesh& mesh, const Topology& topology, std::span<const glm::vec3> corner_normals,
                std::uint32_t f);

// The view mesh for this camera, or nothing when the smooth contour crosses no face (the mesh
// is then its own view mesh). corner_normals: #F*3 unit normals to interpolate.
std::optional<ViewMesh> refine_for_view(const Mesh& mesh, const Topology& topology, const Camera& camera,
                                        std::span<const glm::vec3> corner_normals);

// A feature found on the view mesh in terms of the input mesh: faces its parent faces, edge
// the input edge when it is one, unsplit, else kNoEdge (a smooth contour, or part of a split
// input edge).
FeatureEdge input_feature(const ViewMesh& view, const Topology& input, const FeatureEdge& f);

// Per feature, 1 for the contour edges that run along the smooth contour (both ends on it),
// for VisibilityOptions::smooth_features.
std::vector<std::uint8_t> smooth_contour_flags(const ViewMesh& view, std::span<const FeatureEdge> features);

}  // namespace lw
