#pragma once
// Polyline -> Stroke, made whole: one style per line type and visibility (colour, width,
// dash), or line sets that select lines and style them (LineSet); the optional per-point width
// profile for width-by-depth (nearer is thicker) and tapered ends (Stroke::widths_px), and the
// optional fitted Bezier curve (Stroke::curve). Every drawer (shading/composite.h,
// shading/pdf.h, lines/svg.h) reads the strokes as they are.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/polyline.h"

namespace lw {

struct StyleTable {
  std::array<StrokeStyle, kLineTypeCount> visible;  // indexed by LineType
  std::array<StrokeStyle, kLineTypeCount> hidden;
  const StrokeStyle& style(LineType type, bool is_visible) const {
    return is_visible ? visible[std::size_t(type)] : hidden[std::size_t(type)];
  }
  StrokeStyle& style(LineType type, bool is_visible) {
    return is_visible ? visible[std::size_t(type)] : hidden[std::size_t(type)];
  }
};

// Black visible lines, contours thickest (3 px), borders and intersections 2.5 px, object and
// material lines 2 px, creases 1.5 px; hidden lines grey (sRGB 0.6), 0.6x as wide, dashed
// 6 on / 4 off. Widths suit about 100-150 dpi; StyleOptions::scale adapts them to print sizes.
StyleTable default_style_table();

// Quantitative invisibility deep enough for "every hidden level" (--hidden, visibility hidden).
inline constexpr int kAllHiddenQi = 1000;

// A line set, as Freestyle's: which polylines it draws (types, a QI range, objects) and how.
// Style fields left unset take the table's style for the line's type and visibility, so a set
// that only selects looks like the default drawing.
struct LineSet {
  std::string name;
  LineTypeSet types = LineTypeSet::all();
  int qi_min = 0, qi_max = 0;           // inclusive: [0, 0] visible, [1, kAllHiddenQi] hidden
  // Mesh::object_ids; a line on or between any of them (Polyline::objects); empty: every object
  std::vector<std::uint32_t> objects;
  std::optional<glm::vec4> color;       // linear RGB, straight alpha
  std::optional<double> width_px;       // scaled by StyleOptions::scale as the table's widths
  std::optional<std::vector<double>> dash_px;  // empty list: solid
  // Per set, else StyleOptions' own: tapered ends (px) and the farthest width factor (the
  // nearest stays StyleOptions::near_factor).
  std::optional<double> taper_px;
  std::optional<double> far_factor;
  bool selects(const Polyline& line) const;
};

struct StyleOptions {
  StyleTable table = default_style_table();
  // Non-empty: the lines are drawn by these sets instead, in order (the first underneath), each
  // polyline by every set that selects it, and not at all when none does. keep_hidden is then
  // the sets' business (a set whose range starts at 0 draws visible lines).
  std::vector<LineSet> sets = {};
  double scale = 1.0;         // multiplies every width and dash length (e.g. dpi / 100)
  bool keep_hidden = true;    // false: hidden polylines are dropped

  // Width by depth: the nearest point gets near_factor x width, the farthest far_factor x,
  // linear in depth between (depth range over all strokes). Off when both are 1.
  double near_factor = 1.0;
  double far_factor = 1.0;

  // Tapered ends: over taper_px (scaled) from each open end the width grows from
  // taper_start_fraction x width to full. Closed lines have no ends and do not taper.
  double taper_px = 0.0;
  double taper_start_fraction = 0.15;

  // Specks: open lines shorter than this (px, scaled like the widths) and closed loops smaller
  // than this across (the larger side of their bounds) are dropped. Scanned meshes fray into
  // hundreds of such bits at creases and holes, drawn at full weight; 0 keeps everything.
  double min_length_px = 0.0;

  // > 0: every stroke also gets cubic Bezier curves fitted within this many px of its
  // polyline (lines/bezier.h), which the drawers use instead of the polyline. Not scaled.
  double curve_tolerance_px = 0.0;
};

// Styles every polyline (hidden first, so visible lines are drawn over them; otherwise in input
// order), with width profiles and curves as the options ask. With line sets: set by set, in
// the sets' order, each set's hidden lines first; Stroke::line_set says which set drew it. Lines shorter than 2 points, and
// specks under min_length_px, are dropped. With width by depth, dashed strokes get their mean depth width as their one width (a
// dash pattern already breaks the line).
std::vector<Stroke> stylize(const std::vector<Polyline>& lines, const StyleOptions& options = {});

// Per-point widths in px, one list per stroke: empty when the stroke has constant width (no
// depth scaling or taper asked for, or dashed). Pass the strokes `stylize` returned with the
// same options (the depth range is taken over all of them).
std::vector<std::vector<double>> stroke_width_profiles(const std::vector<Stroke>& strokes,
                                                       const StyleOptions& options = {});

}  // namespace lw
