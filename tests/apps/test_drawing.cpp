// The drawing the render command makes by default against the exact one (--join 0), on the
// demo scene: the blob's inner outline, which the exact mesh contour leaves broken for one
// edge between two cusps (see tests/lines/test_contour_gaps.cpp), is one line by default.
#include <gtest/gtest.h>

#include <algorithm>

#include "apps/pipeline.h"
#include "geometry/import.h"
#include "test_support.h"

namespace lw {
namespace {

// Open ends of visible contour chains inside the image window [lo, hi].
int visible_contour_ends_in(const LineDrawing& drawing, glm::dvec2 lo, glm::dvec2 hi) {
  int ends = 0;
  for (const Polyline& chain : drawing.chains) {
    if (chain.closed || !chain.visible() || chain.type != LineType::contour) continue;
    for (const glm::dvec3& p : {chain.points.front(), chain.points.back()})
      if (p.x >= lo.x && p.y >= lo.y && p.x <= hi.x && p.y <= hi.y) ++ends;
  }
  return ends;
}

TEST(Drawing, DemoOutlineIsUnbrokenByDefaultAndExactWithJoinZero) {
  const Mesh mesh = load_mesh(testing::source_dir() / "data/demo/demo.obj");
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);
  Camera intrinsics;  // as `linework render data/demo/demo.obj --azimuth 20 --elevation 28 --size 1600x1000`
  intrinsics.width = 1600;
  intrinsics.height = 1000;
  const Camera camera = frame_points(mesh.positions, {20.0, 28.0}, intrinsics, 0.05);
  const glm::dvec2 lo(330, 235), hi(400, 295);

  // Cusp bridges are a drawing aid for mesh contours.
  LineSettings defaults;
  defaults.extract.contours = ContourMode::mesh;
  const LineDrawing drawn = draw_lines(mesh, topology, scene, camera, defaults);
  EXPECT_EQ(visible_contour_ends_in(drawn, lo, hi), 0);

  LineSettings unbridged = defaults;
  unbridged.extract.bridge_contour_cusps = false;
  const LineDrawing gap = draw_lines(mesh, topology, scene, camera, unbridged);
  EXPECT_EQ(visible_contour_ends_in(gap, lo, hi), 2);  // the two cusps, 4.09 px apart

  // Exact chains keep exactly the fold edges: no bridges.
  LineSettings exact = defaults;
  exact.chain.join_distance_px = 0;
  const LineDrawing exact_drawing = draw_lines(mesh, topology, scene, camera, exact);
  const auto contour_count = [](const LineDrawing& d) {
    return std::count_if(d.features.begin(), d.features.end(), [](const FeatureEdge& f) { return f.type == LineType::contour; });
  };
  EXPECT_EQ(contour_count(exact_drawing), contour_count(gap));
  EXPECT_GT(contour_count(drawn), contour_count(gap));
}

}  // namespace
}  // namespace lw
