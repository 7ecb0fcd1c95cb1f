#include "lines/exact_hit.h"

#include <algorithm>
#include <bit>
#include <tuple>

namespace lw::detail {

namespace {

// The side of the line through p and q on which the ray (o, d) passes: det(p - o, q - o, d).
// The two ends are taken in one fixed order of their coordinates, so the two faces sharing an
// edge get exactly opposite values, rounding included: in double precision a ray passes
// through one of them, or along the edge, never through a crack or through both.
double edge_side(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& p, const glm::dvec3& q) {
  const bool swap = std::tie(q.x, q.y, q.z) < std::tie(p.x, p.y, p.z);
  const glm::dvec3& a = swap ? q : p;
  const glm::dvec3& b = swap ? p : q;
  const double side = glm::dot(d, glm::cross(a - o, b - o));
  return swap ? -side : side;
}

// Bit k set: the ray passes outside triangle f across its edge from corner k to corner k + 1.
// 0: it passes through f (edges included). 7: f is edge-on to the ray or degenerate.
unsigned outside_edges(const ViewSurface& surface, std::uint32_t f, const Ray& ray) {
  const glm::dvec3 v[3] = {surface.corner(f, 0), surface.corner(f, 1), surface.corner(f, 2)};
  const double facing = glm::dot(ray.direction, glm::cross(v[1] - v[0], v[2] - v[0]));
  if (!(facing != 0.0)) return 7;
  unsigned outside = 0;
  for (int k = 0; k < 3; ++k) {
    const double side = edge_side(ray.origin, ray.direction, v[k], v[(k + 1) % 3]);
    if ((facing > 0 ? -side : side) > 0) outside |= 1u << k;
  }
  return outside;
}

bool is_ignored_face(const ExactHitContext& c, std::uint32_t f) {
  if (std::binary_search(c.ignored.begin(), c.ignored.end(), f)) return true;
  const glm::uvec3 t = c.surface->triangle(f);
  return std::any_of(c.hubs.begin(), c.hubs.end(), [&](std::uint32_t v) { return t.x == v || t.y == v || t.z == v; });
}

}  // namespace

bool accept_exact_hit(const void* context, const Ray& ray, const RayHit& hit) {
  const ExactHitContext& c = *static_cast<const ExactHitContext*>(context);
  const ViewSurface& surface = *c.surface;
  const unsigned outside = outside_edges(surface, hit.triangle, ray);
  if (outside == 0 || std::popcount(outside) != 1) return true;
  const int k = std::countr_zero(outside);
  const std::uint32_t e = surface.face_edge(hit.triangle, k);
  // Past a border the hit stands too: another object's face may touch it there unwelded.
  if (e == kNoEdge || surface.faces_of(e).size() < 2) return true;
  const glm::dvec3 a = surface.corner(hit.triangle, k), b = surface.corner(hit.triangle, (k + 1) % 3);
  for (const std::uint32_t g : surface.faces_of(e)) {
    if (g == hit.triangle || is_ignored_face(c, g)) continue;
    const unsigned beyond = outside_edges(surface, g, ray);
    if (beyond == 0) return true;  // the ray meets g: a surface is there
    // Outside g only across the same edge (its two ends): the ray passes over a contour edge.
    bool same_edge = std::popcount(beyond) == 1;
    if (same_edge) {
      const int j = std::countr_zero(beyond);
      const glm::dvec3 p = surface.corner(g, j), q = surface.corner(g, (j + 1) % 3);
      same_edge = (p == a && q == b) || (p == b && q == a);
    }
    if (!same_edge) return true;
  }
  return false;
}

}  // namespace lw::detail
