#include "analytic_torus.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "stroke_fixtures.h"

namespace lw::testing {
namespace {

// Negative inside the torus.
double torus_field(const Torus& t, const glm::dvec3& p) {
  const double ring = std::hypot(p.x, p.z) - t.R;
  return ring * ring + p.y * p.y - t.r * t.r;
}

// Whether the open segment from surface point p to the eye passes inside the torus. Near p
// the segment runs along the tangent plane, where the field is of order s^2: steps start past
// a small fraction of the tube radius, inside which a visible contour point's own surface
// cannot rise in front of it.
bool hidden_from(const Torus& t, const glm::dvec3& p, const glm::dvec3& eye) {
  const glm::dvec3 d = eye - p;
  const double length = glm::length(d);
  const int steps = 4000;
  const double start = 1e-4 * t.r / length;
  for (int i = 0; i <= steps; ++i) {
    const double s = start + (1.0 - start) * double(i) / steps;
    if (torus_field(t, p + s * d) < 0.0) return true;
  }
  return false;
}

}  // namespace

std::vector<std::vector<ContourSample>> torus_contour(const Torus& torus, const Camera& camera, int samples) {
  const glm::dvec3 eye = camera_eye(camera);
  std::vector<std::vector<ContourSample>> loops(2);
  for (int i = 0; i < samples; ++i) {
    const double u = 2.0 * std::numbers::pi * i / samples;
    const double a = torus.R - (eye.x * std::cos(u) + eye.z * std::sin(u));
    const double b = -eye.y;
    const double h = std::hypot(a, b);
    if (!(h > torus.r)) return {};  // the loops would join: not a view these helpers handle
    const double phi = std::atan2(b, a), spread = std::acos(-torus.r / h);
    for (int branch = 0; branch < 2; ++branch) {
      const double v = phi + (branch == 0 ? spread : -spread);
      const glm::dvec3 n(std::cos(v) * std::cos(u), std::sin(v), std::cos(v) * std::sin(u));
      const glm::dvec3 p = torus.R * glm::dvec3(std::cos(u), 0.0, std::sin(u)) + torus.r * n;
      const ImagePoint q = project(camera, p);
      loops[std::size_t(branch)].push_back({p, {q.x, q.y}, !hidden_from(torus, p, eye)});
    }
  }
  return loops;
}

ContourLengths contour_lengths(const std::vector<std::vector<ContourSample>>& loops) {
  ContourLengths out;
  for (const auto& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const ContourSample& a = loop[i];
      const ContourSample& b = loop[(i + 1) % loop.size()];
      const double len = glm::length(b.image - a.image);
      out.visible_px += len * 0.5 * (double(a.visible) + double(b.visible));
      out.hidden_px += len * 0.5 * (double(!a.visible) + double(!b.visible));
    }
  return out;
}

double distance_to_loops(glm::dvec2 q, const std::vector<std::vector<ContourSample>>& loops) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i)
      best = std::min(best, segment_distance(q, loop[i].image, loop[(i + 1) % loop.size()].image));
  return best;
}

}  // namespace lw::testing
