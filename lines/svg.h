#pragma once
// Layered SVG line art: size in mm with a viewBox in image pixels, one Inkscape layer (<g
// inkscape:groupmode="layer">) per line type and visibility (or per line set), each chain one <path>, the group's
// stroke style on the <g>, coordinates rounded to 0.01 px. Optionally the shading underneath as
// an embedded PNG. The plotter writer (lines/plotter_svg.h) reuses it with its own layers.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/polyline.h"

namespace lw {

struct SvgOptions {
  int width_px = 0;                 // the canvas: the image the strokes were made for
  int height_px = 0;
  double mm_per_px = 25.4 / 96.0;   // physical scale (PageLayout::mm_per_px); 96 dpi = CSS px
  double margin_mm = 0.0;           // blank page border around the canvas
  // A whole page (mm), the canvas's top-left corner on it at (image_x_mm, image_y_mm), as the
  // PDF places it (shading/page.h PageLayout). page_width_mm = 0: the canvas and its margin.
  double page_width_mm = 0.0, page_height_mm = 0.0;
  double image_x_mm = 0.0, image_y_mm = 0.0;
  // Document title and description (<title>, <desc>, Dublin Core metadata); empty: none.
  std::string title, description;
  // Prefix of every id, so the layers of several files imported into one document stay
  // apart; made an XML name (letters, digits, '-', '_'; a letter first).
  std::string id_prefix;
  int decimals = 2;                 // coordinates rounded to 10^-decimals px
  // PNG bytes (shading/composite.h encode_png) drawn under the lines, filling the canvas, in a
  // layer of its own; empty: none.
  std::string underlay_png;
};

// A layer of the document: a label and the strokes in it, drawn in this order.
struct SvgLayer {
  std::string label;                 // e.g. "contour visible"
  std::vector<std::size_t> strokes;  // indices into the stroke list
};

// One layer per (line type, visibility) that has strokes: hidden layers first (underneath),
// then visible, each in LineType order; labels "<type> visible" / "<type> hidden".
std::vector<SvgLayer> layers_by_type_and_visibility(const std::vector<Stroke>& strokes);

// One layer per line set (Stroke::line_set indexes `names`), in set order, labelled with the
// set's name; a set that drew nothing has no layer. Strokes of no set (line_set -1) are left out.
std::vector<SvgLayer> layers_by_line_set(const std::vector<Stroke>& strokes, const std::vector<std::string>& names);

// The whole document as text. Throws InputError when the canvas size is not positive.
std::string svg_document(const std::vector<Stroke>& strokes, const std::vector<SvgLayer>& layers,
                         const SvgOptions& options);
std::string svg_document(const std::vector<Stroke>& strokes, const SvgOptions& options);

// Writes svg_document(strokes, layers_by_type_and_visibility(strokes), options) atomically.
void write_svg(const std::filesystem::path& path, const std::vector<Stroke>& strokes,
               const SvgOptions& options);

// Base64 (RFC 4648, with padding), for data: URLs.
std::string base64_encode(const std::string& bytes);

}  // namespace lw
