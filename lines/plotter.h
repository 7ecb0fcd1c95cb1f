#pragma once
// Plotter mode: the strokes rearranged for a pen plotter. Per pen layer: dashed strokes become
// separate pen strokes, duplicate and overlapping runs (segments lying on one another within
// a tolerance) are removed, chains whose ends meet are merged, polylines are simplified
// (Ramer-Douglas-Peucker; those steps are lines/plot_paths.h) and the paths are ordered to cut
// pen-up travel: greedy nearest neighbour over a spatial grid (either end may come first; a
// closed loop may start at any of its points), then 2-opt over k-nearest-neighbour candidates
// under a time bound. Near-linear: nothing here is quadratic in the number of paths. The plan
// is written as SVG by lines/plotter_svg.h.
#include <cstddef>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/polyline.h"
#include "lines/svg.h"

namespace lw {

enum class PenLayers {
  one,                     // everything with one pen
  by_type,                 // one pen per line type
  by_type_and_visibility,  // one pen per line type and visibility
  by_colour,               // one pen per stroke colour
  by_line_set,             // one pen per line set (Stroke::line_set), named as the set
  automatic,               // by_line_set when there are line sets (set_names), else one
};
// "one" | "type" | "type-visibility" | "colour" (or "color") | "set" | "auto"; throws InputError.
PenLayers parse_pen_layers(const std::string& name);

struct PlotterOptions {
  double mm_per_px = 25.4 / 96.0;     // image pixel size on paper (PageLayout::mm_per_px)
  double merge_tolerance_mm = 0.1;    // chain ends closer than this are joined into one path
  double overlap_tolerance_mm = 0.1;  // a run closer than this to an earlier one, and parallel
  double overlap_angle_degrees = 10;  //   to it within this angle, is drawn already...
  double min_overlap_mm = 1.0;        //   ...when at least this long (crossings and junctions
                                      //   touch briefly and are kept) or the whole path
  double simplify_tolerance_mm = 0.05;  // Ramer-Douglas-Peucker; 0: keep every point
  // true: a dashed stroke becomes one path per dash (a pen lift each). false: it stays one
  // path with its dash pattern, in a layer of its own beside each pen's solid lines (a
  // plotter program that follows stroke-dasharray lifts the pen itself; --plotter-dashes).
  bool dashes_as_paths = true;
  PenLayers pens = PenLayers::one;
  std::vector<std::string> set_names;  // line set names, by Stroke::line_set (pens by_line_set)
  glm::dvec2 home_px{0.0, 0.0};         // where the pen starts each layer
  double two_opt_seconds = 1.0;         // time bound for 2-opt (per plan); 0: greedy only
  int two_opt_neighbours = 8;           // candidate neighbours per path end
};

struct PlotPlan {
  std::vector<Stroke> strokes;   // in drawing order, each in drawing direction, solid
  std::vector<SvgLayer> layers;  // one per pen, in pen order, indices into `strokes`
};

struct PlotterReport {
  std::size_t paths_before = 0, paths_after = 0;
  double pen_up_before_mm = 0, pen_up_after_mm = 0;      // travel with the pen lifted
  double pen_down_before_mm = 0, pen_down_after_mm = 0;  // drawn length
  double seconds = 0;
};

PlotPlan plan_plot(const std::vector<Stroke>& strokes, const PlotterOptions& options = {},
                   PlotterReport* report = nullptr);

// Pen-up travel, px, drawing each layer's strokes in order from `home` (a closed stroke ends
// where it starts). The "before" figure of the report is this over the input order, after
// dashes are split into paths, in the same pen layers.
double pen_up_distance(const std::vector<Stroke>& strokes, const std::vector<SvgLayer>& layers,
                       glm::dvec2 home);
double pen_up_distance(const std::vector<Stroke>& strokes, glm::dvec2 home);  // one layer

// "plotter: 1234 -> 987 paths, pen-up 5.43 m -> 0.61 m (-88.8%), drawn 12.3 m -> 12.3 m, 0.4 s"
std::string describe(const PlotterReport& report);

}  // namespace lw
