// The curvature lines with smooth contours (the default, --contours auto): they are found on
// the input mesh and drawn on the view surface, where the faces the smooth contour crosses are
// replaced by new ones. A suggestive contour ends where it meets the contour, so some of its
// segments lie on replaced faces; their visibility must come out as on the plain mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "apps/pipeline.h"
#include "lines/extract.h"
#include "geometry/curvature.h"
#include "geometry/normals.h"
#include "geometry/primitives.h"
#include "lines/view_mesh.h"

namespace lw {
namespace {

double image_length(const LineDrawing& drawing, LineType type, bool visible) {
  double total = 0.0;
  for (const Polyline& chain : drawing.chains) {
    if (chain.type != type || chain.visible() != visible) continue;
    for (std::size_t i = 1; i < chain.points.size(); ++i)
      total += glm::distance(glm::dvec2(chain.points[i - 1]), glm::dvec2(chain.points[i]));
  }
  return total;
}

struct Lengths {
  double visible = 0.0, hidden = 0.0;
  long on_replaced = 0;  // suggestive segments on faces the view mesh replaced
};

// The tests' camera: 1200x900 at 30 degrees, 6 units from the torus's centre along
// (0.3, elevation, 1), its clip planes fitted to the torus.
Camera torus_camera(const Mesh& torus, double elevation) {
  Camera intrinsics;
  intrinsics.width = 1200;
  intrinsics.height = 900;
  intrinsics.fov_y_degrees = 30.0;
  Camera camera = look_at(6.0 * glm::normalize(glm::dvec3(0.3, elevation, 1.0)), {0, 0, 0}, {0, 1, 0}, intrinsics);
  fit_clip_planes(camera, mesh_bounds(torus));
  return camera;
}

// Visible and hidden suggestive-contour length of a torus seen from (0.3, elevation, 1), on the
// mesh (mesh contours) or on the view surface (automatic contours).
Lengths suggestive_lengths(int segments, double elevation, ContourMode contours) {
  const Mesh torus = make_torus(1.0, 0.35, 2 * segments, segments);
  const Topology topology = build_topology(torus);
  const RayScene scene(torus);
  const Curvature curvature = compute_curvature(torus, topology);
  const Camera camera = torus_camera(torus, elevation);
  LineSettings settings;
  settings.extract.types = LineTypeSet{}.add(LineType::contour).add(LineType::suggestive);
  settings.extract.suggestive_min_length_px = 0.0;
  settings.extract.contours = contours;
  settings.visibility.max_qi = 1000;  // the hidden chains too, to weigh both
  settings.chain.join_distance_px = 0.0;
  const LineDrawing drawing = draw_lines(torus, topology, scene, camera, settings, {}, &curvature);
  Lengths out{image_length(drawing, LineType::suggestive, true), image_length(drawing, LineType::suggestive, false)};
  if (contours == ContourMode::mesh) return out;
  EXPECT_TRUE(drawing.view_mesh);
  const std::optional<ViewMesh> view =
      refine_for_view(torus, topology, camera, complete_corner_normals(torus, topology, 30.0));
  EXPECT_TRUE(view);
  if (!view) return out;
  out.on_replaced = std::count_if(drawing.features.begin(), drawing.features.end(), [&](const FeatureEdge& f) {
    return f.type == LineType::suggestive && view->replaced[f.faces[0]] != 0;
  });
  return out;
}

TEST(CurvatureViewSurface, SuggestiveContoursOnReplacedFacesKeepTheirVisibility) {
  const Lengths mesh = suggestive_lengths(48, 0.35, ContourMode::mesh);
  const Lengths view = suggestive_lengths(48, 0.35, ContourMode::automatic);
  EXPECT_GT(view.on_replaced, 0);  // the case is real
  ASSERT_GT(mesh.visible, 100.0);
  EXPECT_NEAR(view.visible, mesh.visible, 0.01 * mesh.visible);
  EXPECT_NEAR(view.hidden, mesh.hidden, 0.01 * mesh.visible);
}

// Lower, the suggestive contours end at cusps of the contour; there the smooth outline, not the
// polygons', decides where they pass behind it (a few pixels of a 50 px line), but every
// segment is still drawn, visible or hidden.
TEST(CurvatureViewSurface, SuggestiveContoursMeetingTheOutlineAreAllDrawn) {
  for (const int segments : {48, 96, 192}) {
    const Lengths mesh = suggestive_lengths(segments, 0.12, ContourMode::mesh);
    const Lengths view = suggestive_lengths(segments, 0.12, ContourMode::automatic);
    const double total = mesh.visible + mesh.hidden;
    ASSERT_GT(total, 30.0) << segments;
    EXPECT_NEAR(view.visible + view.hidden, total, 0.005 * total) << segments;
    EXPECT_NEAR(view.visible, mesh.visible, 0.15 * total) << segments;
  }
}

bool same_feature(const FeatureEdge& x, const FeatureEdge& y) {
  return x.a == y.a && x.b == y.b && x.type == y.type && x.edge == y.edge && x.faces == y.faces;
}

// With a view mesh the input's edge lines are found alongside its refinement and its curvature
// lines after it, appended (they come after every edge type in extraction's order). Asking for
// curvature lines must change nothing else in the drawing's features, and give extraction's own
// curvature lines of the input mesh, in its order, as one block after the input's edge lines.
TEST(CurvatureViewSurface, CurvatureLinesAreExtractionsAppendedToTheEdgeLines) {
  const Mesh torus = make_torus(1.0, 0.35, 96, 48);
  const Topology topology = build_topology(torus);
  const RayScene scene(torus);
  const Curvature curvature = compute_curvature(torus, topology);
  const Camera camera = torus_camera(torus, 0.35);
  LineSettings plain;
  plain.extract.types = LineTypeSet{}.add(LineType::contour).add(LineType::border).add(LineType::ridge).add(LineType::valley);
  // Ridges between the rings of this coarse torus (7.5 degrees apart), with smooth normals
  // still: edge lines of the input come first.
  plain.extract.crease_degrees = 5.0;
  plain.extract.suggestive_min_length_px = 0.0;
  LineSettings curved = plain;
  curved.extract.types.add(LineType::suggestive).add(LineType::curvature_ridge);
  const std::vector<glm::vec3> normals = complete_corner_normals(torus, topology, 30.0);
  const LineDrawing without = draw_lines(torus, topology, scene, camera, plain, normals, &curvature);
  const LineDrawing with = draw_lines(torus, topology, scene, camera, curved, normals, &curvature);
  ASSERT_TRUE(with.view_mesh);

  ExtractOptions options = curved.extract;
  options.contours = ContourMode::mesh;
  const std::vector<FeatureEdge> expected = extract_curvature_lines(torus, topology, camera, options, curvature);
  ASSERT_GT(std::count_if(expected.begin(), expected.end(), [](const FeatureEdge& f) { return f.type == LineType::suggestive; }), 20);
  ASSERT_GT(std::count_if(expected.begin(), expected.end(), [](const FeatureEdge& f) { return f.type == LineType::curvature_ridge; }), 20);

  const auto is_curvature_line = [](const FeatureEdge& f) { return needs_curvature(LineTypeSet{}.add(f.type)); };
  const auto first = std::find_if(with.features.begin(), with.features.end(), is_curvature_line);
  ASSERT_NE(first, with.features.end());
  const std::size_t at = std::size_t(first - with.features.begin());
  ASSERT_LE(at + expected.size(), with.features.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    ASSERT_TRUE(same_feature(with.features[at + i], expected[i])) << "curvature line " << i;
  // The rest, before and after the block, is the drawing without curvature lines.
  std::vector<FeatureEdge> rest(with.features.begin(), first);
  rest.insert(rest.end(), first + std::ptrdiff_t(expected.size()), with.features.end());
  ASSERT_EQ(rest.size(), without.features.size());
  EXPECT_GT(at, 0u);  // input edge lines before the block
  EXPECT_LT(at, rest.size());  // and the view mesh's own lines after it
  for (std::size_t i = 0; i < rest.size(); ++i) ASSERT_TRUE(same_feature(rest[i], without.features[i])) << "edge line " << i;
}

}  // namespace
}  // namespace lw
