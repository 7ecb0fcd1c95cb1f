// stylize with line sets (lines/stylize.h), and the SVG layers and plotter pens made of them.
#include <gtest/gtest.h>

#include "lines/plotter.h"
#include "lines/stylize.h"
#include "lines/svg.h"

namespace lw {
namespace {

Polyline line(LineType type, int qi, ObjectPair objects, double y) {
  Polyline p;
  p.points = {{0, y, 1}, {100, y, 1}};
  p.type = type;
  p.qi = qi;
  p.objects = objects;
  return p;
}

// Four lines: a visible contour of object 0, a visible ridge between objects 0 and 1, a contour
// of object 1 behind one surface, and a border of object 1 behind two.
std::vector<Polyline> four_lines() {
  return {line(LineType::contour, 0, {0, 0}, 10), line(LineType::ridge, 0, {0, 1}, 20),
          line(LineType::contour, 1, {1, 1}, 30), line(LineType::border, 2, {1, 1}, 40)};
}

std::vector<double> ys(const std::vector<Stroke>& strokes) {
  std::vector<double> out;
  for (const Stroke& s : strokes) out.push_back(s.line.points[0].y);
  return out;
}

TEST(StylizeLineSets, SetsSelectByTypeQiAndObjectInSetOrder) {
  StyleOptions options;
  LineSet deep;
  deep.qi_min = 1, deep.qi_max = 2;
  LineSet ridges;
  ridges.types = LineTypeSet{}.add(LineType::ridge);
  ridges.qi_max = 5;
  LineSet object1;
  object1.objects = {1};
  object1.qi_max = 1;
  object1.color = glm::vec4(1, 0, 0, 1);
  options.sets = {deep, ridges, object1};
  const std::vector<Stroke> strokes = stylize(four_lines(), options);
  // deep: the two hidden lines (QI 1 and 2); ridges: the ridge; object 1: its hidden contour
  // (hidden first) and the ridge it borders. Object 0's visible contour: no set, not drawn.
  EXPECT_EQ(ys(strokes), (std::vector<double>{30, 40, 20, 30, 20}));
  const std::vector<int> sets = {strokes[0].line_set, strokes[1].line_set, strokes[2].line_set, strokes[3].line_set,
                                 strokes[4].line_set};
  EXPECT_EQ(sets, (std::vector<int>{0, 0, 1, 2, 2}));
  // Unset fields take the table's style of the line's type and visibility; set ones replace it.
  const StyleTable table = default_style_table();
  EXPECT_EQ(strokes[0].style.dash_px, table.style(LineType::contour, false).dash_px);
  EXPECT_EQ(strokes[1].style.width_px, table.style(LineType::border, false).width_px);
  EXPECT_EQ(strokes[2].style.width_px, table.style(LineType::ridge, true).width_px);
  EXPECT_EQ(strokes[3].style.color, glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(strokes[3].style.width_px, table.style(LineType::contour, false).width_px);

  // Layers: one per set, labelled and in set order; the plotter's pens likewise.
  const std::vector<SvgLayer> layers = layers_by_line_set(strokes, {"deep", "ridges", "object 1"});
  ASSERT_EQ(layers.size(), 3u);
  EXPECT_EQ(layers[0].label, "deep");
  EXPECT_EQ(layers[0].strokes, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(layers[2].strokes, (std::vector<std::size_t>{3, 4}));
  PlotterOptions plot;
  plot.pens = PenLayers::automatic;
  plot.set_names = {"deep", "ridges", "object 1"};
  const PlotPlan plan = plan_plot(strokes, plot);
  ASSERT_EQ(plan.layers.size(), 3u);
  EXPECT_EQ(plan.layers[1].label, "2 ridges");
  EXPECT_EQ(plan.layers[2].label, "3 object 1");
}

TEST(StylizeLineSets, WithoutSetsTheTableDrawsEveryLine) {
  StyleOptions options;
  const std::vector<Stroke> strokes = stylize(four_lines(), options);
  EXPECT_EQ(ys(strokes), (std::vector<double>{30, 40, 10, 20}));  // hidden first
  for (const Stroke& s : strokes) EXPECT_EQ(s.line_set, -1);
  // An empty name list: no set layers (the writer then uses layers_by_type_and_visibility).
  EXPECT_TRUE(layers_by_line_set(strokes, {}).empty());
}

TEST(StylizeLineSets, TaperAndDepthWidthPerSet) {
  StyleOptions options;
  LineSet plain, tapered;
  tapered.taper_px = 20;
  tapered.name = "tapered";
  options.sets = {plain, tapered};
  const std::vector<Stroke> strokes = stylize({line(LineType::contour, 0, kNoObjects, 10)}, options);
  ASSERT_EQ(strokes.size(), 2u);
  EXPECT_TRUE(strokes[0].widths_px.empty());
  ASSERT_EQ(strokes[1].widths_px.size(), 2u);
  // Both ends of a 100 px line lie at its ends: the taper's start fraction of the width.
  EXPECT_NEAR(strokes[1].widths_px[0], options.taper_start_fraction * strokes[1].style.width_px, 1e-12);
}

}  // namespace
}  // namespace lw
