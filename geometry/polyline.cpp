#include "geometry/polyline.h"

#include "geometry/math.h"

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

namespace {

// Points on the circle about `centre` from direction angle a0 over `sweep` radians (the end
// included, the start not), within `tolerance` of the circle.
void append_arc(std::vector<glm::dvec2>& out, glm::dvec2 centre, double r, double a0, double sweep, double tolerance) {
  if (r <= 0) return;
  const double step = 2.0 * std::acos(std::max(-1.0, 1.0 - std::min(tolerance / r, 1.0)));
  const int n = std::max(1, int(std::ceil(std::abs(sweep) / std::max(step, 1e-3))));
  for (int k = 1; k <= n; ++k) {
    const double a = a0 + sweep * double(k) / double(n);
    out.push_back(centre + r * glm::dvec2(std::cos(a), std::sin(a)));
  }
}

double angle_of(glm::dvec2 v) { return std::atan2(v.y, v.x); }

// The signed turn from a0 to a1 the short way, in (-pi, pi].
double short_sweep(double a0, double a1) {
  double d = std::fmod(a1 - a0, 2.0 * kPi);
  if (d > kPi) d -= 2.0 * kPi;
  if (d <= -kPi) d += 2.0 * kPi;
  return d;
}

// The half turn from a0 to a1 that passes direction `through` (a cap).
double sweep_through(double a0, double a1, double through) {
  double positive = std::fmod(a1 - a0, 2.0 * kPi);
  if (positive <= 0) positive += 2.0 * kPi;
  double to_through = std::fmod(through - a0, 2.0 * kPi);
  if (to_through < 0) to_through += 2.0 * kPi;
  return to_through <= positive ? positive : positive - 2.0 * kPi;
}

}  // namespace

std::vector<std::vector<glm::dvec2>> stroke_outline(const Polyline& line, const std::vector<double>& widths,
                                                    double tolerance_px) {
  // Points with their radii, repeated points dropped (they have no direction).
  std::vector<glm::dvec2> p;
  std::vector<double> r;
  for (std::size_t i = 0; i < line.points.size() && i < widths.size(); ++i) {
    const glm::dvec2 q(line.points[i]);
    if (!p.empty() && glm::length(q - p.back()) < 1e-9) {
      r.back() = std::max(r.back(), 0.5 * std::max(widths[i], 0.0));
      continue;
    }
    p.push_back(q);
    r.push_back(0.5 * std::max(widths[i], 0.0));
  }
  bool closed = line.closed;
  if (closed && p.size() > 1 && glm::length(p.front() - p.back()) < 1e-9) p.pop_back(), r.pop_back();
  std::vector<std::vector<glm::dvec2>> loops;
  const std::size_t n = p.size();
  if (n == 0) return loops;
  if (n == 1 || (closed && n < 3)) closed = false;
  if (n == 1) {
    loops.emplace_back();
    append_arc(loops.back(), p[0], r[0], 0.0, 2.0 * kPi, tolerance_px);
    return loops;
  }
  const std::size_t segments = closed ? n : n - 1;
  // Per segment: the outer tangents' unit normals (left and right of the direction).
  std::vector<glm::dvec2> left(segments), right(segments), dir(segments);
  for (std::size_t k = 0; k < segments; ++k) {
    const glm::dvec2 a = p[k], b = p[(k + 1) % n];
    const double len = glm::length(b - a);
    const glm::dvec2 d = (b - a) / len, normal(-d.y, d.x);
    const double s = std::clamp((r[k] - r[(k + 1) % n]) / len, -0.999, 0.999);  // a disc holding the next: nearly
    const double c = std::sqrt(1.0 - s * s);
    left[k] = d * s + normal * c;
    right[k] = d * s - normal * c;
    dir[k] = d;
  }
  // One side: segment k's tangent from p[k] to p[k+1], a round join about p[k+1] to the next.
  const auto side = [&](const std::vector<glm::dvec2>& m, std::vector<glm::dvec2>& out) {
    for (std::size_t k = 0; k < segments; ++k) {
      const std::size_t j = (k + 1) % n;
      if (k == 0 && !closed) out.push_back(p[0] + r[0] * m[0]);
      out.push_back(p[j] + r[j] * m[k]);
      if (closed || k + 1 < segments) {
        const glm::dvec2 next = m[(k + 1) % segments];
        append_arc(out, p[j], r[j], angle_of(m[k]), short_sweep(angle_of(m[k]), angle_of(next)), tolerance_px);
      }
    }
  };
  if (closed) {
    loops.emplace_back();
    side(left, loops.back());
    // The right side backward: the same tangents, reversed (a loop wound the other way).
    std::vector<glm::dvec2> r_side;
    side(right, r_side);
    std::reverse(r_side.begin(), r_side.end());
    loops.push_back(std::move(r_side));
    return loops;
  }
  std::vector<glm::dvec2> out;
  side(left, out);
  // End cap about the last point, from the left tangent round the front to the right one.
  const std::size_t last = n - 1, ls = segments - 1;
  append_arc(out, p[last], r[last], angle_of(left[ls]),
             sweep_through(angle_of(left[ls]), angle_of(right[ls]), angle_of(dir[ls])), tolerance_px);
  std::vector<glm::dvec2> back;
  side(right, back);
  std::reverse(back.begin(), back.end());
  out.insert(out.end(), back.begin() + 1, back.end());  // back[0] is the cap's last point
  // Start cap about the first point, from the right tangent round the back to the left one.
  append_arc(out, p[0], r[0], angle_of(right[0]), sweep_through(angle_of(right[0]), angle_of(left[0]), angle_of(-dir[0])),
             tolerance_px);
  if (!out.empty()) out.pop_back();  // the loop closes on its first point
  loops.push_back(std::move(out));
  return loops;
}

}  // namespace lw
