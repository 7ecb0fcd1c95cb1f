// Gaps in a drawn outline made by chain tidying (tidy_chains): a chain was dropped as "lying
// along kept strands" because its points and segment midpoints did, while the middle of one
// long segment lay along nothing. A constructed set of three strands with known cover, and the
// demo scene where the gap was seen (azimuth 300), with the visibility answers found there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "geometry/camera.h"
#include "geometry/import.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/chain.h"
#include "lines/extract.h"
#include "lines/line_types.h"
#include "lines/visibility.h"
#include "stroke_fixtures.h"
#include "test_support.h"

namespace lw {
namespace {

Polyline line(std::vector<glm::dvec2> points) {
  Polyline p;
  for (const glm::dvec2 q : points) p.points.push_back({q.x, q.y, 1.0});
  return p;
}

// ---- Three strands, the middle one bridging a hole between the other two ----
//
// Cover distance d = 2. A runs along y = 0 from x = -40 to 0 and C from x = 6 to 40: a 6 px
// hole between their ends. B runs from (-12, 0.4) to (10, 0.4) in one straight 22 px segment:
// its ends lie along A and C, and so does its midpoint (-1, 0.4), 1 px before A's end (as in
// the demo scene below), while only B draws x in (0, 6). B is the shortest and is visited
// last. Testing only points and midpoints, B was dropped and the drawing had a hole of 6 px.
TEST(OutlineGaps, StrandOverAHoleIsKeptWhenItsEndsAndMidpointLieAlongOthers) {
  const Polyline a = line({{-40, 0}, {0, 0}}), b = line({{-12, 0.4}, {10, 0.4}}), c = line({{6, 0}, {40, 0}});
  TidyReport report;
  const std::vector<Polyline> tidy = tidy_chains({a, b, c}, 2.0, &report);
  EXPECT_EQ(report.dropped_chains, 0u);
  // The whole line from -40 to 40 is drawn: no point of it farther than B's 0.4 px offset
  // from a stroke (and 6 px without B).
  double worst = 0;
  for (int k = 0; k <= 800; ++k) worst = std::max(worst, testing::distance_to_polylines({-40.0 + 0.1 * k, 0.0}, tidy));
  EXPECT_LE(worst, 0.45);
  // B's ends along A and C are trimmed (12 and 4 px long), and the three strands are joined
  // into one stroke end to end.
  EXPECT_EQ(report.trimmed_ends, 2u);
  ASSERT_EQ(tidy.size(), 1u);
  EXPECT_NEAR(std::abs(tidy[0].points.back().x - tidy[0].points.front().x), 80.0, 1e-9);
}

// The same at ten times the image scale (distance and geometry scaled alike): the answer is
// the same, so the rule depends only on the ratio of the hole to the cover distance.
TEST(OutlineGaps, StrandOverAHoleIsKeptAtAnyImageScale) {
  for (const double s : {0.1, 10.0}) {
    SCOPED_TRACE(s);
    const Polyline a = line({{-40 * s, 0}, {0, 0}}), b = line({{-12 * s, 0.4 * s}, {10 * s, 0.4 * s}}),
                   c = line({{6 * s, 0}, {40 * s, 0}});
    TidyReport report;
    const std::vector<Polyline> tidy = tidy_chains({a, b, c}, 2.0 * s, &report);
    EXPECT_EQ(report.dropped_chains, 0u);
    double worst = 0;
    for (int k = 0; k <= 800; ++k) worst = std::max(worst, testing::distance_to_polylines({(-40.0 + 0.1 * k) * s, 0.0}, tidy));
    EXPECT_LE(worst, 0.45 * s);
  }
}

// A strand lying wholly along another one is still dropped, however long its segments.
TEST(OutlineGaps, StrandWhollyAlongAnotherIsStillDropped) {
  const Polyline a = line({{-40, 0}, {40, 0}}), b = line({{-30, 1}, {30, 1}});
  TidyReport report;
  const std::vector<Polyline> tidy = tidy_chains({a, b}, 2.0, &report);
  EXPECT_EQ(report.dropped_chains, 1u);
  ASSERT_EQ(tidy.size(), 1u);
  EXPECT_EQ(tidy[0].points.size(), 2u);
}

// ---- The demo scene ----
//
// The camera is given exactly (it is what `linework render data/demo/demo.obj --azimuth 300
// --elevation 0 --size 1600x1000` framed when the gap was seen), and the edges by their
// corners in the mesh: a change of framing does not move the case away.

struct DemoView {
  Mesh mesh;
  Topology topo;
  RayScene rays;
  Camera camera;
  std::vector<FeatureEdge> features, occluders;
  DemoView() : mesh(load_mesh(testing::source_dir() / "data/demo/demo.obj")), topo(build_topology(mesh)), rays(mesh) {
    Camera intrinsics;
    intrinsics.width = 1600;
    intrinsics.height = 1000;
    intrinsics.fov_y_degrees = 30.0;
    const glm::dvec3 eye(-7.1486461734493068, 0.99435132741928101, 4.0312706239958196);
    const glm::dvec3 forward(0.8660254037844386, 0.0, -0.5);  // azimuth 300, elevation 0
    camera = look_at(eye, eye + forward, {0.0, 1.0, 0.0}, intrinsics);
    fit_clip_planes(camera, mesh_bounds(mesh));
    // The render command's lines (apps/pipeline.cpp draw_lines): default types, cusp bridges
    // on (as with tidying), contours, borders and non-manifold edges as occluders.
    const LineTypeSet occluder_types =
        LineTypeSet{}.add(LineType::contour).add(LineType::border).add(LineType::nonmanifold);
    ExtractOptions options;
    options.types.bits |= occluder_types.bits;
    options.bridge_contour_cusps = true;
    for (const FeatureEdge& f : extract_feature_lines(mesh, topo, camera, options)) {
      if (occluder_types.has(f.type)) occluders.push_back(f);
      if (default_line_types().has(f.type)) features.push_back(f);
    }
  }
  glm::dvec2 image(const glm::dvec3& p) const {
    const ImagePoint q = project(camera, p);
    return {q.x, q.y};
  }
  // The contour feature from a to b (mesh corners, either way round), or -1.
  std::ptrdiff_t contour_between(glm::dvec3 a, glm::dvec3 b) const {
    constexpr double kSameCorner = 1e-6;  // the corners are given to 9 digits
    for (std::size_t i = 0; i < features.size(); ++i) {
      const FeatureEdge& f = features[i];
      if (f.type != LineType::contour) continue;
      if ((glm::distance(f.a, a) < kSameCorner && glm::distance(f.b, b) < kSameCorner) ||
          (glm::distance(f.a, b) < kSameCorner && glm::distance(f.b, a) < kSameCorner))
        return std::ptrdiff_t(i);
    }
    return -1;
  }
};

std::vector<Polyline> visible_contours(const std::vector<Polyline>& chains) {
  std::vector<Polyline> out;
  std::copy_if(chains.begin(), chains.end(), std::back_inserter(out),
               [](const Polyline& c) { return c.type == LineType::contour && c.visible(); });
  return out;
}

// Where the image segments a-b and c-d cross (they do, in this test).
glm::dvec2 crossing_of(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d) {
  const glm::dvec2 u = b - a, v = d - c, w = c - a;
  const double s = (w.x * v.y - w.y * v.x) / (u.x * v.y - u.y * v.x);
  return a + s * u;
}

// The blob's outline had a 6.5 px gap in that render. There the contour steps from one fold to
// the next: the contour edge P is crossed in the image by the contour edge Q, which lies 0.05
// nearer the eye. Past the crossing P really is behind Q's fold: its ray meets a back face at
// 0.032 and Q's own front face at 0.058 (0.8% and 1.5% of the scene radius, 80 and 145 times
// the neighbour allowance, neither in P's fans, both hits well inside their triangles), so
// QI 2 there is right. Q is visible along its whole length and draws the outline over the
// gap; tidying dropped Q because its points and its midpoint lay beside other strands.
TEST(OutlineGaps, DemoBlobOutlineAtAzimuth300HasNoGap) {
  const DemoView view;
  const glm::dvec3 p_visible_end(-2.9956634, 1.84784997, -0.357981086), p_hidden_end(-2.96571159, 1.86615908, -0.327215642);
  const glm::dvec3 q_start(-3.02976012, 1.84083521, -0.317648858), q_far_end(-3.00134254, 1.86001968, -0.286673218);
  const std::ptrdiff_t p = view.contour_between(p_visible_end, p_hidden_end);
  const std::ptrdiff_t q = view.contour_between(q_start, q_far_end);
  ASSERT_GE(p, 0);
  ASSERT_GE(q, 0);
  const glm::dvec2 crossing =
      crossing_of(view.image(p_visible_end), view.image(p_hidden_end), view.image(q_start), view.image(q_far_end));
  const glm::dvec2 q_end = view.image(q_far_end);
  // Within the image and a few pixels long, as seen (about 15 px, crossing 9 px along P).
  ASSERT_GT(glm::distance(view.image(p_visible_end), view.image(p_hidden_end)), 5.0);
  ASSERT_GT(glm::distance(crossing, q_end), 3.0);

  VisibilityOptions all_levels;
  all_levels.cleanup = false;
  all_levels.max_qi = 100;
  const VisibilityResult exact =
      resolve_visibility(view.mesh, view.topo, view.rays, view.camera, view.features, view.occluders, all_levels);
  std::vector<EdgePiece> p_pieces, q_pieces;
  for (const EdgePiece& piece : exact.pieces) {
    if (std::ptrdiff_t(piece.feature) == p) p_pieces.push_back(piece);
    if (std::ptrdiff_t(piece.feature) == q) q_pieces.push_back(piece);
  }
  // Q: visible end to end. P: visible up to the crossing with Q, then behind two surfaces.
  ASSERT_EQ(q_pieces.size(), 1u);
  EXPECT_EQ(q_pieces[0].qi, 0);
  ASSERT_EQ(p_pieces.size(), 2u);
  const FeatureEdge& pf = view.features[std::size_t(p)];
  const glm::dvec3 split = pf.a + p_pieces[0].t1 * (pf.b - pf.a);
  EXPECT_LT(glm::distance(view.image(split), crossing), 0.01);
  const bool a_first = glm::distance(pf.a, p_visible_end) < 1e-6;  // pieces run from a to b
  EXPECT_EQ(p_pieces[a_first ? 0 : 1].qi, 0);
  EXPECT_EQ(p_pieces[a_first ? 1 : 0].qi, 2);

  // Drawn (default visibility cleanup, chains tidied at 2 px): the outline runs on over the
  // gap, no point of it farther than 0.5 px from a visible contour stroke.
  const VisibilityResult visible =
      resolve_visibility(view.mesh, view.topo, view.rays, view.camera, view.features, view.occluders);
  TidyReport report;
  const std::vector<Polyline> drawn =
      visible_contours(chain_pieces(view.camera, view.features, visible.pieces, ChainOptions{2.0}, &report));
  for (int k = 0; k <= 40; ++k) {
    const glm::dvec2 x = crossing + (q_end - crossing) * (k / 40.0);
    EXPECT_LT(testing::distance_to_polylines(x, drawn), 0.5) << "at " << x.x << ", " << x.y;
  }
  // And no stroke ends near there: the outline is one line through it.
  for (const Polyline& c : drawn) {
    if (c.closed) continue;
    for (const glm::dvec3& e : {c.points.front(), c.points.back()})
      EXPECT_GT(glm::distance(glm::dvec2(e), crossing), 20.0) << "end at " << e.x << ", " << e.y;
  }
}

}  // namespace
}  // namespace lw
