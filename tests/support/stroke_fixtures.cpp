#include "stroke_fixtures.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <numbers>

namespace lw::testing {

Stroke make_stroke(const std::vector<glm::dvec2>& points, bool closed, double width) {
  Stroke s;
  for (const glm::dvec2& p : points) s.line.points.emplace_back(p, 1.0);
  s.line.closed = closed;
  s.style.width_px = width;
  return s;
}

std::vector<glm::dvec2> circle(glm::dvec2 c, double r, int n) {
  std::vector<glm::dvec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    p.push_back(c + r * glm::dvec2(std::cos(a), std::sin(a)));
  }
  return p;
}

double segment_distance(glm::dvec2 q, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(q - (a + t * ab));
}

double distance_to_polylines(glm::dvec2 q, const std::vector<Polyline>& lines) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polyline& c : lines) {
    const std::size_t n = c.points.size();
    if (n == 1) best = std::min(best, glm::length(q - glm::dvec2(c.points[0])));
    for (std::size_t i = 0; n > 1 && i + 1 < n + (c.closed ? 1 : 0); ++i)
      best = std::min(best, segment_distance(q, glm::dvec2(c.points[i]), glm::dvec2(c.points[(i + 1) % n])));
  }
  return best;
}

std::vector<bool> geometric_mask(const std::vector<Stroke>& strokes, int width, int height) {
  std::vector<bool> mask(std::size_t(width) * std::size_t(height), false);
  for (const Stroke& s : strokes) {
    std::vector<glm::dvec3> p = s.line.points;
    if (s.line.closed) p.push_back(p.front());
    const double r = 0.5 * s.style.width_px;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      const glm::dvec2 a(p[i]), b(p[i + 1]);
      const glm::ivec2 lo = glm::max(glm::ivec2(glm::floor(glm::min(a, b) - r - 1.0)), glm::ivec2(0));
      const glm::ivec2 hi = glm::min(glm::ivec2(glm::ceil(glm::max(a, b) + r + 1.0)), glm::ivec2(width - 1, height - 1));
      for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x)
          if (segment_distance({x + 0.5, y + 0.5}, a, b) <= r)
            mask[std::size_t(y) * std::size_t(width) + std::size_t(x)] = true;
    }
  }
  return mask;
}

}  // namespace lw::testing
