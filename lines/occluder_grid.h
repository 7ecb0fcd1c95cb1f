#pragma once
// Internals of lines/visibility.cpp (not a public contract): the viewing volume features are
// clipped to, and the occluders (contours, borders) in a uniform image grid with a quadtree in
// crowded cells, where visibility looks for the image-space crossings that split features.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/camera.h"
#include "geometry/error.h"
#include "geometry/polyline.h"

namespace lw::detail {

inline constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

inline glm::dvec2 xy(const ImagePoint& p) { return {p.x, p.y}; }
inline glm::dvec3 point_at(const FeatureEdge& f, double t) { return f.a + t * (f.b - f.a); }

// A plane as a linear function of world position; the kept side is value >= 0.
struct HalfSpace {
  glm::dvec3 n{0.0};
  double c = 0;
  double value(const glm::dvec3& p) const { return glm::dot(n, p) + c; }
};

// The viewing volume: near, far and the planes through the four image sides.
using Frustum = std::array<HalfSpace, 6>;

double effective_near(const Camera& camera);
Frustum make_frustum(const Camera& camera);
// The part [lo, hi] of a + t (b - a), t in [0, 1], inside all planes; false when none is.
bool clip_segment(const Frustum& planes, const glm::dvec3& a, const glm::dvec3& b, double& lo, double& hi);

// An occluder as seen: its image segment with depths, and its 3D ends.
struct Segment2 {
  glm::dvec2 p, q;
  double depth_p = 0, depth_q = 0;
  glm::dvec3 a, b;  // the occluder's own 3D end points, to recognise a feature that is itself
};

// A square of a crowded grid cell's quadtree (see build_crowded_cell).
struct QuadNode {
  glm::dvec2 lo{0.0};
  double size = 0;
  std::uint32_t child = kNone;       // first of four consecutive children; kNone: a leaf
  std::uint32_t begin = 0, end = 0;  // a leaf's occluders in Grid::quad_items
  bool saturated = false;            // crowded and sub-pixel: pairs are not tested inside
  int shared_ends = 0;               // 3D end points every occluder in the square has
  std::array<glm::dvec3, 2> shared_end{};
  bool is_leaf() const { return child == kNone; }
};

// A grid cell with more occluders than this is subdivided (ordinary meshes stay below it: the
// cell size follows the mean occluder length, so a cell holds a handful).
constexpr std::uint32_t kCrowdedCell = 256;
// Crowded squares are not subdivided below this side (pixels); the pairs inside such a square
// are not tested (see visibility.h).
constexpr double kSaturatedCellPx = 0.25;

// The part [s_lo, s_hi] of p + s (q - p), s in [0, 1], inside the square grown by pad on every
// side (Liang-Barsky); false when the segment misses it.
// Inline: the quadtree walk of every feature calls it per square.
inline bool clip_to_square(const glm::dvec2& p, const glm::dvec2& q, const glm::dvec2& lo, double size, double pad,
                    double& s_lo, double& s_hi) {
  s_lo = 0, s_hi = 1;
  const glm::dvec2 d = q - p;
  for (int axis = 0; axis < 2; ++axis) {
    const double a = lo[axis] - pad, b = lo[axis] + size + pad;
    if (d[axis] == 0.0) {
      if (p[axis] < a || p[axis] > b) return false;
      continue;
    }
    double t0 = (a - p[axis]) / d[axis], t1 = (b - p[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    s_lo = std::max(s_lo, t0);
    s_hi = std::min(s_hi, t1);
    if (s_lo > s_hi) return false;
  }
  return true;
}

struct Grid {
  double cell = 1;
  int nx = 1, ny = 1;
  std::vector<std::uint32_t> offsets;  // CSR, nx * ny + 1
  std::vector<std::uint32_t> items;
  // Cells with more than kCrowdedCell occluders, sorted, and the root of each one's quadtree.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> crowded;
  std::vector<QuadNode> quad_nodes;
  std::vector<std::uint32_t> quad_items;

  double pad() const { return 1e-7 * cell; }
  std::uint32_t count(std::size_t c) const { return offsets[c + 1] - offsets[c]; }
  std::uint32_t crowded_root(std::size_t c) const {
    const auto it = std::lower_bound(crowded.begin(), crowded.end(), std::make_pair(std::uint32_t(c), std::uint32_t(0)));
    LW_CHECK(it != crowded.end() && it->first == c);
    return it->second;
  }

  int clamp_x(double x) const { return std::clamp(int(std::floor(x / cell)), 0, nx - 1); }
  int clamp_y(double y) const { return std::clamp(int(std::floor(y / cell)), 0, ny - 1); }

  // Calls fn(cell index) for every cell the segment touches (a supercover, column by column,
  // padded a little so a crossing on a cell boundary is seen from both sides).
  template <typename Fn>
  void for_each_cell(const glm::dvec2& p, const glm::dvec2& q, Fn&& fn) const {
    const double pad = this->pad();
    const double x0 = std::min(p.x, q.x), x1 = std::max(p.x, q.x);
    const int cx0 = clamp_x(x0 - pad), cx1 = clamp_x(x1 + pad);
    const double dx = q.x - p.x;
    for (int cx = cx0; cx <= cx1; ++cx) {
      double ylo, yhi;
      if (cx0 == cx1 || dx == 0.0) {
        ylo = std::min(p.y, q.y), yhi = std::max(p.y, q.y);
      } else {
        const double xl = std::max(x0, cx * cell), xr = std::min(x1, (cx + 1) * cell);
        const double yl = p.y + (xl - p.x) * (q.y - p.y) / dx, yr = p.y + (xr - p.x) * (q.y - p.y) / dx;
        ylo = std::min(yl, yr), yhi = std::max(yl, yr);
      }
      const int cy0 = clamp_y(ylo - pad), cy1 = clamp_y(yhi + pad);
      for (int cy = cy0; cy <= cy1; ++cy) fn(std::size_t(cy) * std::size_t(nx) + std::size_t(cx));
    }
  }
};

// The grid over the image for these occluders, crowded cells subdivided (see build_crowded_cell).
Grid build_grid(const Camera& camera, std::span<const Segment2> segments);

// The occluders' parts inside the viewing volume, projected.
std::vector<Segment2> occluders_in_view(const Projector& projector, const Frustum& frustum,
                                        std::span<const FeatureEdge> occluders);

}  // namespace lw::detail
