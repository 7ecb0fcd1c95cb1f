#pragma once
// Feature-line extraction on the mesh itself, per camera, never from the image.
#include <span>
#include <vector>

#include "geometry/camera.h"
#include "geometry/curvature.h"
#include "geometry/mesh.h"
#include "geometry/polyline.h"
#include "geometry/topology.h"
#include "lines/line_types.h"

namespace lw {

// mesh: the edges between front- and back-facing faces (exact contours of the polygons).
// smooth, automatic: the field rule (extract_detail.h field_facings): flat-shaded faces face
// as their planes do, all others as interpolated n.v says; run on a view mesh
// (lines/view_mesh.h refine_for_view), whose edges then follow the smooth contour. automatic
// interpolates the mesh's normals, computed split at the crease angle where it has none, so
// faceted parts bounded by creases keep mesh contours; smooth computes missing normals
// without splitting, so every part is drawn as a smooth surface.
enum class ContourMode { mesh, smooth, automatic };

struct ExtractOptions {
  LineTypeSet types = default_line_types();
  double crease_degrees = 30.0;  // ridge/valley when the dihedral angle exceeds this
  ContourMode contours = ContourMode::mesh;
  // smooth and automatic: the corner normals to interpolate (#F*3); empty: the mesh's own,
  // completed by contour_normals below.
  std::span<const glm::vec3> corner_normals;
  // smooth and automatic on a view mesh: ViewMesh::faceted_faces (#F); empty: each face tested.
  std::span<const std::uint8_t> faceted_faces;
  // smooth and automatic: the field rule's facings (#F: +1 front, -1 back, 0 none) when the
  // caller has them (ViewMesh::input_facings, found in the same pass); empty: computed here.
  std::span<const std::int8_t> facings;
  // A drawing aid for mesh contours, off by default so that contour edges stay exactly the
  // fold edges (one front- and one back-facing face). On a fine, slightly noisy mesh seen near
  // grazing, a fold can vanish for a single edge: two cusps, where the contour doubles back in
  // the image, then face each other across one edge between two front faces, and the outline
  // has a gap of one edge's length (at any resolution). When true, such an edge (see
  // bridges_contour_cusps in extract.cpp) is reported as a contour edge too, so the outline
  // runs on along it; the mesh does not fold there, so it is not an exact contour.
  bool bridge_contour_cusps = false;
  // Suggestive contours are kept where D_w k_r / (n.v) exceeds this over the squared feature
  // size (Curvature::feature_size): rtsc's sug_thresh, so 0 keeps every zero of k_r with a
  // positive derivative, and larger values keep the stronger ones.
  double suggestive_threshold = 0.01;
  // Suggestive contours whose run (segments meeting end to end, before visibility) is shorter
  // than this in the image are left out: on noisy or finely tessellated meshes most are such
  // specks (on the 1M-triangle blob at 2048 px, 33k segments in 2500 chains, nearly all noise).
  double suggestive_min_length_px = 10.0;
  // Curvature ridges and valleys are kept where |k| exceeds this over the feature size:
  // rtsc's rv_thresh.
  double curvature_line_threshold = 0.1;
  // Apparent ridges are kept where the view-dependent curvature q1 (the largest singular value
  // of the shape operator over the image plane, Judd et al. 2007) exceeds this over the feature
  // size. rtsc's ar_thresh compares q1 squared, over the squared feature size: its 0.1 is
  // about 0.32 here.
  double apparent_ridge_threshold = 0.3;
  // Apparent ridges whose run is shorter than this in the image are left out, as for
  // suggestive contours: on scans most of those below the threshold's reach are such specks.
  double apparent_min_length_px = 10.0;
};

// The normals smooth contours interpolate for this mode: the mesh's own where it has them,
// computed elsewhere (split at the crease angle for automatic, not at all for smooth).
std::vector<glm::vec3> contour_normals(const Mesh& mesh, const Topology& topology, const ExtractOptions& options);

// Is triangle f front-facing for this camera? Against the eye point for perspective, the view
// direction for orthographic; the triangle's own plane decides, so this matches the report's
// n_z > 0 test for consistently wound meshes.
bool is_front_facing(const Mesh& mesh, const Topology& topology, const Camera& camera,
                     std::uint32_t f);

// All feature edges of the requested types, in a stable order: mesh-edge types in edge
// order (type by type as listed in LineType), then intersection curves in a canonical order.
// An edge that qualifies for several types appears once per type. Mesh contours are the edges
// between a front- and a back-facing face, plus cusp bridges when options ask for them.
// Suggestive contours, curvature ridges and valleys and apparent ridges use `curvature`
// (compute_curvature of this mesh, computed once per mesh); with none given they compute it, for
// this call only.
std::vector<FeatureEdge> extract_feature_lines(const Mesh& mesh, const Topology& topology,
                                               const Camera& camera, const ExtractOptions& options);
std::vector<FeatureEdge> extract_feature_lines(const Mesh& mesh, const Topology& topology,
                                               const Camera& camera, const ExtractOptions& options,
                                               const Curvature* curvature);

// Whether the types need the mesh's Curvature.
bool needs_curvature(LineTypeSet types);
// The types that need it (suggestive, curvature-ridge, curvature-valley, apparent-ridge).
LineTypeSet curvature_line_types();

// The lines across triangles from `curvature` of those types options.types asks for, in type
// order: what extract_feature_lines appends after the mesh-edge types (the curvature types come
// last in LineType, after every edge type), so extract_feature_lines with the curvature types
// taken out, followed by this, gives extract_feature_lines' answer (without intersections).
std::vector<FeatureEdge> extract_curvature_lines(const Mesh& mesh, const Topology& topology, const Camera& camera,
                                                 const ExtractOptions& options, const Curvature& curvature);

// Camera-independent curves where surfaces of the mesh pass through each other (between
// objects and within one), as segments lying on two faces each. Deterministic order.
std::vector<FeatureEdge> find_intersection_lines(const Mesh& mesh, const Topology& topology);

}  // namespace lw
