#include "shading/composite.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numbers>

#include <cairo.h>
#include <tbb/parallel_for.h>

#include "geometry/error.h"
#include "geometry/math.h"
#include "shading/shade.h"
#include "shading/srgb8.h"

// How this file avoids sRGB/linear mistakes
// -----------------------------------------
// cairo blends whatever numbers it is given, and its 8-bit buffers are too coarse for linear
// colour (dark linear values band). So cairo is never given a colour here: every group of
// same-coloured strokes is drawn in opaque white into an A8 surface, which then holds pure
// geometric coverage (a fraction of the pixel's area) in [0, 1] with 1/255 steps that only
// matter on anti-aliased edges. The blend happens afterwards, in float, on premultiplied values:
//     out = colour * (alpha * coverage) + out * (1 - alpha * coverage)
// either on linear values (LineBlend::linear) or on sRGB-encoded ones (LineBlend::srgb, the
// default), the numbers every SVG and PDF viewer blends, so that a PNG and the SVG of the same
// drawing carry the same ink. Fully covered pixels get the line's colour either way; the image
// stays linear and is converted to sRGB only when an 8-bit file is written
// (shading/image_io.cpp, and srgb_surface below for the SVG's embedded PNG).

namespace lw {

// cairo drawing of strokes and images, used by the compositing below (and the same operators
// the PDF writer emits itself, shading/pdf.cpp).
namespace cairo_drawing {

// Sets line width, round caps and joins and the (cap-compensated) dash pattern.
void set_pen(cairo_t* cr, const StrokeStyle& style);
// Appends the stroke's path: the polyline, or `curve` (Bezier controls) when given.
void add_centre_path(cairo_t* cr, const Polyline& line, const std::vector<glm::dvec2>* curve);
// Appends the variable-width outline (stroke_outline: one loop per open line, nonzero fill
// gives the union of its discs and tangent quads): fill it, do not stroke it.
void add_outline_path(cairo_t* cr, const Polyline& line, const std::vector<double>& widths);
// Strokes or fills one stroke with the current source: its width profile as a filled outline,
// else its curve or its polyline, stroked.
void draw_stroke(cairo_t* cr, const Stroke& stroke);
// An ARGB32 surface holding the image in 8-bit sRGB, premultiplied as cairo wants.
cairo_surface_t* srgb_surface(const Image& image);

}  // namespace cairo_drawing

namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

SurfacePtr checked_surface(cairo_surface_t* s, const char* what) {
  SurfacePtr out(s);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS)
    throw InputError(std::string(what) + ": cairo: " +
                     cairo_status_to_string(cairo_surface_status(s)));
  return out;
}

// Coverage of the given strokes in an A8 surface of the image's size (of rows y0.. of it).
SurfacePtr coverage_surface(int width, int height, const std::vector<Stroke>& strokes,
                            const std::vector<std::size_t>& indices, int y0 = 0) {
  SurfacePtr surface =
      checked_surface(cairo_image_surface_create(CAIRO_FORMAT_A8, width, height), "stroke layer");
  ContextPtr cr(cairo_create(surface.get()));
  cairo_set_source_rgba(cr.get(), 1, 1, 1, 1);
  cairo_set_antialias(cr.get(), CAIRO_ANTIALIAS_GOOD);
  if (y0 != 0) cairo_translate(cr.get(), 0.0, -double(y0));
  for (std::size_t i : indices) cairo_drawing::draw_stroke(cr.get(), strokes[i]);
  cairo_surface_flush(surface.get());
  return surface;
}

// Stroke indices grouped by exact colour, groups in order of first appearance.
std::vector<std::vector<std::size_t>> colour_groups(const std::vector<Stroke>& strokes) {
  std::vector<glm::vec4> colours;
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    const glm::vec4 c = strokes[i].style.color;
    auto it = std::find(colours.begin(), colours.end(), c);
    if (it == colours.end()) {
      colours.push_back(c);
      groups.emplace_back();
      it = colours.end() - 1;
    }
    groups[std::size_t(it - colours.begin())].push_back(i);
  }
  return groups;
}

glm::vec3 srgb_encoded(const glm::vec3& linear) {
  return {srgb_from_linear(linear.r), srgb_from_linear(linear.g), srgb_from_linear(linear.b)};
}

// `line` (straight sRGB) at opacity `a` over `under` (premultiplied linear), mixed as a viewer
// mixes premultiplied sRGB values; the result is premultiplied linear again.
glm::vec4 blend_in_srgb(const glm::vec3& line, float a, const glm::vec4& under) {
  const float out_alpha = a + under.a * (1.0f - a);
  if (out_alpha <= 0.0f) return glm::vec4(0.0f);
  glm::vec3 mixed = line * a;
  if (under.a > 0.0f) mixed += srgb_encoded(glm::vec3(under) / under.a) * (under.a * (1.0f - a));
  mixed /= out_alpha;
  return glm::vec4(linear_from_srgb(mixed.r), linear_from_srgb(mixed.g), linear_from_srgb(mixed.b), 1.0f) *
         out_alpha;
}

void check_width_profiles(const std::vector<Stroke>& strokes) {
  for (const Stroke& s : strokes) LW_CHECK(s.widths_px.empty() || s.widths_px.size() == s.line.points.size());
}

}  // namespace

StrokeRows stroke_rows(const std::vector<Stroke>& strokes) {
  StrokeRows rows;
  rows.top.resize(strokes.size());
  rows.bottom.resize(strokes.size());
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    const Stroke& s = strokes[i];
    double lo = 1e300, hi = -1e300;
    for (const glm::dvec3& p : s.line.points) {
      lo = std::min(lo, p.y);
      hi = std::max(hi, p.y);
    }
    // A Bezier lies inside its controls' hull.
    for (const glm::dvec2& p : s.curve) {
      lo = std::min(lo, p.y);
      hi = std::max(hi, p.y);
    }
    double half = 0.5 * s.style.width_px;
    for (double w : s.widths_px) half = std::max(half, 0.5 * w);
    rows.top[i] = lo - half - 2.0;
    rows.bottom[i] = hi + half + 2.0;
  }
  return rows;
}

void composite_strokes_rows(Image& band, int y0, const std::vector<Stroke>& strokes, const StrokeRows& rows,
                            LineBlend blend) {
  check_width_profiles(strokes);
  if (band.width <= 0 || band.height <= 0) return;
  LW_CHECK(rows.top.size() == strokes.size());
  const double top = double(y0), bottom = double(y0 + band.height);
  for (std::vector<std::size_t> group : colour_groups(strokes)) {
    const glm::vec4 colour = strokes[group.front()].style.color;  // linear, straight alpha
    const glm::vec4 premultiplied(glm::vec3(colour) * colour.a, colour.a);
    std::erase_if(group, [&](std::size_t i) { return !(rows.bottom[i] >= top && rows.top[i] <= bottom); });
    if (group.empty()) continue;
    SurfacePtr layer = coverage_surface(band.width, band.height, strokes, group, y0);
    const unsigned char* data = cairo_image_surface_get_data(layer.get());
    const int stride = cairo_image_surface_get_stride(layer.get());
    const glm::vec3 encoded_colour = srgb_encoded(glm::vec3(colour));
    tbb::parallel_for(0, band.height, [&](int y) {
      const unsigned char* row = data + std::ptrdiff_t(y) * stride;
      for (int x = 0; x < band.width; ++x) {
        if (row[x] == 0) continue;
        const float coverage = float(row[x]) * (1.0f / 255.0f);
        glm::vec4& dst = band.at(x, y);
        if (blend == LineBlend::srgb && colour.a * coverage < 1.0f)
          dst = blend_in_srgb(encoded_colour, colour.a * coverage, dst);
        else
          dst = premultiplied * coverage + dst * (1.0f - colour.a * coverage);
      }
    });
  }
}

void composite_strokes(Image& shading, const std::vector<Stroke>& strokes, LineBlend blend) {
  composite_strokes_rows(shading, 0, strokes, stroke_rows(strokes), blend);
}

namespace {

// The stroke on a grid of `block` pixels, one grid cell a pixel: one cell wide, its dashes at
// least two cells on and one off (so a dash survives the coarse grid), no width profile (a
// taper has no meaning one cell wide).
Stroke grid_stroke(const Stroke& stroke, int block) {
  const double k = 1.0 / double(block);
  Stroke s;
  s.line = stroke.line;
  for (glm::dvec3& p : s.line.points) p = glm::dvec3(p.x * k, p.y * k, p.z);
  for (const glm::dvec2& c : stroke.curve) s.curve.push_back(c * k);
  s.style.color = stroke.style.color;
  s.style.width_px = 1.0;
  for (std::size_t i = 0; i < stroke.style.dash_px.size(); ++i)
    s.style.dash_px.push_back(std::max(stroke.style.dash_px[i] * k, i % 2 == 0 ? 2.0 : 1.0));
  return s;
}

}  // namespace

void composite_strokes_on_grid(Image& image, const std::vector<Stroke>& strokes, int block,
                               const std::vector<glm::vec3>& palette) {
  check_width_profiles(strokes);
  block = std::max(block, 1);
  const int gw = (image.width + block - 1) / block, gh = (image.height + block - 1) / block;
  if (gw <= 0 || gh <= 0) return;
  std::vector<Stroke> grid;
  grid.reserve(strokes.size());
  for (const Stroke& s : strokes) grid.push_back(grid_stroke(s, block));
  for (const std::vector<std::size_t>& group : colour_groups(grid)) {
    const glm::vec4 colour = grid[group.front()].style.color;  // linear, straight alpha
    SurfacePtr layer =
        checked_surface(cairo_image_surface_create(CAIRO_FORMAT_A8, gw, gh), "stroke layer");
    {
      ContextPtr cr(cairo_create(layer.get()));
      cairo_set_source_rgba(cr.get(), 1, 1, 1, 1);
      // Whole cells only: a cell is ink where the one-cell-wide line covers its centre.
      cairo_set_antialias(cr.get(), CAIRO_ANTIALIAS_NONE);
      for (std::size_t i : group) cairo_drawing::draw_stroke(cr.get(), grid[i]);
    }
    cairo_surface_flush(layer.get());
    const unsigned char* data = cairo_image_surface_get_data(layer.get());
    const int stride = cairo_image_surface_get_stride(layer.get());
    tbb::parallel_for(0, gh, [&](int cy) {
      const unsigned char* row = data + std::ptrdiff_t(cy) * stride;
      for (int cx = 0; cx < gw; ++cx) {
        if (row[cx] == 0) continue;
        // The block's colour under the ink (its top-left pixel: the pixel pass made it uniform),
        // the ink over it, then the nearest palette colour, so the block stays in the palette.
        const glm::vec4 under = image.at(cx * block, cy * block);
        const glm::vec4 over(glm::vec3(colour) * colour.a + glm::vec3(under) * (1.0f - colour.a),
                             colour.a + under.a * (1.0f - colour.a));
        glm::vec4 out = over;
        if (!palette.empty() && over.a > 0.0f)
          out = glm::vec4(nearest_palette_color(palette, glm::vec3(over) / over.a) * over.a, over.a);
        const int x1 = std::min((cx + 1) * block, image.width), y1 = std::min((cy + 1) * block, image.height);
        for (int y = cy * block; y < y1; ++y)
          for (int x = cx * block; x < x1; ++x) image.at(x, y) = out;
      }
    });
  }
}

std::vector<float> stroke_coverage(int width, int height, const std::vector<Stroke>& strokes) {
  check_width_profiles(strokes);
  std::vector<float> coverage(std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0)), 0.0f);
  if (width <= 0 || height <= 0 || strokes.empty()) return coverage;
  std::vector<std::size_t> all(strokes.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  SurfacePtr layer = coverage_surface(width, height, strokes, all);
  const unsigned char* data = cairo_image_surface_get_data(layer.get());
  const int stride = cairo_image_surface_get_stride(layer.get());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      coverage[std::size_t(y) * std::size_t(width) + std::size_t(x)] =
          float(data[std::ptrdiff_t(y) * stride + x]) * (1.0f / 255.0f);
  return coverage;
}

std::string encode_png(const Image& image) {
  SurfacePtr surface(cairo_drawing::srgb_surface(image));
  std::string bytes;
  auto append = [](void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface.get(), append, &bytes);
  if (status != CAIRO_STATUS_SUCCESS)
    throw InputError(std::string("PNG encoding: cairo: ") + cairo_status_to_string(status));
  return bytes;
}

namespace cairo_drawing {

void set_pen(cairo_t* cr, const StrokeStyle& style) {
  cairo_set_line_width(cr, style.width_px);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  const std::vector<double> dashes = dashes_for_round_caps(style.dash_px, style.width_px);
  cairo_set_dash(cr, dashes.data(), int(dashes.size()), 0.0);
}

void add_centre_path(cairo_t* cr, const Polyline& line, const std::vector<glm::dvec2>* curve) {
  cairo_new_sub_path(cr);
  if (curve && curve->size() >= 4) {
    const std::vector<glm::dvec2>& c = *curve;
    cairo_move_to(cr, c[0].x, c[0].y);
    for (std::size_t i = 1; i + 2 < c.size(); i += 3)
      cairo_curve_to(cr, c[i].x, c[i].y, c[i + 1].x, c[i + 1].y, c[i + 2].x, c[i + 2].y);
    // A fitted closed line already ends where it starts; closing makes the join a join.
    if (line.closed) cairo_close_path(cr);
    return;
  }
  if (line.points.empty()) return;
  cairo_move_to(cr, line.points[0].x, line.points[0].y);
  for (std::size_t i = 1; i < line.points.size(); ++i)
    cairo_line_to(cr, line.points[i].x, line.points[i].y);
  if (line.closed) cairo_close_path(cr);
}

void add_outline_path(cairo_t* cr, const Polyline& line, const std::vector<double>& widths) {
  LW_CHECK(widths.size() == line.points.size());
  for (const std::vector<glm::dvec2>& loop : stroke_outline(line, widths)) {
    if (loop.empty()) continue;
    cairo_move_to(cr, loop[0].x, loop[0].y);
    for (std::size_t i = 1; i < loop.size(); ++i) cairo_line_to(cr, loop[i].x, loop[i].y);
    cairo_close_path(cr);
  }
}

void draw_stroke(cairo_t* cr, const Stroke& stroke) {
  if (stroke.line.points.empty()) return;
  cairo_new_path(cr);
  if (!stroke.widths_px.empty()) {
    add_outline_path(cr, stroke.line, stroke.widths_px);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    cairo_fill(cr);
    return;
  }
  const std::vector<glm::dvec2>* curve = stroke.curve.empty() ? nullptr : &stroke.curve;
  set_pen(cr, stroke.style);
  add_centre_path(cr, stroke.line, curve);
  cairo_stroke(cr);
}

cairo_surface_t* srgb_surface(const Image& image) {
  SurfacePtr surface = checked_surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, std::max(image.width, 1), std::max(image.height, 1)),
      "image");
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  auto byte = [](float v) { return std::uint32_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  tbb::parallel_for(0, image.height, [&](int y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + std::ptrdiff_t(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const glm::vec4 p = image.at(x, y);  // linear, premultiplied
      const float a = std::clamp(p.a, 0.0f, 1.0f);
      if (a <= 0.0f) {
        row[x] = 0;
        continue;
      }
      if (a >= 1.0f) {  // the common case: opaque
        row[x] = 0xffu << 24 | std::uint32_t(srgb8_from_linear(p.r)) << 16 |
                 std::uint32_t(srgb8_from_linear(p.g)) << 8 | srgb8_from_linear(p.b);
        continue;
      }
      // Unpremultiply, encode to sRGB, premultiply again in the encoded space (cairo's format).
      auto encode = [&](float c) { return srgb_from_linear(std::clamp(c / p.a, 0.0f, 1.0f)) * a; };
      const float r = encode(p.r), g = encode(p.g), b = encode(p.b);
      row[x] = byte(a) << 24 | byte(r) << 16 | byte(g) << 8 | byte(b);
    }
  });
  cairo_surface_mark_dirty(surface.get());
  return surface.release();
}

}  // namespace cairo_drawing

}  // namespace lw
