#pragma once
// Strokes drawn over the shading: anti-aliased with cairo (round joins and caps, widths in
// pixels), blended in linear light into the float Image. Also the 8-bit PNG encoding that the
// SVG writer embeds, and the cairo helpers pdf.cpp shares.
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/polyline.h"
#include "shading/image.h"

namespace lw {

// Optional per-stroke extras made in lines/ (shading/ cannot link lines/, so they arrive as
// plain vectors). Each list is empty, or has one entry per stroke.
struct StrokeExtras {
  // lines/stylize.h stroke_width_profiles: the width in px at every point of the stroke.
  // Non-empty entries are drawn as one filled outline (the union of a disc at every point and
  // the tangent quad between neighbours), solid. Empty entry: the style's constant width.
  std::vector<std::vector<double>> widths_px;
  // lines/bezier.h fit_stroke_curves: cubic Bezier control points p0 c c p1 c c p2 ... drawn
  // with cairo_curve_to instead of the polyline. Ignored for strokes with a width profile.
  std::vector<std::vector<glm::dvec2>> curves;
};

struct CompositeOptions {
  StrokeExtras extras;
};

// Draws the strokes, in order (strokes of one colour are drawn together, groups in the order
// their colour first appears), over `shading` in place. Stroke coordinates are the image's
// pixels: (0,0) is the top-left corner of the top-left pixel.
void composite_strokes(Image& shading, const std::vector<Stroke>& strokes,
                       const CompositeOptions& options = {});

// The union coverage (0..1, row-major from the top) the strokes leave on a width x height
// raster, ignoring colour: what composite_strokes blends, for masks and tests.
std::vector<float> stroke_coverage(int width, int height, const std::vector<Stroke>& strokes,
                                   const CompositeOptions& options = {});

// 8-bit sRGB PNG with straight alpha, as bytes (for SVG's embedded <image>).
std::string encode_png(const Image& image);

// Dash lengths for cairo/SVG with round caps: a cap adds width/2 at both ends of every dash,
// so each "on" is shortened by the width (down to a dot) and the "off" lengthened to match,
// keeping the visible duty cycle the pattern asks for. An odd-length pattern is doubled first.
std::vector<double> dashes_for_round_caps(const std::vector<double>& dash_px, double width_px);

}  // namespace lw

// Shared by composite.cpp and pdf.cpp only; cairo's own headers stay inside those .cpp files.
typedef struct _cairo cairo_t;
typedef struct _cairo_surface cairo_surface_t;
namespace lw::cairo_drawing {

// Sets line width, round caps and joins and the (cap-compensated) dash pattern.
void set_pen(cairo_t* cr, const StrokeStyle& style);
// Appends the stroke's path: the polyline, or `curve` (Bezier controls) when given.
void add_centre_path(cairo_t* cr, const Polyline& line, const std::vector<glm::dvec2>* curve);
// Appends the variable-width outline (discs + tangent quads, all one orientation so a nonzero
// fill gives their exact union): fill it, do not stroke it.
void add_outline_path(cairo_t* cr, const Polyline& line, const std::vector<double>& widths);
// Strokes or fills one stroke with the current source, choosing by its extras.
void draw_stroke(cairo_t* cr, const Stroke& stroke, const StrokeExtras& extras, std::size_t index);
// An ARGB32 surface holding the image in 8-bit sRGB, premultiplied as cairo wants.
cairo_surface_t* srgb_surface(const Image& image);

}  // namespace lw::cairo_drawing
