#pragma once
// Measuring the GL outlines against the exact lines: free functions over line masks, images
// and image-space polylines (geometry/polyline.h), so the `linework compare` command and the
// tests share them. Distances are in pixels; "within r px" means the Chebyshev distance between
// pixel centres is at most r (the (2r+1) x (2r+1) square around a pixel).
#include <cstddef>
#include <vector>

#include "geometry/polyline.h"
#include "shading/gl/line_mask.h"
#include "shading/image.h"

namespace lw {

// Every pixel a polyline passes through (1 px wide, 8-connected or better), inside the image.
// Only visible polylines (qi == 0) unless include_hidden.
LineMask rasterize_polylines(const std::vector<Polyline>& lines, int width, int height,
                             bool include_hidden = false);

// Pixels within radius_px of a set pixel.
LineMask dilate(const LineMask& mask, int radius_px);

struct LineMatch {
  std::size_t exact_pixels = 0;   // set in the exact mask
  std::size_t gl_pixels = 0;      // set in the GL mask
  std::size_t exact_covered = 0;  // exact pixels with a GL pixel within tolerance
  std::size_t gl_near_exact = 0;  // GL pixels with an exact pixel within tolerance
  double recall = 0;              // exact_covered / exact_pixels (1 when there are none)
  double precision = 0;           // gl_near_exact / gl_pixels (1 when there are none)
};
// Recall and precision of the GL mask against the exact one. Both masks must have one size.
LineMatch match_lines(const LineMask& exact, const LineMask& gl, int tolerance_px = 1);

// How find_gaps decides that a point of an exact chain is drawn by the GL image.
enum class GapProbe {
  // The middle of the GL band: the report's quads lie on one side of their edge, band_width_px
  // wide, so the points band_width_px / 2 to either side of the chain (along its normal,
  // bisecting the corners) are probed, covered when either pixel is set. This sees the
  // report's feathering: the notches that open between consecutive quads at convex turns.
  band_centre,
  // Any GL pixel within tolerance_px of the chain itself (what recall counts): blind to
  // notches, which lie beside the line, but sees every place a quad is missing or clipped.
  at_line,
};

struct GapOptions {
  double step_px = 0.25;     // sampling step along the chains
  GapProbe probe = GapProbe::band_centre;
  double band_width_px = 2.0;  // band_centre: the GL line width (GlOptions::edge_width_px)
  int tolerance_px = 1;      // at_line (and depth_clip_loss): a GL pixel within this covers
  double min_gap_px = 0.5;   // uncovered runs shorter than this are not gaps
};
struct GapStats {
  int gaps = 0;                 // uncovered runs of at least min_gap_px along the chains
  double gap_length_px = 0;     // their total length
  double chain_length_px = 0;   // length of the chains inside the image
  double covered_length_px = 0; // length with a GL pixel within tolerance
};
// Walks every visible chain (inside the image) and counts where the GL mask leaves it. A
// closed chain's runs wrap around its start. chain_length_px and covered_length_px use the
// options' probe too.
GapStats find_gaps(const std::vector<Polyline>& exact, const LineMask& gl, const GapOptions& options = {});

struct DepthClipLoss {
  double chain_length_px = 0;      // visible exact length inside the image
  double covered_standard_px = 0;  // covered by the report's depth-tested quads
  double covered_at_edge_px = 0;   // covered when quads are kept by the depth at their edge
  double lost_px = 0;              // covered at_edge but not standard: lost to depth clipping
  double lost_fraction = 0;        // lost_px / chain_length_px
};
// The exact visible length the GL image loses to depth clipping (the report's section 2.3):
// the length covered by the edge-depth-tested mask (render_lines with EdgeDepthTest::at_edge)
// but not by the standard one, probed at the line (GapProbe::at_line with tolerance_px
// whatever options.probe says). Misses that both share (gaps, missing quads) do not count.
DepthClipLoss depth_clip_loss(const std::vector<Polyline>& exact, const LineMask& gl_standard,
                              const LineMask& gl_at_edge, const GapOptions& options = {});

struct ShadingDifference {
  double mean_levels = 0;     // mean |a - b| over pixels and RGB, in 8-bit sRGB levels
  double max_levels = 0;
  double over_16_fraction = 0;  // pixels with some channel differing by more than 16 levels
};
// Both images over white (premultiplied: c + (1 - a)), then sRGB-encoded, as a PNG shows them.
// `ignore`, when not empty (same size), masks out pixels (e.g. lines) from the statistics.
ShadingDifference shading_difference(const Image& a, const Image& b, const LineMask* ignore = nullptr);

// White background; black: exact pixels the GL covers; red: exact pixels it misses; blue: GL
// pixels not near an exact line; orange: exact pixels lost to depth clipping (when gl_at_edge
// is given: covered by it and not by gl).
Image line_difference_image(const LineMask& exact, const LineMask& gl, int tolerance_px = 1,
                            const LineMask* gl_at_edge = nullptr);
// |a - b| per channel (over white, sRGB), scaled by `gain` and shown dark on white.
Image shading_difference_image(const Image& a, const Image& b, float gain = 4.0f);

}  // namespace lw
