// ContourMode::automatic per region of one mesh: faceted parts bounded by creases keep their
// exact mesh contours, smooth parts get smooth contours (lines/view_mesh.h).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "geometry/normals.h"
#include "geometry/primitives.h"
#include "geometry/ray_scene.h"
#include "lines/chain.h"
#include "lines/extract.h"
#include "lines/view_mesh.h"
#include "lines/visibility.h"

namespace lw {
namespace {

Camera camera_at(const glm::dvec3& eye, const glm::dvec3& target) {
  Camera intrinsics;
  intrinsics.fov_y_degrees = 40.0;
  intrinsics.width = 1024;
  intrinsics.height = 768;
  return look_at(eye, target, {0, 1, 0}, intrinsics);
}

struct Lines {
  Mesh mesh;
  Topology topology;
  std::optional<ViewMesh> view;
  std::vector<FeatureEdge> features;  // in the view surface's ids
  std::vector<Polyline> chains;
  ViewSurface surface() const { return view ? view_surface(mesh, topology, *view) : ViewSurface(mesh, topology); }
};

// All default line types, found and resolved as the pipeline does for this mode.
Lines draw(const Mesh& mesh, const Camera& camera, ContourMode mode) {
  Lines out;
  out.mesh = mesh;
  out.topology = build_topology(mesh);
  ExtractOptions extract;
  extract.types = LineTypeSet{}.add(LineType::contour).add(LineType::border).add(LineType::ridge).add(LineType::valley);
  extract.contours = mode;
  const std::vector<glm::vec3> normals = contour_normals(out.mesh, out.topology, extract);
  if (mode != ContourMode::mesh) out.view = refine_for_view(out.mesh, out.topology, camera, normals);
  extract.corner_normals = normals;
  out.features = out.view ? extract_view_features(out.mesh, out.topology, *out.view, camera, extract)
                          : extract_feature_lines(out.mesh, out.topology, camera, extract);
  const RayScene input_scene(out.mesh);
  const RayScene scene = out.view ? view_rays(input_scene, *out.view) : RayScene(out.mesh);
  const ViewSurface surface = out.surface();
  VisibilityOptions visibility;
  std::vector<std::uint8_t> smooth;
  if (out.view) smooth = smooth_contour_flags(surface, out.features);
  visibility.smooth_features = smooth;
  const VisibilityResult result = resolve_visibility(surface, scene, camera, out.features, out.features, visibility);
  out.chains = chain_pieces(camera, out.features, result.pieces, ChainOptions{2.0});
  return out;
}

TEST(SmoothContourRegions, CubeUnderAutoIsExactlyMeshMode) {
  // Every edge a crease, no normals given: computed normals are flat per face, so no face is
  // crossed and auto draws the very same lines as mesh mode, bit for bit.
  const Mesh cube = make_box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5});
  for (const glm::dvec3 eye : {glm::dvec3(2.0, 1.5, 3.0), glm::dvec3(-3.0, 2.5, 0.4), glm::dvec3(0.01, 3.0, 0.02)}) {
    const Camera camera = camera_at(eye, {0, 0, 0});
    const Lines mesh_mode = draw(cube, camera, ContourMode::mesh);
    const Lines auto_mode = draw(cube, camera, ContourMode::automatic);
    EXPECT_FALSE(auto_mode.view.has_value());
    ASSERT_EQ(auto_mode.features.size(), mesh_mode.features.size());
    for (std::size_t i = 0; i < mesh_mode.features.size(); ++i) {
      EXPECT_EQ(auto_mode.features[i].edge, mesh_mode.features[i].edge);
      EXPECT_EQ(auto_mode.features[i].type, mesh_mode.features[i].type);
    }
    ASSERT_EQ(auto_mode.chains.size(), mesh_mode.chains.size());
    for (std::size_t i = 0; i < mesh_mode.chains.size(); ++i) EXPECT_EQ(auto_mode.chains[i].points, mesh_mode.chains[i].points);
  }
}

TEST(SmoothContourRegions, HexNutKeepsFlatFacesAndSmoothsTheBore) {
  // Flat hexagon sides meet at 60 degree creases; the bore's 24 facets meet at 15 degrees, so
  // computed normals are smooth there. Seen from above at an angle, the bore's far wall shows
  // its two vertical contour lines, the outer prism its silhouette edges.
  const double outer = 1.0, hole = 0.5, height = 0.6;
  const Mesh nut = make_hex_nut(outer, hole, height, 4);
  const Camera camera = camera_at({2.2, 2.6, 1.4}, {0, 0.3, 0});
  const Lines lines = draw(nut, camera, ContourMode::automatic);
  ASSERT_TRUE(lines.view.has_value());
  std::size_t on_bore = 0, on_prism = 0;
  const ViewSurface surface = lines.surface();
  for (const FeatureEdge& f : lines.features) {
    if (f.type != LineType::contour) continue;
    ASSERT_NE(f.edge, kNoEdge);
    const TopoEdge& e = surface.edge(f.edge);
    const bool smooth = e.v0 >= surface.first_new_vertex() && e.v1 >= surface.first_new_vertex();
    for (const glm::dvec3& p : {f.a, f.b}) {
      const double radius = std::hypot(p.x, p.z);
      const bool on_rim = std::abs(p.y) < 1e-6 || std::abs(p.y - height) < 1e-6;
      if (smooth) {
        // On the bore, lifted off its flat facets onto the circle (a flat facet's middle is
        // 0.5 (1 - cos 7.5 deg) = 0.004 inside it), except where the curve ends on a rim: the
        // rim is a crease, so the point there stays on the flat edge.
        EXPECT_NEAR(radius, hole, on_rim ? 0.0045 : 5e-4);
      } else {
        // Along input edges: the prism's, or the bore's rims (a crease between the flat top
        // and the bore, where the contour may run too), never across the bore's wall.
        EXPECT_TRUE(radius > hole + 0.1 || on_rim) << radius << " " << p.y;
      }
    }
    (smooth ? on_bore : on_prism) += 1;
  }
  EXPECT_GT(on_bore, 0u);
  EXPECT_GT(on_prism, 0u);
  // Mesh mode draws the bore's contour along facet edges instead: no point off the facets.
  const Lines mesh_mode = draw(nut, camera, ContourMode::mesh);
  for (const FeatureEdge& f : mesh_mode.features)
    if (f.type == LineType::contour) {
      EXPECT_NE(f.edge, kNoEdge);
    }
}

TEST(SmoothContourRegions, MeshModeIsTheFoldRule) {
  // --contours mesh stays the exact mesh contour: edges between a front and a back face.
  const Mesh torus = make_torus(1.0, 0.4, 48, 24);
  const Topology topology = build_topology(torus);
  const Camera camera = camera_at({1.638, 2.294, 2.837}, {0, 0, 0});
  ExtractOptions extract;
  extract.types = LineTypeSet{}.add(LineType::contour);
  extract.contours = ContourMode::mesh;
  const std::vector<FeatureEdge> features = extract_feature_lines(torus, topology, camera, extract);
  ASSERT_FALSE(features.empty());
  std::size_t folds = 0;
  for (std::uint32_t e = 0; e < topology.edges.size(); ++e) {
    const TopoEdge& edge = topology.edges[e];
    folds += is_front_facing(torus, topology, camera, edge.face0) != is_front_facing(torus, topology, camera, edge.face1);
  }
  EXPECT_EQ(features.size(), folds);
  for (const FeatureEdge& f : features) {
    const TopoEdge& edge = topology.edges[f.edge];
    EXPECT_NE(is_front_facing(torus, topology, camera, edge.face0), is_front_facing(torus, topology, camera, edge.face1));
  }
}

}  // namespace
}  // namespace lw
