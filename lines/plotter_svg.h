#pragma once
// The plotter's SVG: a plan from lines/plotter.h written with the SVG writer (lines/svg.h), its
// layers in pen order (labelled "1 contour", "2 ridge", ... so plotter software can pause for
// pen changes), solid round-capped paths of one pen width, no underlay, no curves, no width
// profiles.
#include <filesystem>
#include <string>

#include "lines/plotter.h"
#include "lines/svg.h"

namespace lw {

void write_plotter_svg(const std::filesystem::path& path, const PlotPlan& plan,
                       const SvgOptions& options, double pen_width_mm = 0.3);
std::string plotter_svg_document(const PlotPlan& plan, const SvgOptions& options,
                                 double pen_width_mm = 0.3);

}  // namespace lw
