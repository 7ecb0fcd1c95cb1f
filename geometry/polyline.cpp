#include "geometry/polyline.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace lw {

double polyline_length_2d(const Polyline& line) {
  double length = 0.0;
  const std::size_t n = line.points.size();
  for (std::size_t i = 1; i < n; ++i)
    length += glm::length(glm::dvec2(line.points[i]) - glm::dvec2(line.points[i - 1]));
  if (line.closed && n > 2) length += glm::length(glm::dvec2(line.points[0]) - glm::dvec2(line.points[n - 1]));
  return length;
}

std::vector<double> dashes_for_round_caps(const std::vector<double>& dash_px, double width_px) {
  std::vector<double> in = dash_px;
  if (in.size() % 2 == 1) in.insert(in.end(), dash_px.begin(), dash_px.end());
  std::vector<double> out(in.size());
  for (std::size_t i = 0; i + 1 < in.size(); i += 2) {
    const double on = std::max(in[i] - width_px, 0.0);
    out[i] = on;
    out[i + 1] = in[i + 1] + (in[i] - on);
  }
  return out;
}

std::optional<std::array<glm::dvec2, 4>> tangent_quad(glm::dvec2 a, glm::dvec2 b, double r0, double r1) {
  const double len = glm::length(b - a);
  if (len < 1e-12) return std::nullopt;
  const glm::dvec2 d = (b - a) / len, normal(-d.y, d.x);
  // Outer tangents of the two circles: unit normal m with m.d = (r0 - r1) / len.
  const double s = (r0 - r1) / len;
  if (std::abs(s) >= 1.0) return std::nullopt;  // one disc holds the other
  const double c = std::sqrt(1.0 - s * s);
  const glm::dvec2 m_left = d * s + normal * c, m_right = d * s - normal * c;
  std::array<glm::dvec2, 4> q = {a + r0 * m_right, b + r1 * m_right, b + r1 * m_left, a + r0 * m_left};
  double area = 0;
  for (int k = 0; k < 4; ++k) area += q[k].x * q[(k + 1) % 4].y - q[(k + 1) % 4].x * q[k].y;
  if (area < 0) std::swap(q[1], q[3]);
  return q;
}

}  // namespace lw
