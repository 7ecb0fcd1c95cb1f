// Stylize: the style table per line type and visibility, width by depth and tapered ends.
#include <gtest/gtest.h>

#include "lines/stylize.h"

namespace lw {
namespace {

Polyline line_along_x(int points, double length, LineType type, int qi, double depth0, double depth1) {
  Polyline l;
  l.type = type;
  l.qi = qi;
  for (int i = 0; i < points; ++i) {
    const double t = double(i) / (points - 1);
    l.points.emplace_back(10 + t * length, 20, depth0 + t * (depth1 - depth0));
  }
  return l;
}

TEST(Stylize, DefaultTableMakesContoursThickestAndHiddenLinesDashedGrey) {
  const StyleTable table = default_style_table();
  const StrokeStyle& contour = table.style(LineType::contour, true);
  for (int t = 1; t < kLineTypeCount; ++t)
    EXPECT_GT(contour.width_px, table.visible[std::size_t(t)].width_px) << line_type_name(LineType(t));
  EXPECT_GT(table.style(LineType::border, true).width_px, table.style(LineType::ridge, true).width_px);
  EXPECT_EQ(table.style(LineType::ridge, true).width_px, table.style(LineType::valley, true).width_px);
  for (int t = 0; t < kLineTypeCount; ++t) {
    const StrokeStyle& v = table.visible[std::size_t(t)];
    const StrokeStyle& h = table.hidden[std::size_t(t)];
    EXPECT_EQ(v.color, glm::vec4(0, 0, 0, 1));
    EXPECT_TRUE(v.dash_px.empty());
    EXPECT_FALSE(h.dash_px.empty());
    EXPECT_GT(h.color.r, 0.1f);  // grey, not black
    EXPECT_EQ(h.color.r, h.color.g);
    EXPECT_LT(h.width_px, v.width_px);
  }
}

Polyline square_loop(double side) {
  Polyline l;
  l.closed = true;
  l.points = {{100, 100, 1}, {100 + side, 100, 1}, {100 + side, 100 + side, 1}, {100, 100 + side, 1}};
  return l;
}

// --min-length: open lines shorter than it and loops smaller than it across are dropped, in
// the same scaled pixels as the widths; 0 keeps everything.
TEST(Stylize, SpecksUnderTheMinimumLengthAreDropped) {
  const std::vector<Polyline> lines = {line_along_x(4, 2.9, LineType::contour, 0, 1, 1),
                                       line_along_x(4, 3.1, LineType::contour, 0, 1, 1),
                                       line_along_x(2, 5.0, LineType::ridge, 1, 1, 1),  // hidden too
                                       square_loop(2.5), square_loop(3.5)};
  StyleOptions options;
  options.min_length_px = 3.0;
  const std::vector<Stroke> kept = stylize(lines, options);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_FALSE(kept[0].line.visible());  // the hidden ridge, 5 px
  EXPECT_NEAR(polyline_length_2d(kept[1].line), 3.1, 1e-9);
  EXPECT_TRUE(kept[2].line.closed);
  EXPECT_EQ(kept[2].line.points[1].x, 103.5);

  options.scale = 2.0;  // a print resolution: 6 px
  EXPECT_EQ(stylize(lines, options).size(), 0u);
  options.min_length_px = 0.0;
  EXPECT_EQ(stylize(lines, options).size(), lines.size());
}

TEST(Stylize, HiddenLinesComeFirstAndCanBeDropped) {
  const std::vector<Polyline> lines = {line_along_x(3, 50, LineType::contour, 0, 1, 1),
                                       line_along_x(3, 50, LineType::ridge, 2, 1, 1),
                                       line_along_x(1, 50, LineType::ridge, 0, 1, 1),  // too short
                                       line_along_x(3, 50, LineType::border, 0, 1, 1)};
  StyleOptions options;
  options.scale = 2.0;
  const std::vector<Stroke> strokes = stylize(lines, options);
  ASSERT_EQ(strokes.size(), 3u);
  EXPECT_EQ(strokes[0].line.type, LineType::ridge);
  EXPECT_FALSE(strokes[0].line.visible());
  EXPECT_EQ(strokes[1].line.type, LineType::contour);
  EXPECT_EQ(strokes[2].line.type, LineType::border);
  const StyleTable table = default_style_table();
  EXPECT_DOUBLE_EQ(strokes[1].style.width_px, 2.0 * table.style(LineType::contour, true).width_px);
  EXPECT_DOUBLE_EQ(strokes[0].style.dash_px[0], 2.0 * table.style(LineType::ridge, false).dash_px[0]);
  options.keep_hidden = false;
  EXPECT_EQ(stylize(lines, options).size(), 2u);
}

TEST(Stylize, WidthByDepthMakesNearerLinesThicker) {
  StyleOptions options;
  options.near_factor = 1.5;
  options.far_factor = 0.5;
  const std::vector<Polyline> lines = {line_along_x(11, 100, LineType::contour, 0, 2.0, 4.0),
                                       line_along_x(11, 100, LineType::contour, 1, 2.0, 4.0)};
  const std::vector<Stroke> strokes = stylize(lines, options);
  const std::vector<std::vector<double>> widths = stroke_width_profiles(strokes, options);
  ASSERT_EQ(widths.size(), 2u);
  EXPECT_TRUE(widths[0].empty());  // the dashed hidden line keeps one width: its mean
  const double hidden_base = default_style_table().style(LineType::contour, false).width_px;
  EXPECT_NEAR(strokes[0].style.width_px, hidden_base * 1.0, 1e-12);
  const double base = strokes[1].style.width_px;
  ASSERT_EQ(widths[1].size(), 11u);
  EXPECT_NEAR(widths[1].front(), 1.5 * base, 1e-12);  // nearest depth over all strokes
  EXPECT_NEAR(widths[1].back(), 0.5 * base, 1e-12);   // farthest
  EXPECT_NEAR(widths[1][5], 1.0 * base, 1e-12);
  // Without depth scaling or taper there is no profile at all.
  EXPECT_TRUE(stroke_width_profiles(strokes, StyleOptions{})[1].empty());
}

TEST(Stylize, TaperedEndsGrowFromTheStartFractionToFullWidth) {
  StyleOptions options;
  options.taper_px = 20;
  options.taper_start_fraction = 0.1;
  Polyline open = line_along_x(101, 100, LineType::contour, 0, 1, 1);  // a point every px
  Polyline loop = open;
  loop.closed = true;
  const std::vector<Stroke> strokes = stylize({open, loop}, options);
  const std::vector<std::vector<double>> widths = stroke_width_profiles(strokes, options);
  const double w = strokes[0].style.width_px;
  ASSERT_EQ(widths[0].size(), 101u);
  EXPECT_NEAR(widths[0][0], 0.1 * w, 1e-12);
  EXPECT_NEAR(widths[0][100], 0.1 * w, 1e-12);
  EXPECT_NEAR(widths[0][10], 0.1 * w + 0.9 * w * 0.5, 1e-12);  // smoothstep midway
  EXPECT_NEAR(widths[0][20], w, 1e-12);
  EXPECT_NEAR(widths[0][50], w, 1e-12);
  for (std::size_t i = 1; i <= 20; ++i) EXPECT_GT(widths[0][i], widths[0][i - 1]);
  for (double v : widths[1]) EXPECT_DOUBLE_EQ(v, w);  // loops have no ends
}

}  // namespace
}  // namespace lw
