// The drawing the render command makes by default against the exact one (--join 0), on the
// demo scene: the blob's inner outline, which the exact mesh contour leaves broken for one
// edge between two cusps (see tests/lines/test_contour_gaps.cpp), is one line by default.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "apps/pipeline.h"
#include "lines/bezier.h"
#include "geometry/import.h"
#include "geometry/primitives.h"
#include "test_support.h"

namespace lw {
namespace {

// Open ends of visible contour chains within radius_px of where `point` projects.
int visible_contour_ends_near(const LineDrawing& drawing, const Camera& camera, const glm::dvec3& point, double radius_px) {
  const ImagePoint centre = project(camera, point);
  int ends = 0;
  for (const Polyline& chain : drawing.chains) {
    if (chain.closed || !chain.visible() || chain.type != LineType::contour) continue;
    for (const glm::dvec3& p : {chain.points.front(), chain.points.back()})
      if (glm::distance(glm::dvec2(p), glm::dvec2(centre.x, centre.y)) <= radius_px) ++ends;
  }
  return ends;
}

// The camera is given exactly (what `linework render data/demo/demo.obj --azimuth 20
// --elevation 28 --size 1600x1000` framed), and the place by the point of the blob's surface
// between the two cusps: a change of framing does not move the case away.
TEST(Drawing, DemoOutlineIsUnbrokenByDefaultAndExactWithJoinZero) {
  const Mesh mesh = load_mesh(testing::source_dir() / "data/demo/demo.obj");
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);
  Camera intrinsics;
  intrinsics.width = 1600;
  intrinsics.height = 1000;
  intrinsics.fov_y_degrees = 30.0;
  const glm::dvec3 eye(3.1283132201451789, 5.6774806938184366, 8.262139260808361);
  const glm::dvec3 forward(-0.30198586225866442, -0.46947156278589081, -0.8296993375502143);
  Camera camera = look_at(eye, eye + forward, {0.0, 1.0, 0.0}, intrinsics);
  fit_clip_planes(camera, mesh_bounds(mesh));
  // The two cusps where the unbridged outline stops, 4.09 px apart in this view.
  const glm::dvec3 cusp_a(-2.49085093, 1.98234212, -0.0654894784), cusp_b(-2.49281859, 1.96463203, -0.10718134);
  const glm::dvec3 between = 0.5 * (cusp_a + cusp_b);
  constexpr double kNear = 20.0;  // px: the cusps and nothing else (the next outline end is far)

  // Cusp bridges are a drawing aid for mesh contours.
  LineSettings defaults;
  defaults.extract.contours = ContourMode::mesh;
  const LineDrawing drawn = draw_lines(mesh, topology, scene, camera, defaults);
  EXPECT_EQ(visible_contour_ends_near(drawn, camera, between, kNear), 0);

  LineSettings unbridged = defaults;
  unbridged.extract.bridge_contour_cusps = false;
  const LineDrawing gap = draw_lines(mesh, topology, scene, camera, unbridged);
  EXPECT_EQ(visible_contour_ends_near(gap, camera, between, kNear), 2);
  EXPECT_EQ(visible_contour_ends_near(gap, camera, cusp_a, 0.5), 1);
  EXPECT_EQ(visible_contour_ends_near(gap, camera, cusp_b, 0.5), 1);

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

// Segments of polylines bucketed in a grid of square cells, for distance queries up to a bound.
class SegmentBuckets {
 public:
  SegmentBuckets(const std::vector<glm::dvec2>& points, bool closed, double cell) : points_(points), cell_(cell) {
    const std::size_t n = points.size();
    for (std::size_t i = 0; i + 1 < n + (closed ? 1 : 0); ++i) {
      const glm::dvec2 a = points[i], b = points[(i + 1) % n];
      for (long x = key(std::min(a.x, b.x)); x <= key(std::max(a.x, b.x)); ++x)
        for (long y = key(std::min(a.y, b.y)); y <= key(std::max(a.y, b.y)); ++y) cells_[pack(x, y)].push_back(i);
    }
  }
  // Distance from q to the nearest segment, or `bound` when none lies within it.
  double distance(glm::dvec2 q, double bound) const {
    double best = bound;
    const long r = long(std::ceil(bound / cell_));
    for (long x = key(q.x) - r; x <= key(q.x) + r; ++x)
      for (long y = key(q.y) - r; y <= key(q.y) + r; ++y) {
        const auto it = cells_.find(pack(x, y));
        if (it == cells_.end()) continue;
        for (const std::size_t i : it->second) {
          const glm::dvec2 a = points_[i], b = points_[(i + 1) % points_.size()], d = b - a;
          const double len2 = glm::dot(d, d);
          const double t = len2 > 0 ? std::clamp(glm::dot(q - a, d) / len2, 0.0, 1.0) : 0.0;
          best = std::min(best, glm::length(q - (a + t * d)));
        }
      }
    return best;
  }

 private:
  long key(double v) const { return long(std::floor(v / cell_)); }
  static long long pack(long x, long y) { return (static_cast<long long>(x) << 32) ^ static_cast<long long>(y & 0xffffffff); }
  const std::vector<glm::dvec2>& points_;
  double cell_;
  std::unordered_map<long long, std::vector<std::size_t>> cells_;
};

// --curves TOL keeps its tolerance: on every chain of a corpus of drawings (smooth and faceted
// meshes, several views, tidied and exact chains), the fitted curve lies within TOL of its
// polyline and the polyline within TOL of the curve (both ways: a curve that bulges between the
// points, cuts a corner or makes a lens where strands double back fails the first).
TEST(Drawing, FittedCurvesStayWithinTheirToleranceOnACorpus) {
  std::vector<std::pair<std::string, Mesh>> corpus;
  corpus.emplace_back("demo", load_mesh(testing::source_dir() / "data/demo/demo.obj"));
  corpus.emplace_back("torus", make_torus(1.0, 0.4, 48, 24));
  corpus.emplace_back("hex nut", make_hex_nut(1.0, 0.5, 0.6, 4));
  corpus.emplace_back("blob", make_blob(20000));
  std::size_t chains = 0;
  for (const auto& [name, mesh] : corpus) {
    const Topology topology = build_topology(mesh);
    const RayScene scene(mesh);
    Camera intrinsics;
    intrinsics.width = 800;
    intrinsics.height = 600;
    for (const ViewAngles view : {ViewAngles{20, 28}, ViewAngles{135, 10}, ViewAngles{300, 0}})
      for (const double join : {2.0, 0.0}) {
        const Camera camera = frame_points(mesh.positions, view, intrinsics, 0.05);
        LineSettings settings;
        settings.chain.join_distance_px = join;
        const LineDrawing drawing = draw_lines(mesh, topology, scene, camera, settings);
        for (const Polyline& chain : drawing.chains) {
          if (chain.points.size() < 3) continue;
          ++chains;
          std::vector<glm::dvec2> points;
          for (const glm::dvec3& p : chain.points) points.emplace_back(p.x, p.y);
          const SegmentBuckets polyline(points, chain.closed, 4.0);
          for (const double tolerance : {0.25, 1.0}) {
            const std::vector<CubicBezier> curves = fit_bezier(chain, {.tolerance = tolerance});
            const std::vector<glm::dvec2> flat = flatten_bezier(curves, tolerance / 50);
            const SegmentBuckets curve(flat, false, 4.0);
            double curve_to_line = 0, line_to_curve = 0;
            for (const glm::dvec2 q : flat) curve_to_line = std::max(curve_to_line, polyline.distance(q, 10 * tolerance));
            for (const glm::dvec2 q : points) line_to_curve = std::max(line_to_curve, curve.distance(q, 10 * tolerance));
            // The curve is checked at samples 1/4 segment apart: allow what it can bend between.
            EXPECT_LE(curve_to_line, 1.1 * tolerance) << name << " az " << view.azimuth_degrees << " join " << join
                                                      << ": a chain of " << points.size() << " points";
            EXPECT_LE(line_to_curve, 1.02 * tolerance + tolerance / 50) << name << " az " << view.azimuth_degrees
                                                                           << " join " << join;
          }
        }
      }
  }
  EXPECT_GT(chains, 100u);
}

// A library reports what it noticed in its result, and the command prints it: an intersection
// search cut short by its budget is a warning in the drawing, not a line on stderr.
TEST(Drawing, IntersectionSearchCutShortIsAWarningInTheResult) {
  Mesh mesh = make_uv_sphere({0, 0, 0}, 1.0, 12, 24);
  append_mesh(mesh, make_uv_sphere({0.8, 0, 0}, 1.0, 12, 24));  // two spheres through each other
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);
  Camera intrinsics;
  intrinsics.width = 400;
  intrinsics.height = 300;
  const Camera camera = frame_points(mesh.positions, {20.0, 28.0}, intrinsics, 0.05);

  LineSettings roomy;
  const LineDrawing full = draw_lines(mesh, topology, scene, camera, roomy);
  ASSERT_TRUE(full.intersections);
  EXPECT_FALSE(full.intersections->budget_exhausted);
  EXPECT_TRUE(full.warnings.empty());
  EXPECT_TRUE(std::any_of(full.chains.begin(), full.chains.end(), [](const Polyline& c) { return c.type == LineType::intersection; }));

  LineSettings starved;
  starved.intersections.work_per_face = 0;
  starved.intersections.min_work = 1;
  const LineDrawing cut = draw_lines(mesh, topology, scene, camera, starved);
  ASSERT_TRUE(cut.intersections);
  EXPECT_TRUE(cut.intersections->budget_exhausted);
  ASSERT_EQ(cut.warnings.size(), 1u);
  EXPECT_NE(cut.warnings[0].find("intersection lines may be incomplete"), std::string::npos);
}

}  // namespace
}  // namespace lw
