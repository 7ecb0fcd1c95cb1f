#include "shading/gl/compare.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "geometry/error.h"

namespace lw {

namespace {

// The segments of a polyline, closing it when it is closed.
template <class F>
void for_each_segment(const Polyline& line, F&& f) {
  const std::size_t n = line.points.size();
  if (n == 1) f(glm::dvec2(line.points[0]), glm::dvec2(line.points[0]));
  for (std::size_t i = 0; i + 1 < n; ++i) f(glm::dvec2(line.points[i]), glm::dvec2(line.points[i + 1]));
  if (line.closed && n > 2) f(glm::dvec2(line.points[n - 1]), glm::dvec2(line.points[0]));
}

bool inside_image(const glm::dvec2& p, int width, int height) {
  return p.x >= 0.0 && p.y >= 0.0 && p.x < double(width) && p.y < double(height);
}

bool near_set_pixel(const LineMask& mask, int x, int y, int r) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (mask.inside(x + dx, y + dy) && mask.at(x + dx, y + dy)) return true;
  return false;
}

bool covered_at(const LineMask& mask, const glm::dvec2& p, int r) {
  return near_set_pixel(mask, int(std::floor(p.x)), int(std::floor(p.y)), r);
}

bool pixel_set(const LineMask& mask, const glm::dvec2& p) {
  const int x = int(std::floor(p.x)), y = int(std::floor(p.y));
  return mask.inside(x, y) && mask.at(x, y);
}

glm::dvec2 left_normal(const glm::dvec2& a, const glm::dvec2& b) {
  const glm::dvec2 d = b - a;
  const double length = glm::length(d);
  return length > 0.0 ? glm::dvec2(-d.y, d.x) / length : glm::dvec2(0.0);
}

// Calls f(point, normal, length it stands for) every <= step px along the chain. The normal
// turns from one segment's to the next over the corners, bisecting them at the vertices, so
// band probes sweep through the notch a convex corner leaves between two quads.
template <class F>
void sample_along(const Polyline& line, double step, F&& f) {
  const std::size_t n = line.points.size();
  if (n == 0) return;
  std::vector<glm::dvec2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = glm::dvec2(line.points[i]);
  const bool closed = line.closed && n > 2;
  const std::size_t segments = n == 1 ? 1 : (closed ? n : n - 1);
  std::vector<glm::dvec2> segment_normal(segments);
  for (std::size_t s = 0; s < segments; ++s) segment_normal[s] = left_normal(p[s], p[(s + 1) % n]);
  // Vertex normals: the bisector of the neighbouring segments' normals, or the one segment's
  // at open ends and where the chain doubles back (no usable bisector).
  const auto vertex_normal = [&](std::size_t s, bool at_end) {
    const std::size_t v = at_end ? (s + 1) % n : s;
    const bool has_before = closed || v > 0, has_after = closed || v + 1 < n;
    if (!has_before || !has_after || segments == 1) return segment_normal[s];
    const glm::dvec2 before = segment_normal[(v + segments - 1) % segments], after = segment_normal[v % segments];
    const glm::dvec2 sum = before + after;
    return glm::length(sum) > 0.2 ? sum / glm::length(sum) : segment_normal[s];
  };
  for (std::size_t s = 0; s < segments; ++s) {
    const glm::dvec2 a = p[s], b = p[(s + 1) % n];
    const glm::dvec2 na = vertex_normal(s, false), nb = vertex_normal(s, true);
    const double length = glm::length(b - a);
    const int k = std::max(1, int(std::ceil(length / step)));
    for (int i = 0; i <= k; ++i) {
      // k + 1 samples including both ends, so corners are probed exactly; ends stand for half.
      const double t = double(i) / double(k);
      glm::dvec2 normal = na * (1.0 - t) + nb * t;
      normal = glm::length(normal) > 0.0 ? normal / glm::length(normal) : segment_normal[s];
      const double weight = (i == 0 || i == k) ? 0.5 : 1.0;
      f(a + (b - a) * t, normal, weight * length / double(k));
    }
  }
}

bool probe_covered(const LineMask& gl, const glm::dvec2& p, const glm::dvec2& normal, const GapOptions& o) {
  if (o.probe == GapProbe::at_line) return covered_at(gl, p, o.tolerance_px);
  const glm::dvec2 offset = normal * (0.5 * o.band_width_px);
  return pixel_set(gl, p + offset) || pixel_set(gl, p - offset);
}

// A chain sampled along its length, inside the image only, in order.
struct ChainSamples {
  std::vector<std::uint8_t> covered;
  std::vector<double> length;         // px of chain the sample stands for
  std::vector<std::uint8_t> breaks;   // 1 where the chain left the image before this sample
};

ChainSamples sample_chain(const Polyline& line, const LineMask& gl, const GapOptions& o) {
  ChainSamples s;
  bool outside = false;
  sample_along(line, o.step_px, [&](const glm::dvec2& p, const glm::dvec2& normal, double length) {
    if (!inside_image(p, gl.width, gl.height)) {
      outside = true;
      return;
    }
    s.covered.push_back(probe_covered(gl, p, normal, o) ? 1 : 0);
    s.length.push_back(length);
    s.breaks.push_back(outside ? 1 : 0);
    outside = false;
  });
  return s;
}

glm::vec3 over_white_srgb(const glm::vec4& c) {
  const glm::vec3 rgb = glm::vec3(c) + glm::vec3(1.0f - c.a);
  return {srgb_from_linear(std::clamp(rgb.r, 0.0f, 1.0f)), srgb_from_linear(std::clamp(rgb.g, 0.0f, 1.0f)),
          srgb_from_linear(std::clamp(rgb.b, 0.0f, 1.0f))};
}

// Length covered by a mask along visible chains inside the image.
double covered_length(const std::vector<Polyline>& exact, const LineMask& mask, const GapOptions& o,
                      double* total_length) {
  double covered = 0, total = 0;
  for (const Polyline& line : exact) {
    if (!line.visible()) continue;
    sample_along(line, o.step_px, [&](const glm::dvec2& p, const glm::dvec2& normal, double length) {
      if (!inside_image(p, mask.width, mask.height)) return;
      total += length;
      if (probe_covered(mask, p, normal, o)) covered += length;
    });
  }
  if (total_length) *total_length = total;
  return covered;
}

}  // namespace

LineMask rasterize_polylines(const std::vector<Polyline>& lines, int width, int height, bool include_hidden) {
  LineMask mask(width, height);
  for (const Polyline& line : lines) {
    if (!include_hidden && !line.visible()) continue;
    for_each_segment(line, [&](const glm::dvec2& a, const glm::dvec2& b) {
      // Dense sampling (1/8 px) marks every pixel the segment passes through but for corner
      // grazes shorter than that, which is what a 1-px reference line should hold.
      const double length = glm::length(b - a);
      const int n = std::max(1, int(std::ceil(length * 8.0)));
      for (int i = 0; i <= n; ++i) {
        const glm::dvec2 p = a + (b - a) * (double(i) / double(n));
        if (!inside_image(p, width, height)) continue;
        mask.set(int(std::floor(p.x)), int(std::floor(p.y)));
      }
    });
  }
  return mask;
}

LineMask dilate(const LineMask& mask, int radius_px) {
  LineMask out(mask.width, mask.height);
  tbb::parallel_for(0, mask.height, [&](int y) {
    for (int x = 0; x < mask.width; ++x)
      if (near_set_pixel(mask, x, y, radius_px)) out.set(x, y);
  });
  return out;
}

LineMatch match_lines(const LineMask& exact, const LineMask& gl, int tolerance_px) {
  LW_CHECK(exact.width == gl.width && exact.height == gl.height);
  const LineMask gl_near = dilate(gl, tolerance_px);
  const LineMask exact_near = dilate(exact, tolerance_px);
  LineMatch m;
  for (std::size_t i = 0; i < exact.on.size(); ++i) {
    m.exact_pixels += exact.on[i];
    m.gl_pixels += gl.on[i];
    m.exact_covered += exact.on[i] & gl_near.on[i];
    m.gl_near_exact += gl.on[i] & exact_near.on[i];
  }
  m.recall = m.exact_pixels ? double(m.exact_covered) / double(m.exact_pixels) : 1.0;
  m.precision = m.gl_pixels ? double(m.gl_near_exact) / double(m.gl_pixels) : 1.0;
  return m;
}

GapStats find_gaps(const std::vector<Polyline>& exact, const LineMask& gl, const GapOptions& o) {
  LW_CHECK(o.step_px > 0.0);
  GapStats stats;
  double total = 0;
  stats.covered_length_px = covered_length(exact, gl, o, &total);
  stats.chain_length_px = total;
  for (const Polyline& line : exact) {
    if (!line.visible()) continue;
    const ChainSamples s = sample_chain(line, gl, o);
    const std::size_t n = s.covered.size();
    if (n == 0) continue;
    // Runs of uncovered samples, as lengths; a run is cut where the chain left the image.
    std::vector<double> runs;
    bool first_run_at_start = false, last_run_at_end = false;
    for (std::size_t i = 0; i < n;) {
      if (s.covered[i]) {
        ++i;
        continue;
      }
      double run = 0;
      const std::size_t begin = i;
      do run += s.length[i++];
      while (i < n && !s.covered[i] && !s.breaks[i]);
      if (begin == 0) first_run_at_start = true;
      if (i == n) last_run_at_end = true;
      runs.push_back(run);
    }
    // A closed chain that never left the image joins its last run to its first.
    const bool wraps = line.closed && std::none_of(s.breaks.begin(), s.breaks.end(), [](std::uint8_t b) { return b; });
    if (wraps && runs.size() >= 2 && first_run_at_start && last_run_at_end) {
      runs.front() += runs.back();
      runs.pop_back();
    }
    for (const double length : runs) {
      if (length + 1e-9 < o.min_gap_px) continue;
      ++stats.gaps;
      stats.gap_length_px += length;
    }
  }
  return stats;
}

DepthClipLoss depth_clip_loss(const std::vector<Polyline>& exact, const LineMask& gl_standard,
                              const LineMask& gl_at_edge, const GapOptions& options) {
  LW_CHECK(gl_standard.width == gl_at_edge.width && gl_standard.height == gl_at_edge.height);
  GapOptions o = options;
  o.probe = GapProbe::at_line;
  DepthClipLoss loss;
  for (const Polyline& line : exact) {
    if (!line.visible()) continue;
    sample_along(line, o.step_px, [&](const glm::dvec2& p, const glm::dvec2& normal, double length) {
      if (!inside_image(p, gl_standard.width, gl_standard.height)) return;
      loss.chain_length_px += length;
      const bool standard = probe_covered(gl_standard, p, normal, o);
      const bool at_edge = probe_covered(gl_at_edge, p, normal, o);
      if (standard) loss.covered_standard_px += length;
      if (at_edge) loss.covered_at_edge_px += length;
      if (at_edge && !standard) loss.lost_px += length;
    });
  }
  loss.lost_fraction = loss.chain_length_px > 0 ? loss.lost_px / loss.chain_length_px : 0.0;
  return loss;
}

ShadingDifference shading_difference(const Image& a, const Image& b, const LineMask* ignore) {
  LW_CHECK(a.width == b.width && a.height == b.height);
  LW_CHECK(!ignore || (ignore->width == a.width && ignore->height == a.height));
  ShadingDifference d;
  double sum = 0;
  std::size_t count = 0, over = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (ignore && ignore->on[i]) continue;
    const glm::vec3 diff = glm::abs(over_white_srgb(a.pixels[i]) - over_white_srgb(b.pixels[i])) * 255.0f;
    sum += double(diff.r) + double(diff.g) + double(diff.b);
    const double m = double(std::max({diff.r, diff.g, diff.b}));
    d.max_levels = std::max(d.max_levels, m);
    if (m > 16.0) ++over;
    ++count;
  }
  d.mean_levels = count ? sum / (3.0 * double(count)) : 0.0;
  d.over_16_fraction = count ? double(over) / double(count) : 0.0;
  return d;
}

Image line_difference_image(const LineMask& exact, const LineMask& gl, int tolerance_px, const LineMask* gl_at_edge) {
  LW_CHECK(exact.width == gl.width && exact.height == gl.height);
  const LineMask gl_near = dilate(gl, tolerance_px);
  const LineMask exact_near = dilate(exact, tolerance_px);
  const LineMask at_edge_near = gl_at_edge ? dilate(*gl_at_edge, tolerance_px) : LineMask();
  Image image(exact.width, exact.height, glm::vec4(1.0f));
  const glm::vec4 black(0, 0, 0, 1), red(0.9f, 0.02f, 0.02f, 1), blue(0.05f, 0.2f, 0.9f, 1),
      orange(1.0f, 0.45f, 0.0f, 1), grey(0.75f, 0.75f, 0.75f, 1);
  for (std::size_t i = 0; i < exact.on.size(); ++i) {
    if (exact.on[i]) {
      if (gl_near.on[i]) image.pixels[i] = black;
      else if (gl_at_edge && at_edge_near.on[i]) image.pixels[i] = orange;
      else image.pixels[i] = red;
    } else if (gl.on[i]) {
      image.pixels[i] = exact_near.on[i] ? grey : blue;
    }
  }
  return image;
}

Image shading_difference_image(const Image& a, const Image& b, float gain) {
  LW_CHECK(a.width == b.width && a.height == b.height);
  Image image(a.width, a.height);
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec3 diff = glm::abs(over_white_srgb(a.pixels[i]) - over_white_srgb(b.pixels[i])) * gain;
    const glm::vec3 shown = glm::clamp(glm::vec3(1.0f) - diff, 0.0f, 1.0f);
    image.pixels[i] = glm::vec4(linear_from_srgb(shown.r), linear_from_srgb(shown.g), linear_from_srgb(shown.b), 1.0f);
  }
  return image;
}

}  // namespace lw
