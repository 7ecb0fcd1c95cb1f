// Plotter mode: merged chains, removed duplicates, simplification within tolerance, and less
// pen-up travel than the input order, without losing drawn length.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include "lines/plot_paths.h"
#include "lines/plotter.h"
#include "lines/plotter_svg.h"

namespace lw {
namespace {

Stroke segment_stroke(std::vector<glm::dvec2> points, LineType type = LineType::contour, bool closed = false) {
  Stroke s;
  for (const glm::dvec2& p : points) s.line.points.emplace_back(p, 1.0);
  s.line.type = type;
  s.line.closed = closed;
  return s;
}

double total_length(const std::vector<Stroke>& strokes) {
  double sum = 0;
  for (const Stroke& s : strokes) sum += polyline_length_2d(s.line);
  return sum;
}

// 1 px = 1 mm keeps the tolerances readable.
PlotterOptions mm_options() {
  PlotterOptions o;
  o.mm_per_px = 1.0;
  return o;
}

// The four sides of each square of a 10 x 10 grid as separate strokes, shuffled and randomly
// reversed.
std::vector<Stroke> shuffled_square_sides(unsigned seed) {
  std::vector<Stroke> sides;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      const glm::dvec2 lo(20.0 * i + 5, 20.0 * j + 5);
      const glm::dvec2 c[4] = {lo, lo + glm::dvec2(10, 0), lo + glm::dvec2(10, 10), lo + glm::dvec2(0, 10)};
      for (int k = 0; k < 4; ++k) sides.push_back(segment_stroke({c[k], c[(k + 1) % 4]}));
    }
  std::mt19937 rng(seed);
  std::shuffle(sides.begin(), sides.end(), rng);
  for (Stroke& s : sides)
    if (rng() % 2) std::reverse(s.line.points.begin(), s.line.points.end());
  return sides;
}

TEST(Plotter, ShuffledSquareSidesBecomeClosedSquaresWithLittleTravel) {
  const std::vector<Stroke> input = shuffled_square_sides(3);
  PlotterReport report;
  const PlotPlan plan = plan_plot(input, mm_options(), &report);
  ASSERT_EQ(plan.strokes.size(), 100u);
  for (const Stroke& s : plan.strokes) {
    EXPECT_TRUE(s.line.closed);
    EXPECT_EQ(s.line.points.size(), 4u);
  }
  EXPECT_NEAR(total_length(plan.strokes), 4000.0, 1e-9);
  EXPECT_NEAR(report.pen_down_after_mm, report.pen_down_before_mm, 1e-9);
  EXPECT_EQ(report.paths_before, 400u);
  EXPECT_EQ(report.paths_after, 100u);
  // A loop ends at the corner it started from, so the next square's nearest corner is 10 mm
  // (diagonal neighbour 14 mm) or, along a row, 20 mm away: 99 hops of 10..20 mm plus the 7 mm
  // from home. The input order wanders about 100 mm per stroke.
  EXPECT_GT(report.pen_up_after_mm, 99 * 10.0);
  EXPECT_LT(report.pen_up_after_mm, 99 * 20.0 + 8.0);
  EXPECT_GT(report.pen_up_before_mm, 10 * report.pen_up_after_mm);
  EXPECT_NEAR(report.pen_up_after_mm, pen_up_distance(plan.strokes, plan.layers, {0, 0}), 1e-9);
  EXPECT_NEAR(report.pen_up_before_mm, pen_up_distance(input, {0, 0}), 1e-9);
  std::cout << describe(report) << "\n";
}

TEST(Plotter, DuplicateAndOverlappingStrokesAreDrawnOnce) {
  std::vector<Stroke> input;
  input.push_back(segment_stroke({{0, 0}, {100, 0}}));
  input.push_back(segment_stroke({{100, 0.02}, {0, 0.02}}));  // the same line, reversed, 0.02 off
  input.push_back(segment_stroke({{50, 0}, {150, 0}}));       // half of it repeats the first
  input.push_back(segment_stroke({{0, 50}, {0, 90}}));        // unrelated
  input.push_back(segment_stroke({{0, 50}, {0, 90}}));        // exact duplicate
  PlotterOptions o = mm_options();
  o.overlap_tolerance_mm = 0.1;
  const PlotPlan plan = plan_plot(input, o);
  // What is left: 0..150 along y = 0 (the overlap's remainder merges with the first line) and
  // the vertical line, once.
  EXPECT_NEAR(total_length(plan.strokes), 150.0 + 40.0, 0.2);
  EXPECT_EQ(plan.strokes.size(), 2u);
}

TEST(Plotter, CrossingsAndJunctionsLoseNothing) {
  // A grid of crossing lines and T-junctions touch each other only briefly: all is kept.
  std::vector<Stroke> input;
  for (int i = 0; i <= 10; ++i) {
    input.push_back(segment_stroke({{0, 10.0 * i}, {100, 10.0 * i}}));
    input.push_back(segment_stroke({{10.0 * i, 0}, {10.0 * i, 100}}));
    input.push_back(segment_stroke({{10.0 * i + 5, 100}, {10.0 * i + 5, 110}}));  // T onto the top... edge
  }
  input.push_back(segment_stroke({{0, 0}, {100, 100}}));  // diagonal through every crossing
  const double before = total_length(input);
  const PlotPlan plan = plan_plot(input, mm_options());
  EXPECT_NEAR(total_length(plan.strokes), before, 1e-6);
}

TEST(Plotter, SimplificationStaysWithinToleranceAndKeepsTheLength) {
  // Circles cut into arcs and shuffled; each circle has 2000 points.
  std::vector<Stroke> input;
  const double r = 40, tolerance = 0.05;
  for (int c = 0; c < 6; ++c) {
    const glm::dvec2 centre(60.0 + 100.0 * (c % 3), 60.0 + 100.0 * (c / 3));
    for (int arc = 0; arc < 8; ++arc) {
      std::vector<glm::dvec2> p;
      for (int k = 0; k <= 250; ++k) {
        const double a = 2 * std::numbers::pi * (arc * 250 + k) / 2000.0;
        p.push_back(centre + r * glm::dvec2(std::cos(a), std::sin(a)));
      }
      input.push_back(segment_stroke(p));
    }
  }
  std::mt19937 rng(11);
  std::shuffle(input.begin(), input.end(), rng);
  PlotterOptions o = mm_options();
  o.simplify_tolerance_mm = tolerance;
  PlotterReport report;
  const PlotPlan plan = plan_plot(input, o, &report);
  ASSERT_EQ(plan.strokes.size(), 6u);  // each circle's arcs merged into one loop
  std::size_t points = 0;
  for (const Stroke& s : plan.strokes) {
    EXPECT_TRUE(s.line.closed);
    points += s.line.points.size();
    // Every chord stays within the tolerance of its circle.
    const glm::dvec2 first(s.line.points.front());
    const glm::dvec2 centre(60.0 + 100.0 * std::floor(first.x / 100.0), 60.0 + 100.0 * std::floor(first.y / 100.0));
    for (std::size_t i = 0; i < s.line.points.size(); ++i) {
      const glm::dvec2 a(s.line.points[i]), b(s.line.points[(i + 1) % s.line.points.size()]);
      const double sagitta = r - glm::length(0.5 * (a + b) - centre);
      EXPECT_LE(sagitta, tolerance + 1e-6);
    }
  }
  EXPECT_LT(points, 6u * 200u);  // from 12000
  // A chord of sagitta h shortens its arc by about h / (3 r) of its length.
  const double before = total_length(input), after = total_length(plan.strokes);
  EXPECT_LE(after, before + 1e-6);
  EXPECT_GE(after, before * (1.0 - tolerance / (3.0 * r)) - 1e-6);
  EXPECT_LT(report.pen_up_after_mm, report.pen_up_before_mm);
}

TEST(Plotter, DashesBecomePathsWithThePatternsDutyCycle) {
  Stroke s = segment_stroke({{0, 0}, {95, 0}, {95, 105}});
  s.style.dash_px = {6, 4};
  const std::vector<Stroke> dashes = split_dashes(s);
  ASSERT_EQ(dashes.size(), 20u);
  EXPECT_NEAR(total_length(dashes), 120.0, 1e-9);
  for (const Stroke& d : dashes) {
    EXPECT_TRUE(d.style.dash_px.empty());
    EXPECT_NEAR(polyline_length_2d(d.line), 6.0, 1e-9);
  }
  // The dash that turns the corner (90..96) keeps the corner point.
  EXPECT_EQ(dashes[9].line.points.size(), 3u);
}

TEST(Plotter, OnePenLayerPerLineType) {
  std::vector<Stroke> input = shuffled_square_sides(5);
  for (std::size_t i = 0; i < input.size(); i += 3) input[i].line.type = LineType::ridge;
  PlotterOptions o = mm_options();
  o.pens = PenLayers::by_type;
  const PlotPlan plan = plan_plot(input, o);
  ASSERT_EQ(plan.layers.size(), 2u);
  EXPECT_EQ(plan.layers[0].label, "1 contour");
  EXPECT_EQ(plan.layers[1].label, "2 ridge");
  for (std::size_t l = 0; l < 2; ++l)
    for (std::size_t i : plan.layers[l].strokes)
      EXPECT_EQ(plan.strokes[i].line.type, l == 0 ? LineType::contour : LineType::ridge);
  EXPECT_NEAR(total_length(plan.strokes), 4000.0, 1e-9);

  SvgOptions canvas;
  canvas.width_px = canvas.height_px = 220;
  canvas.mm_per_px = 1.0;
  const std::string svg = plotter_svg_document(plan, canvas);
  EXPECT_NE(svg.find("inkscape:label=\"1 contour\""), std::string::npos);
  EXPECT_NE(svg.find("inkscape:label=\"2 ridge\""), std::string::npos);
  std::size_t paths = 0;
  for (std::size_t at = 0; (at = svg.find("<path", at)) != std::string::npos; ++at) ++paths;
  EXPECT_EQ(paths, plan.strokes.size());
  EXPECT_NE(svg.find("stroke-width=\"0.3\""), std::string::npos);
}

TEST(Plotter, TwentyThousandRandomSegmentsAreOrderedQuickly) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> coordinate(0, 2000), offset(-5, 5);
  std::vector<Stroke> input;
  for (int i = 0; i < 20000; ++i) {
    const glm::dvec2 a(coordinate(rng), coordinate(rng));
    input.push_back(segment_stroke({a, a + glm::dvec2(offset(rng), offset(rng))}));
  }
  PlotterOptions o = mm_options();
  o.two_opt_seconds = 0.5;
  PlotterReport report;
  const auto start = std::chrono::steady_clock::now();
  const PlotPlan plan = plan_plot(input, o, &report);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // A few random segments touch end to end (within 0.1 mm) and are merged.
  EXPECT_LE(plan.strokes.size(), input.size());
  EXPECT_GE(plan.strokes.size(), input.size() - 20);
  EXPECT_LT(seconds, 5.0);
  // Random order: ~1040 mm per hop. A good tour of n uniform points in an L x L square is
  // about 0.7 L sqrt(n) = 198 km / 1000 ... i.e. ~9.9 mm per hop; greedy + 2-opt gets near.
  EXPECT_LT(report.pen_up_after_mm, 0.02 * report.pen_up_before_mm);
  EXPECT_LT(report.pen_up_after_mm / 20000.0, 14.0);
  std::cout << describe(report) << "\n";
}

TEST(Plotter, TwoOptImprovesOnGreedy) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> coordinate(0, 500);
  std::vector<Stroke> input;
  for (int i = 0; i < 3000; ++i) {
    const glm::dvec2 a(coordinate(rng), coordinate(rng));
    input.push_back(segment_stroke({a, a + glm::dvec2(1, 0)}));
  }
  PlotterOptions greedy = mm_options();
  greedy.two_opt_seconds = 0;
  PlotterOptions improved = mm_options();
  improved.two_opt_seconds = 2.0;
  PlotterReport a, b;
  plan_plot(input, greedy, &a);
  plan_plot(input, improved, &b);
  EXPECT_LT(b.pen_up_after_mm, 0.95 * a.pen_up_after_mm);
  std::cout << "greedy " << a.pen_up_after_mm << " mm, with 2-opt " << b.pen_up_after_mm << " mm\n";
}

TEST(Plotter, RdpKeepsTheEndsAndTheCorners) {
  Polyline l;
  for (int i = 0; i <= 100; ++i) l.points.emplace_back(i, 0, 0);
  for (int i = 1; i <= 100; ++i) l.points.emplace_back(100, i, 0);
  const Polyline s = simplify_polyline(l, 0.01);
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.points[1], glm::dvec3(100, 0, 0));
}

}  // namespace
}  // namespace lw
