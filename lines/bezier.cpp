#include "lines/bezier.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "geometry/error.h"
#include "geometry/math.h"

namespace lw {

namespace {

using glm::dvec2;

double bernstein0(double t) { return (1 - t) * (1 - t) * (1 - t); }
double bernstein1(double t) { return 3 * t * (1 - t) * (1 - t); }
double bernstein2(double t) { return 3 * t * t * (1 - t); }
double bernstein3(double t) { return t * t * t; }

dvec2 unit_or(dvec2 v, dvec2 fallback) {
  const double len = glm::length(v);
  return len > 1e-12 ? v / len : fallback;
}

dvec2 derivative1(const CubicBezier& c, double t) {
  const double s = 1 - t;
  return 3.0 * (s * s * (c.p1 - c.p0) + 2 * s * t * (c.p2 - c.p1) + t * t * (c.p3 - c.p2));
}

dvec2 derivative2(const CubicBezier& c, double t) {
  return 6.0 * ((1 - t) * (c.p2 - 2.0 * c.p1 + c.p0) + t * (c.p3 - 2.0 * c.p2 + c.p1));
}

// A run of points fitted as one piece: points[first..last] with unit end tangents, tangent1
// pointing into the run at `first`, tangent2 pointing back into it at `last` (Schneider's
// convention).
struct Run {
  std::size_t first, last;
  dvec2 tangent1, tangent2;
};

std::vector<double> chord_length_parameters(const std::vector<dvec2>& p, std::size_t first,
                                            std::size_t last) {
  std::vector<double> u(last - first + 1, 0.0);
  for (std::size_t i = first + 1; i <= last; ++i)
    u[i - first] = u[i - first - 1] + glm::length(p[i] - p[i - 1]);
  const double total = u.back();
  for (double& v : u) v = total > 0 ? v / total : 0.0;
  return u;
}

// Least-squares control lengths along fixed end tangents (Schneider's GenerateBezier), with
// the Wu/Barsky one-third heuristic when the system is singular or gives silly lengths.
CubicBezier generate_bezier(const std::vector<dvec2>& p, const Run& run,
                            const std::vector<double>& u) {
  const dvec2 a = p[run.first], b = p[run.last];
  double c00 = 0, c01 = 0, c11 = 0, x0 = 0, x1 = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double t = u[i];
    const dvec2 a1 = run.tangent1 * bernstein1(t);
    const dvec2 a2 = run.tangent2 * bernstein2(t);
    c00 += glm::dot(a1, a1);
    c01 += glm::dot(a1, a2);
    c11 += glm::dot(a2, a2);
    const dvec2 tmp = p[run.first + i] - (a * (bernstein0(t) + bernstein1(t)) +
                                          b * (bernstein2(t) + bernstein3(t)));
    x0 += glm::dot(a1, tmp);
    x1 += glm::dot(a2, tmp);
  }
  const double det = c00 * c11 - c01 * c01;
  double alpha1 = 0, alpha2 = 0;
  if (std::abs(det) > 1e-12 * std::max(1.0, c00 * c11)) {
    alpha1 = (x0 * c11 - x1 * c01) / det;
    alpha2 = (c00 * x1 - c01 * x0) / det;
  }
  const double seg = glm::length(b - a);
  const double eps = 1e-6 * seg;
  if (alpha1 < eps || alpha2 < eps || alpha1 > 2 * seg || alpha2 > 2 * seg)
    alpha1 = alpha2 = seg / 3.0;
  return {a, a + run.tangent1 * alpha1, b + run.tangent2 * alpha2, b};
}

// One Newton-Raphson step towards the parameter of the curve point nearest p.
double newton_step(const CubicBezier& c, dvec2 point, double t) {
  const dvec2 d = bezier_point(c, t) - point;
  const dvec2 q1 = derivative1(c, t), q2 = derivative2(c, t);
  const double numerator = glm::dot(d, q1);
  const double denominator = glm::dot(q1, q1) + glm::dot(d, q2);
  if (std::abs(denominator) < 1e-12) return t;
  return std::clamp(t - numerator / denominator, 0.0, 1.0);
}

// Largest squared distance of an input point from the curve at its parameter, and where.
std::pair<double, std::size_t> max_error(const std::vector<dvec2>& p, const Run& run,
                                         const CubicBezier& c, const std::vector<double>& u) {
  double worst = 0;
  std::size_t at = (run.first + run.last) / 2;
  for (std::size_t i = 1; i + 1 < u.size(); ++i) {
    const dvec2 d = bezier_point(c, u[i]) - p[run.first + i];
    const double e = glm::dot(d, d);
    if (e > worst) {
      worst = e;
      at = run.first + i;
    }
  }
  return {worst, at};
}

// Distance from q to the segment [a, b].
double segment_distance(dvec2 q, dvec2 a, dvec2 b) {
  const dvec2 d = b - a;
  const double len2 = glm::dot(d, d);
  const double t = len2 > 0 ? std::clamp(glm::dot(q - a, d) / len2, 0.0, 1.0) : 0.0;
  return glm::length(q - (a + t * d));
}

// Points of the curve this many times per input segment (and at least this many in all) are
// checked against the polyline: a cubic turns at most twice, so between samples this close it
// cannot stray far from the chord they span.
constexpr int kSamplesPerSegment = 4;
constexpr int kMinSamples = 16;
// Segments looked at on either side of the one a sample's parameter falls in.
constexpr std::size_t kSearchWindow = 8;

// The largest distance from the curve to the polyline points[run] (at sampled parameters), and
// the input point nearest to where it is. The point test of max_error bounds how far the input
// points lie from the curve; this bounds the other way: a curve that bulges between points, cuts
// a corner or loops where the polyline does not, is caught here.
std::pair<double, std::size_t> max_curve_distance(const std::vector<dvec2>& p, const Run& run,
                                                  const CubicBezier& c, const std::vector<double>& u) {
  const std::size_t segments = run.last - run.first;
  const int samples = std::max(kMinSamples, int(kSamplesPerSegment * segments));
  double worst = 0;
  std::size_t at = (run.first + run.last) / 2;
  std::size_t near = 0;  // the segment nearest the previous sample: the search walks along
  for (int k = 1; k < samples; ++k) {
    const double t = double(k) / samples;
    const dvec2 q = bezier_point(c, t);
    // Start from the segment whose parameters bracket t, then walk to the nearest one.
    while (near + 1 < segments && u[near + 1] < t) ++near;
    double best = segment_distance(q, p[run.first + near], p[run.first + near + 1]);
    std::size_t best_segment = near;
    // Only segments near it: a fit within tolerance stays close to its parameter's segment, and
    // one that strays far enough to reach others fails anyway (an overestimate only splits).
    const std::size_t from = near > kSearchWindow ? near - kSearchWindow : 0;
    const std::size_t to = std::min(segments, near + kSearchWindow + 1);
    for (std::size_t s = from; s < to; ++s) {
      if (s == near) continue;
      const double d = segment_distance(q, p[run.first + s], p[run.first + s + 1]);
      if (d < best) best = d, best_segment = s;
    }
    if (best > worst) {
      worst = best;
      at = run.first + best_segment + (glm::length(q - p[run.first + best_segment]) >
                                               glm::length(q - p[run.first + best_segment + 1]));
    }
  }
  return {worst, at};
}

// Fits points[run] and appends its curves to `out`, splitting until every input point lies
// within tolerance of the curve and the curve within tolerance of the polyline. An explicit
// stack keeps long runs from recursing deeply; left halves come first.
void fit_run(const std::vector<dvec2>& p, Run whole, double tolerance,
             std::vector<CubicBezier>& out) {
  const double tolerance2 = tolerance * tolerance;
  std::vector<Run> stack{whole};
  while (!stack.empty()) {
    const Run run = stack.back();
    stack.pop_back();
    const dvec2 a = p[run.first], b = p[run.last];
    if (run.last - run.first == 1) {
      // One segment: its end tangents keep neighbouring curves smooth, unless they would bow
      // the curve out of tolerance (a long segment at a kink); then it is the straight chord.
      const double third = glm::length(b - a) / 3.0;
      const CubicBezier bowed{a, a + run.tangent1 * third, b + run.tangent2 * third, b};
      const bool within = max_curve_distance(p, run, bowed, {0.0, 1.0}).first <= tolerance;
      out.push_back(within ? bowed : CubicBezier{a, a + (b - a) / 3.0, b - (b - a) / 3.0, b});
      continue;
    }
    std::vector<double> u = chord_length_parameters(p, run.first, run.last);
    CubicBezier curve = generate_bezier(p, run, u);
    auto [error, split] = max_error(p, run, curve, u);
    // Chord-length parameters overstate the error (it is measured at each point's parameter,
    // tangential slip included), so always refine them a few times before judging the fit.
    // Schneider only does so for near misses; the steps are cheap, and on a dense polyline
    // the first fit of a quarter circle misses by 0.5 px at chord-length parameters and by
    // 0.02 px after a few Newton-Raphson steps.
    for (int iteration = 0; iteration < 12 && error >= tolerance2; ++iteration) {
      for (std::size_t i = 1; i + 1 < u.size(); ++i)
        u[i] = newton_step(curve, p[run.first + i], u[i]);
      if (!std::is_sorted(u.begin(), u.end())) break;
      curve = generate_bezier(p, run, u);
      std::tie(error, split) = max_error(p, run, curve, u);
    }
    if (error < tolerance2) {
      const auto [distance, where] = max_curve_distance(p, run, curve, u);
      if (distance <= tolerance) {
        out.push_back(curve);
        continue;
      }
      error = distance * distance;
      split = where;
    }
    // Far off (over 4x tolerance), the worst point says little about where the shape changes:
    // a fit across a half circle is worst near its ends, and splitting there leaves a long
    // remainder that fails again. Halve by arc length then; close misses split at the worst.
    if (error >= 16 * tolerance2) {
      const auto half = std::lower_bound(u.begin(), u.end(), 0.5);
      split = run.first + std::size_t(half - u.begin());
    }
    split = std::clamp(split, run.first + 1, run.last - 1);
    const dvec2 centre = unit_or(p[split - 1] - p[split + 1], glm::dvec2(0.0));
    const dvec2 fallback = unit_or(p[split - 1] - p[split], {1.0, 0.0});
    const dvec2 tangent = glm::length(centre) > 0 ? centre : fallback;
    stack.push_back({split, run.last, -tangent, run.tangent2});
    stack.push_back({run.first, split, run.tangent1, tangent});
  }
}

std::vector<dvec2> without_repeats(const std::vector<dvec2>& points, bool closed) {
  std::vector<dvec2> out;
  out.reserve(points.size());
  for (const dvec2& q : points)
    if (out.empty() || glm::length(q - out.back()) > 1e-9) out.push_back(q);
  if (closed)
    while (out.size() > 1 && glm::length(out.back() - out.front()) <= 1e-9) out.pop_back();
  return out;
}

// Unit tangent at p[at] pointing towards p[next] (next = at +- 1): the derivative of the
// parabola through three points by chord length, which is second-order accurate where the
// plain first segment is off by half its turning angle (0.18 degrees on a 1000-gon, enough to
// cost 0.1 px on a quarter-circle curve). Falls back to the first segment at short runs.
dvec2 end_tangent(const std::vector<dvec2>& p, std::size_t at, std::size_t next, std::size_t far) {
  const dvec2 chord = unit_or(p[next] - p[at], {1, 0});
  if (far == next) return chord;
  const double h1 = glm::length(p[next] - p[at]), h2 = glm::length(p[far] - p[next]);
  if (h1 <= 0 || h2 <= 0) return chord;
  const dvec2 d = -(2 * h1 + h2) / (h1 * (h1 + h2)) * p[at] + (h1 + h2) / (h1 * h2) * p[next] -
                  h1 / (h2 * (h1 + h2)) * p[far];
  const dvec2 t = unit_or(d, chord);
  return glm::dot(t, chord) > 0.9 ? t : chord;  // a kink right at the end: trust the segment
}

bool is_corner(dvec2 before, dvec2 at, dvec2 after, double cos_limit) {
  const dvec2 d0 = unit_or(at - before, {1, 0}), d1 = unit_or(after - at, {1, 0});
  return glm::dot(d0, d1) < cos_limit;
}

}  // namespace

glm::dvec2 bezier_point(const CubicBezier& c, double t) {
  return c.p0 * bernstein0(t) + c.p1 * bernstein1(t) + c.p2 * bernstein2(t) +
         c.p3 * bernstein3(t);
}

std::vector<CubicBezier> fit_bezier(const std::vector<glm::dvec2>& input, bool closed,
                                    const BezierFitOptions& options) {
  LW_CHECK(options.tolerance > 0);
  std::vector<dvec2> p = without_repeats(input, closed);
  std::vector<CubicBezier> out;
  if (p.size() < 2) {
    if (!input.empty()) out.push_back({input[0], input[0], input[0], input[0]});
    return out;
  }
  if (closed && p.size() < 3) closed = false;
  const double cos_limit = std::cos(radians(options.corner_angle_degrees));
  const std::size_t n = p.size();

  std::vector<std::size_t> corners;
  for (std::size_t i = 0; i < n; ++i) {
    const bool interior = closed || (i > 0 && i + 1 < n);
    if (interior && is_corner(p[(i + n - 1) % n], p[i], p[(i + 1) % n], cos_limit))
      corners.push_back(i);
  }

  // A closed loop is opened at a corner (or at point 0 when smooth) and the start repeated at
  // the end; smooth loops get one tangent across the join so the seam does not show.
  std::vector<bool> corner_flag(n, false);
  for (std::size_t c : corners) corner_flag[c] = true;
  if (closed) {
    const std::size_t start = corners.empty() ? 0 : corners.front();
    std::rotate(p.begin(), p.begin() + std::ptrdiff_t(start), p.end());
    std::rotate(corner_flag.begin(), corner_flag.begin() + std::ptrdiff_t(start), corner_flag.end());
    p.push_back(p.front());
    corner_flag.push_back(corner_flag.front());
  }
  const std::size_t m = p.size();
  const bool smooth_loop = closed && corners.empty();
  const dvec2 loop_tangent = unit_or(p[1] - p[m - 2], {1, 0});

  std::size_t first = 0;
  for (std::size_t i = 1; i < m; ++i) {
    if (!(corner_flag[i] || i == m - 1)) continue;
    const std::size_t last_of_three = i - first >= 2 ? i - 2 : i - 1;
    Run run{first, i, end_tangent(p, first, first + 1, i - first >= 2 ? first + 2 : first + 1),
            end_tangent(p, i, i - 1, last_of_three)};
    if (smooth_loop) {
      run.tangent1 = loop_tangent;
      run.tangent2 = -loop_tangent;
    }
    fit_run(p, run, options.tolerance, out);
    first = i;
  }
  return out;
}

std::vector<CubicBezier> fit_bezier(const Polyline& line, const BezierFitOptions& options) {
  std::vector<dvec2> points;
  points.reserve(line.points.size());
  for (const glm::dvec3& q : line.points) points.emplace_back(q.x, q.y);
  return fit_bezier(points, line.closed, options);
}

std::vector<glm::dvec2> bezier_controls(const std::vector<CubicBezier>& curves) {
  std::vector<dvec2> out;
  if (curves.empty()) return out;
  out.reserve(3 * curves.size() + 1);
  out.push_back(curves.front().p0);
  for (const CubicBezier& c : curves) {
    out.push_back(c.p1);
    out.push_back(c.p2);
    out.push_back(c.p3);
  }
  return out;
}

std::vector<std::vector<glm::dvec2>> fit_stroke_curves(const std::vector<Stroke>& strokes,
                                                       const BezierFitOptions& options) {
  std::vector<std::vector<dvec2>> out(strokes.size());
  for (std::size_t i = 0; i < strokes.size(); ++i)
    if (strokes[i].line.points.size() >= 2)
      out[i] = bezier_controls(fit_bezier(strokes[i].line, options));
  return out;
}

namespace {

void flatten_one(const CubicBezier& c, double max_error, int depth, std::vector<dvec2>& out) {
  // Flat enough when both controls lie within max_error of the chord (the curve lies in the
  // hull of its control points, so it is then within max_error of the chord too).
  const dvec2 chord = c.p3 - c.p0;
  const double len = glm::length(chord);
  auto distance = [&](dvec2 q) {
    if (len < 1e-12) return glm::length(q - c.p0);
    return std::abs(chord.x * (q.y - c.p0.y) - chord.y * (q.x - c.p0.x)) / len;
  };
  if (depth >= 18 || std::max(distance(c.p1), distance(c.p2)) <= max_error) {
    out.push_back(c.p3);
    return;
  }
  // de Casteljau halves.
  const dvec2 a = 0.5 * (c.p0 + c.p1), b = 0.5 * (c.p1 + c.p2), d = 0.5 * (c.p2 + c.p3);
  const dvec2 ab = 0.5 * (a + b), bd = 0.5 * (b + d), mid = 0.5 * (ab + bd);
  flatten_one({c.p0, a, ab, mid}, max_error, depth + 1, out);
  flatten_one({mid, bd, d, c.p3}, max_error, depth + 1, out);
}

}  // namespace

std::vector<glm::dvec2> flatten_bezier(const std::vector<CubicBezier>& curves, double max_error) {
  LW_CHECK(max_error > 0);
  std::vector<dvec2> out;
  if (curves.empty()) return out;
  out.push_back(curves.front().p0);
  for (const CubicBezier& c : curves) flatten_one(c, max_error, 0, out);
  return out;
}

}  // namespace lw
