#pragma once
// Strokes drawn over the shading: anti-aliased with cairo (round joins and caps, widths in
// pixels), blended into the float Image as SVG and PDF viewers blend them (LineBlend). Also the
// 8-bit PNG encoding that the SVG writer embeds.
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/polyline.h"
#include "shading/image.h"

namespace lw {

// How an anti-aliased line edge mixes with what is under it. Coverage (a pixel's share of the
// line) is the same either way; what differs is the number it is applied to:
// - srgb: to the display-encoded (sRGB) values, as cairo, rsvg, browsers, Inkscape and PDF
//   viewers do when they draw the SVG or PDF: the PNG's lines carry the same ink, and a 1.5 px
//   crease reads as black, not grey, at 1:1.
// - linear: to linear light, the physically mean value of the pixel's area (a half-covered edge
//   of a black line on white is linear 0.5, sRGB 0.74): lighter edges, about a sixth less ink
//   in the 8-bit file than viewers give the same SVG.
enum class LineBlend { srgb, linear };

// Draws the strokes, in order (strokes of one colour are drawn together, groups in the order
// their colour first appears), over `shading` in place. Stroke coordinates are the image's
// pixels: (0,0) is the top-left corner of the top-left pixel.
void composite_strokes(Image& shading, const std::vector<Stroke>& strokes, LineBlend blend = LineBlend::srgb);

// The rows each stroke can touch (its points or curve controls, its widest half width and a
// pixel for anti-aliasing), for drawing an image band by band: a band skips the strokes that
// cannot reach it, which leaves its pixels exactly as they were.
struct StrokeRows {
  std::vector<double> top, bottom;  // per stroke: image y of its upper and lower reach
};
StrokeRows stroke_rows(const std::vector<Stroke>& strokes);
// composite_strokes on a band of an image: `band` holds image rows [y0, y0 + band.height).
// Every pixel comes out as in composite_strokes on the whole image (cairo draws the strokes
// translated by -y0, a whole number of pixels, clipped to the band), up to cairo's rounding of
// the shifted coordinates to its 1/256 pixel grid: at most one level of coverage on an edge.
void composite_strokes_rows(Image& band, int y0, const std::vector<Stroke>& strokes, const StrokeRows& rows,
                            LineBlend blend = LineBlend::srgb);
// Pixel art: the strokes on the grid of `block` x `block` pixel blocks the pixel pass made
// (aligned to the top-left corner), so outline and blocks agree: every stroke one block wide,
// without anti-aliasing (a block is ink where the line, scaled to one pixel a block, covers
// its centre), in its colour over the block, then the nearest `palette` colour (none: as is).
void composite_strokes_on_grid(Image& image, const std::vector<Stroke>& strokes, int block,
                               const std::vector<glm::vec3>& palette);

// The union coverage (0..1, row-major from the top) the strokes leave on a width x height
// raster, ignoring colour: what composite_strokes blends, for masks and tests.
std::vector<float> stroke_coverage(int width, int height, const std::vector<Stroke>& strokes);

// 8-bit sRGB PNG with straight alpha, as bytes (for SVG's embedded <image>).
std::string encode_png(const Image& image);


}  // namespace lw
