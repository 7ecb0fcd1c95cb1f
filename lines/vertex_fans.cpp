// Which vertices have a "simple fan": seen along some direction, the faces around the vertex
// wind around it once without overlapping. Two faces that share only such a vertex cannot
// cross (a common point other than the vertex would project into both, and their projections
// meet only at the vertex), so the intersection search skips those pairs: on a clean mesh they
// are nearly all of its candidate pairs.
#include <algorithm>

#include <tbb/parallel_for.h>

#include "lines/extract_detail.h"

namespace lw::detail {
namespace {

// Relative margin far above the rounding error of the few products below (about 1e-15).
constexpr double kTolerance = 1e-12;

double squared(const glm::dvec3& v) { return glm::dot(v, v); }

// One face at the vertex: the sector from ray b to ray c (the face's other corners in winding
// order, relative to the vertex).
struct Sector {
  std::uint32_t b_vertex = 0, c_vertex = 0;
  glm::dvec3 b{0.0}, c{0.0};
};

struct FanTest {
  glm::dvec3 m{0.0};
  double m2 = 0.0;

  // Certainly q anticlockwise (sign 1) / clockwise (sign -1) of p about m.
  bool turns(const glm::dvec3& p, const glm::dvec3& q, double sign) const {
    const double v = sign * glm::dot(m, glm::cross(p, q));
    return v > 0 && v * v > kTolerance * kTolerance * m2 * squared(p) * squared(q);
  }
  // Ray r certainly outside the closed sector (which is narrower than half a turn).
  bool outside(const Sector& s, const glm::dvec3& r) const {
    return turns(s.b, r, -1) || turns(r, s.c, -1);
  }
};

// Up to this many faces around a vertex, chains_once_small's direct search is cheaper than
// sorting (no allocation); ordinary vertices have about six.
constexpr std::size_t kSmallFan = 32;

// The chaining and winding test of simple_fan by direct search, O(k^2) for k sectors.
bool chains_once_small(std::vector<Sector>& sectors, const FanTest& test) {
  const std::size_t k = sectors.size();
  // Start at the sector no other ends at (an open fan), or anywhere on a closed one.
  std::size_t start = 0;
  int open_starts = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const bool someone_ends_here = std::any_of(sectors.begin(), sectors.end(), [&](const Sector& s) {
      return s.c_vertex == sectors[i].b_vertex;
    });
    if (!someone_ends_here) {
      start = i;
      ++open_starts;
    }
  }
  if (open_starts > 1) return false;
  const bool closed = open_starts == 0;
  std::swap(sectors[0], sectors[start]);
  for (std::size_t i = 1; i < k; ++i) {
    const auto next = std::find_if(sectors.begin() + std::ptrdiff_t(i), sectors.end(),
                                   [&](const Sector& s) { return s.b_vertex == sectors[i - 1].c_vertex; });
    if (next == sectors.end()) return false;  // not one chain (non-manifold or inconsistent)
    std::swap(sectors[i], *next);
  }
  if (closed && sectors[k - 1].c_vertex != sectors[0].b_vertex) return false;
  // Winding once: no later sector reaches back over the first ray (a closed fan's last sector
  // ends exactly on it, which is the one allowed touch).
  const glm::dvec3 r = sectors[0].b;
  const std::size_t checked = closed ? k - 1 : k;
  for (std::size_t i = 1; i < checked; ++i)
    if (!test.outside(sectors[i], r)) return false;
  return true;
}

bool simple_fan(std::vector<Sector>& sectors) {
  const std::size_t k = sectors.size();
  if (k < 2) return true;  // no pair shares only this vertex
  FanTest test;
  for (const Sector& s : sectors) test.m += glm::cross(s.b, s.c);
  test.m2 = squared(test.m);
  for (const Sector& s : sectors)
    if (!test.turns(s.b, s.c, 1)) return false;
  if (k <= kSmallFan) return chains_once_small(sectors, test);
  // Chain the sectors: each starts where another ends (same vertex). In one chain no two
  // sectors start (or end) at the same vertex; sorting by start vertex then finds each next
  // sector by binary search, so a vertex with a huge fan costs O(k log k), not O(k^2).
  std::sort(sectors.begin(), sectors.end(),
            [](const Sector& x, const Sector& y) { return x.b_vertex < y.b_vertex; });
  std::vector<std::uint32_t> ends(k);
  for (std::size_t i = 0; i < k; ++i) ends[i] = sectors[i].c_vertex;
  std::sort(ends.begin(), ends.end());
  for (std::size_t i = 1; i < k; ++i)
    if (sectors[i].b_vertex == sectors[i - 1].b_vertex || ends[i] == ends[i - 1]) return false;
  // Start at the sector no other ends at (an open fan), or anywhere on a closed one.
  std::size_t start = 0;
  int open_starts = 0;
  for (std::size_t i = 0; i < k; ++i)
    if (!std::binary_search(ends.begin(), ends.end(), sectors[i].b_vertex)) {
      start = i;
      ++open_starts;
    }
  if (open_starts > 1) return false;
  const bool closed = open_starts == 0;
  std::vector<std::size_t> order{start};
  order.reserve(k);
  for (std::size_t i = 1; i < k; ++i) {
    const std::uint32_t want = sectors[order.back()].c_vertex;
    const auto next = std::lower_bound(sectors.begin(), sectors.end(), want,
                                       [](const Sector& s, std::uint32_t v) { return s.b_vertex < v; });
    // Not one chain (non-manifold or inconsistent); starts and ends are unique, so the only
    // sector the chain can come back to early is its first.
    if (next == sectors.end() || next->b_vertex != want || std::size_t(next - sectors.begin()) == start) return false;
    order.push_back(std::size_t(next - sectors.begin()));
  }
  if (closed && sectors[order.back()].c_vertex != sectors[start].b_vertex) return false;
  // Winding once: no later sector reaches back over the first ray (a closed fan's last sector
  // ends exactly on it, which is the one allowed touch).
  const glm::dvec3 r = sectors[start].b;
  const std::size_t checked = closed ? k - 1 : k;
  for (std::size_t i = 1; i < checked; ++i)
    if (!test.outside(sectors[order[i]], r)) return false;
  return true;
}

}  // namespace

std::vector<std::uint8_t> simple_fan_vertices(const Mesh& mesh, std::span<const std::uint32_t> faces) {
  const std::size_t vertex_count = mesh.vertex_count();
  // Faces around each vertex (CSR).
  std::vector<std::uint32_t> offsets(vertex_count + 1, 0);
  for (const std::uint32_t f : faces)
    for (int k = 0; k < 3; ++k) ++offsets[mesh.triangles[f][k] + 1];
  for (std::size_t v = 0; v < vertex_count; ++v) offsets[v + 1] += offsets[v];
  std::vector<std::uint32_t> around(offsets.back());
  std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (const std::uint32_t f : faces)
    for (int k = 0; k < 3; ++k) around[fill[mesh.triangles[f][k]]++] = f;

  std::vector<std::uint8_t> simple(vertex_count, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertex_count, 1024),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::vector<Sector> sectors;
                      for (std::size_t v = range.begin(); v != range.end(); ++v) {
                        sectors.clear();
                        const glm::dvec3 apex = mesh.position(std::uint32_t(v));
                        for (std::uint32_t i = offsets[v]; i < offsets[v + 1]; ++i) {
                          const glm::uvec3& t = mesh.triangles[around[i]];
                          const int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
                          Sector s;
                          s.b_vertex = t[(k + 1) % 3];
                          s.c_vertex = t[(k + 2) % 3];
                          s.b = mesh.position(s.b_vertex) - apex;
                          s.c = mesh.position(s.c_vertex) - apex;
                          sectors.push_back(s);
                        }
                        simple[v] = simple_fan(sectors);
                      }
                    });
  return simple;
}

}  // namespace lw::detail
