#include "lines/plotter_svg.h"

#include "geometry/atomic_file.h"

namespace lw {

std::string plotter_svg_document(const PlotPlan& plan, const SvgOptions& options, double pen_width_mm) {
  std::vector<Stroke> strokes = plan.strokes;
  for (Stroke& s : strokes) {
    s.style.width_px = pen_width_mm / options.mm_per_px;
    // Dashes left in the plan are whole dashed paths (PlotterOptions::dashes_as_paths false).
    s.style.color.a = 1.0f;
    s.widths_px.clear();  // a pen draws one width
    s.curve.clear();
  }
  SvgOptions o = options;
  o.underlay_png.clear();
  return svg_document(strokes, plan.layers, o);
}

void write_plotter_svg(const std::filesystem::path& path, const PlotPlan& plan,
                       const SvgOptions& options, double pen_width_mm) {
  write_text_atomically(path, plotter_svg_document(plan, options, pen_width_mm));
}

}  // namespace lw
