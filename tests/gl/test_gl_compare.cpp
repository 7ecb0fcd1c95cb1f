// The measuring functions of shading/gl/compare.h on synthetic masks with known answers.
#include <cmath>

#include <gtest/gtest.h>

#include "shading/gl/compare.h"

namespace lw {
namespace {

Polyline line_through(std::vector<glm::dvec2> points, bool closed = false) {
  Polyline p;
  for (const glm::dvec2& q : points) p.points.emplace_back(q, 1.0);
  p.closed = closed;
  return p;
}

// A band of rows [y0, y1] from x0 to x1 (inclusive pixels), like a GL quad below a line.
LineMask band(int w, int h, int x0, int x1, int y0, int y1) {
  LineMask m(w, h);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) m.set(x, y);
  return m;
}

TEST(GlCompare, RasterizesEveryPixelALineCrosses) {
  const LineMask m = rasterize_polylines({line_through({{10.5, 20.5}, {30.5, 20.5}})}, 64, 64);
  EXPECT_EQ(m.count(), 21u);
  for (int x = 10; x <= 30; ++x) EXPECT_TRUE(m.at(x, 20));
  // A diagonal crosses at least one pixel per column and per row, and hidden lines are skipped.
  Polyline diagonal = line_through({{0.0, 0.0}, {32.0, 32.0}});
  EXPECT_GE(rasterize_polylines({diagonal}, 64, 64).count(), 32u);
  diagonal.qi = 1;
  EXPECT_EQ(rasterize_polylines({diagonal}, 64, 64).count(), 0u);
  EXPECT_GE(rasterize_polylines({diagonal}, 64, 64, true).count(), 32u);
}

TEST(GlCompare, RecallAndPrecisionWithinTolerance) {
  const LineMask exact = rasterize_polylines({line_through({{10.5, 20.5}, {49.5, 20.5}})}, 64, 64);  // 40 px
  const LineMask same = exact;
  EXPECT_DOUBLE_EQ(match_lines(exact, same, 0).recall, 1.0);
  EXPECT_DOUBLE_EQ(match_lines(exact, same, 0).precision, 1.0);
  // One row below: matched within 1 px, not within 0.
  const LineMask below = band(64, 64, 10, 49, 21, 21);
  EXPECT_DOUBLE_EQ(match_lines(exact, below, 1).recall, 1.0);
  EXPECT_DOUBLE_EQ(match_lines(exact, below, 0).recall, 0.0);
  // Half the line (x 10..29; exact x = 30 is within 1 px of it too), plus 40 stray pixels far
  // away: recall 21/40, precision 20/60.
  LineMask half = band(64, 64, 10, 29, 21, 21);
  for (int x = 10; x < 30; ++x) half.set(x, 50), half.set(x, 51);
  const LineMatch m = match_lines(exact, half, 1);
  EXPECT_EQ(m.exact_pixels, 40u);
  EXPECT_EQ(m.gl_pixels, 60u);
  EXPECT_NEAR(m.recall, 21.0 / 40.0, 1e-12);
  EXPECT_NEAR(m.precision, 20.0 / 60.0, 1e-12);
}

TEST(GlCompare, GapsAlongAChain) {
  // A horizontal chain at y = 20 and a 2-px GL band below it (rows 20 and 21) with a hole of
  // 4 columns, 30..33.
  const std::vector<Polyline> chain{line_through({{10.0, 20.0}, {50.0, 20.0}})};
  LineMask gl = band(64, 64, 10, 49, 20, 21);
  for (int x = 30; x < 34; ++x) gl.on[std::size_t(20) * 64 + std::size_t(x)] = gl.on[std::size_t(21) * 64 + std::size_t(x)] = 0;
  GapOptions o;
  o.band_width_px = 2.0;
  const GapStats s = find_gaps(chain, gl, o);
  EXPECT_EQ(s.gaps, 1);
  EXPECT_NEAR(s.gap_length_px, 4.0, 0.5);
  EXPECT_NEAR(s.chain_length_px, 40.0, 1e-9);
  EXPECT_NEAR(s.covered_length_px, 36.0, 0.5);
  // Probed at the line with a 1-px tolerance, a 4-column hole is still a gap (2 px of it).
  o.probe = GapProbe::at_line;
  EXPECT_EQ(find_gaps(chain, gl, o).gaps, 1);
  // Runs shorter than min_gap_px are not gaps.
  o.min_gap_px = 5.0;
  EXPECT_EQ(find_gaps(chain, gl, o).gaps, 0);
}

TEST(GlCompare, ClosedChainGapThroughItsStartCountsOnce) {
  // A square loop starting in the middle of its top side, with the hole around that start.
  const std::vector<Polyline> loop{line_through({{30.0, 10.0}, {50.0, 10.0}, {50.0, 50.0}, {10.0, 50.0}, {10.0, 10.0}}, true)};
  LineMask gl(64, 64);
  for (int i = 9; i <= 51; ++i) {
    gl.set(i, 9), gl.set(i, 10), gl.set(i, 50), gl.set(i, 51);
    gl.set(9, i), gl.set(10, i), gl.set(50, i), gl.set(51, i);
  }
  for (int x = 26; x < 34; ++x)
    for (int y = 8; y < 13; ++y) gl.on[std::size_t(y) * 64 + std::size_t(x)] = 0;
  GapOptions o;
  const GapStats s = find_gaps(loop, gl, o);
  EXPECT_EQ(s.gaps, 1);
  EXPECT_NEAR(s.gap_length_px, 8.0, 0.75);
  EXPECT_NEAR(s.chain_length_px, 160.0, 1e-9);
}

TEST(GlCompare, DepthClipLossIsWhatOnlyTheEdgeTestKeeps) {
  const std::vector<Polyline> chain{line_through({{10.0, 20.0}, {50.0, 20.0}})};
  const LineMask at_edge = band(64, 64, 10, 49, 20, 21);
  LineMask standard = band(64, 64, 10, 29, 20, 21);  // the second half clipped
  const DepthClipLoss loss = depth_clip_loss(chain, standard, at_edge);
  EXPECT_NEAR(loss.chain_length_px, 40.0, 1e-9);
  EXPECT_NEAR(loss.covered_at_edge_px, 40.0, 0.5);
  EXPECT_NEAR(loss.lost_px, 19.0, 1.0);  // 20 columns, less the 1-px tolerance at the cut
  EXPECT_NEAR(loss.lost_fraction, loss.lost_px / 40.0, 1e-12);
}

TEST(GlCompare, ShadingDifferenceInLevels) {
  Image a(8, 8, glm::vec4(1.0f)), b(8, 8, glm::vec4(1.0f));
  const float level = linear_from_srgb(245.0f / 255.0f);  // 10 levels below white in sRGB
  for (int x = 0; x < 8; ++x) b.at(x, 0) = glm::vec4(level, level, level, 1.0f);
  const ShadingDifference d = shading_difference(a, b);
  EXPECT_NEAR(d.max_levels, 10.0, 0.01);
  EXPECT_NEAR(d.mean_levels, 10.0 * 8.0 / 64.0, 0.01);
  EXPECT_DOUBLE_EQ(d.over_16_fraction, 0.0);
  // Transparent pixels are seen over white.
  Image transparent(8, 8, glm::vec4(0.0f));
  EXPECT_NEAR(shading_difference(transparent, a).mean_levels, 0.0, 1e-6);
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

// The difference image's colours, as the README states them: lines both paths draw black, exact
// only red, GL only blue, GL next to an exact line (within the tolerance) grey.
TEST(LineDifferenceImage, ColoursSayWhichPathDrewThePixel) {
  LineMask exact(9, 1), gl(9, 1);
  exact.on = {1, 1, 0, 0, 0, 0, 0, 0, 0};
  gl.on = {1, 0, 0, 0, 0, 0, 0, 0, 1};
  gl.on[2] = 1;  // beside exact pixel 1: within 1 px of an exact line
  const Image image = line_difference_image(exact, gl, 1);
  const auto is = [&](int x, glm::vec3 rgb) { return glm::length(glm::vec3(image.pixels[std::size_t(x)]) - rgb) < 0.2f; };
  EXPECT_TRUE(is(0, {0, 0, 0}));        // both
  EXPECT_TRUE(is(1, {0, 0, 0}));        // exact, with GL within 1 px
  EXPECT_TRUE(is(2, {0.75f, 0.75f, 0.75f}));  // GL only, beside an exact line
  EXPECT_TRUE(is(5, {1, 1, 1}));        // neither
  EXPECT_TRUE(is(8, {0.05f, 0.2f, 0.9f}));    // GL only, far from exact lines: blue
  LineMask lonely(3, 1), none(3, 1);
  lonely.on = {0, 0, 1};
  const Image exact_only = line_difference_image(lonely, none, 1);
  EXPECT_GT(exact_only.pixels[2].r, 0.8f);  // exact only: red
  EXPECT_LT(exact_only.pixels[2].b, 0.1f);
}

}  // namespace
}  // namespace lw
