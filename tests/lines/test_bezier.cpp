// Bezier fitting (Schneider 1990): known shapes within tolerance, with few curves.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lines/bezier.h"
#include "stroke_fixtures.h"

namespace lw {
namespace {

std::vector<glm::dvec2> circle_points(glm::dvec2 centre, double r, int n) { return testing::circle(centre, r, n); }

double distance_to_polyline(glm::dvec2 q, const std::vector<glm::dvec2>& p) {
  double best = 1e300;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const glm::dvec2 ab = p[i + 1] - p[i];
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0 ? std::clamp(glm::dot(q - p[i], ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, glm::length(q - (p[i] + t * ab)));
  }
  return best;
}

void expect_joined(const std::vector<CubicBezier>& curves) {
  for (std::size_t i = 0; i + 1 < curves.size(); ++i)
    EXPECT_LT(glm::length(curves[i].p3 - curves[i + 1].p0), 1e-12) << "gap after curve " << i;
}

TEST(Bezier, ThousandSegmentCircleBecomesAFewCurvesWithinTolerance) {
  const glm::dvec2 centre(300, 200);
  const double r = 100, tolerance = 0.1;
  const std::vector<glm::dvec2> points = circle_points(centre, r, 1000);
  const std::vector<CubicBezier> curves = fit_bezier(points, true, {.tolerance = tolerance});
  // A cubic follows a quarter circle of radius 100 within 0.027 px, so 4 to 8 curves suffice.
  EXPECT_GE(curves.size(), 4u);
  EXPECT_LE(curves.size(), 8u);
  expect_joined(curves);
  EXPECT_LT(glm::length(curves.back().p3 - curves.front().p0), 1e-12);  // closed
  // The curve stays near the circle everywhere (not just at the input points)...
  double worst_curve = 0;
  for (const CubicBezier& c : curves)
    for (int k = 0; k <= 200; ++k)
      worst_curve = std::max(worst_curve, std::abs(glm::length(bezier_point(c, k / 200.0) - centre) - r));
  EXPECT_LT(worst_curve, tolerance);
  // ...and every input point is near the curve.
  const std::vector<glm::dvec2> flat = flatten_bezier(curves, 0.001);
  double worst_point = 0;
  for (const glm::dvec2& q : points) worst_point = std::max(worst_point, distance_to_polyline(q, flat));
  EXPECT_LT(worst_point, tolerance);
}

TEST(Bezier, SquareIsSplitAtItsFourCornersIntoStraightCurves) {
  std::vector<glm::dvec2> points;
  const glm::dvec2 corners[4] = {{10, 10}, {110, 10}, {110, 110}, {10, 110}};
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < 100; ++k)
      points.push_back(corners[side] + (corners[(side + 1) % 4] - corners[side]) * (k / 100.0));
  const std::vector<CubicBezier> curves = fit_bezier(points, true, {.tolerance = 0.05});
  ASSERT_EQ(curves.size(), 4u);
  expect_joined(curves);
  for (const CubicBezier& c : curves) {
    bool at_corner = false;
    for (const glm::dvec2& k : corners) at_corner |= glm::length(c.p0 - k) < 1e-9;
    EXPECT_TRUE(at_corner) << "curve starts at (" << c.p0.x << ", " << c.p0.y << ")";
    // Straight: the middle of the curve lies on the chord.
    const glm::dvec2 mid = bezier_point(c, 0.5);
    EXPECT_LT(glm::length(mid - 0.5 * (c.p0 + c.p3)), 0.05);
  }
}

TEST(Bezier, OpenSineWaveKeepsItsEndsAndTolerance) {
  std::vector<glm::dvec2> points;
  for (int i = 0; i <= 2000; ++i) {
    const double x = i * 0.25;
    points.push_back({x, 100 + 40 * std::sin(x / 30.0)});
  }
  const double tolerance = 0.2;
  const std::vector<CubicBezier> curves = fit_bezier(points, false, {.tolerance = tolerance});
  EXPECT_LT(curves.size(), 40u);  // 2000 segments, about 2.6 periods
  expect_joined(curves);
  EXPECT_EQ(curves.front().p0, points.front());
  EXPECT_EQ(curves.back().p3, points.back());
  const std::vector<glm::dvec2> flat = flatten_bezier(curves, 0.001);
  double worst = 0;
  for (const glm::dvec2& q : points) worst = std::max(worst, distance_to_polyline(q, flat));
  EXPECT_LT(worst, tolerance);
}

TEST(Bezier, TwoPointsGiveOneStraightCurve) {
  const std::vector<CubicBezier> curves = fit_bezier({{0, 0}, {30, 0}}, false);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_NEAR(curves[0].p1.x, 10.0, 1e-12);
  EXPECT_NEAR(curves[0].p2.x, 20.0, 1e-12);
  EXPECT_EQ(bezier_controls(curves).size(), 4u);
}

TEST(Bezier, StrokeCurvesHaveOneControlListPerStroke) {
  Stroke a, b, empty;
  for (const glm::dvec2& q : circle_points({50, 50}, 20, 200)) a.line.points.emplace_back(q, 1.0);
  a.line.closed = true;
  b.line.points = {{0, 0, 1}, {10, 0, 1}, {20, 5, 1}};
  const auto controls = fit_stroke_curves({a, b, empty}, {.tolerance = 0.1});
  ASSERT_EQ(controls.size(), 3u);
  EXPECT_EQ(controls[0].size() % 3, 1u);
  EXPECT_GE(controls[0].size(), 13u);  // at least four curves round the circle
  EXPECT_EQ(controls[1].size() % 3, 1u);
  EXPECT_TRUE(controls[2].empty());
}

}  // namespace
}  // namespace lw
