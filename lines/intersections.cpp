// Intersection lines: where surfaces of the mesh pass through each other.
// Broad phase: CGAL's box_self_intersection_d over the triangles' bounding boxes (works on any
// triangle soup, so non-manifold and open meshes are fine). Narrow phase: exact predicates
// (Epick) reject most candidate pairs; the survivors are intersected with exact constructions
// (Epeck), and endpoints are rounded from the exact values, so the same geometric point found
// through two triangle pairs rounds to the same double and the curves chain exactly.
#ifndef CGAL_LINKED_WITH_TBB
#define CGAL_LINKED_WITH_TBB 1  // TBB is linked (through lw_geometry): enables Parallel_tag
#endif

#include <algorithm>
#include <array>
#include <optional>
#include <tuple>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "geometry/error.h"
#include "lines/extract.h"

namespace lw {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

// A triangle's bounding box in the mesh's own float coordinates (exact, no rounding).
struct TriangleBox {
  using NT = float;
  using ID = std::uint32_t;
  std::array<float, 3> lo{}, hi{};
  std::uint32_t face = 0;

  static int dimension() { return 3; }
  float min_coord(int d) const { return lo[std::size_t(d)]; }
  float max_coord(int d) const { return hi[std::size_t(d)]; }
  ID id() const { return face; }
};

template <class K>
typename K::Point_3 point(const Mesh& mesh, std::uint32_t v) {
  const glm::vec3& p = mesh.positions[v];
  return {double(p.x), double(p.y), double(p.z)};
}

template <class K>
typename K::Triangle_3 triangle(const Mesh& mesh, std::uint32_t f) {
  const glm::uvec3& t = mesh.triangles[f];
  return {point<K>(mesh, t[0]), point<K>(mesh, t[1]), point<K>(mesh, t[2])};
}

bool is_degenerate(const Mesh& mesh, std::uint32_t f) {
  const glm::uvec3& t = mesh.triangles[f];
  if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return true;
  return CGAL::collinear(point<Epick>(mesh, t[0]), point<Epick>(mesh, t[1]),
                         point<Epick>(mesh, t[2]));
}

std::vector<TriangleBox> triangle_boxes(const Mesh& mesh) {
  const std::size_t face_count = mesh.triangle_count();
  std::vector<std::uint8_t> keep(face_count, 0);
  tbb::parallel_for(std::size_t(0), face_count,
                    [&](std::size_t f) { keep[f] = !is_degenerate(mesh, std::uint32_t(f)); });
  std::vector<TriangleBox> boxes;
  boxes.reserve(face_count);
  for (std::uint32_t f = 0; f < face_count; ++f) {
    if (!keep[f]) continue;
    TriangleBox box;
    box.face = f;
    const glm::vec3 p0 = mesh.positions[mesh.triangles[f][0]];
    const glm::vec3 p1 = mesh.positions[mesh.triangles[f][1]];
    const glm::vec3 p2 = mesh.positions[mesh.triangles[f][2]];
    for (int d = 0; d < 3; ++d) {
      box.lo[std::size_t(d)] = std::min({p0[d], p1[d], p2[d]});
      box.hi[std::size_t(d)] = std::max({p0[d], p1[d], p2[d]});
    }
    boxes.push_back(box);
  }
  return boxes;
}

// Do segment pq and the triangle meet? Cheap plane-side rejection first (most neighbours on a
// smooth surface fail it), then CGAL's exact test.
bool segment_meets_triangle(const Epick::Point_3& p, const Epick::Point_3& q,
                            const Epick::Triangle_3& t) {
  const CGAL::Orientation op = CGAL::orientation(t[0], t[1], t[2], p);
  const CGAL::Orientation oq = CGAL::orientation(t[0], t[1], t[2], q);
  if (op == oq && op != CGAL::COPLANAR) return false;
  return CGAL::do_intersect(Epick::Segment_3(p, q), t);
}

// Could faces f and g cross along a segment (not just touch at shared vertices)?
//   3 or 2 shared vertices: no (duplicates, or planes that meet only along the shared edge).
//   1 shared vertex a: the planes meet in a line through a, and the faces overlap along it
//     exactly when the edge opposite a in one face meets the other face.
//   0 shared: exact triangle-triangle test.
bool may_cross(const Mesh& mesh, std::uint32_t f, std::uint32_t g) {
  const glm::uvec3& tf = mesh.triangles[f];
  const glm::uvec3& tg = mesh.triangles[g];
  int shared = 0, shared_f = 0, shared_g = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (tf[i] == tg[j]) {
        ++shared;
        shared_f = i;
        shared_g = j;
      }
  if (shared >= 2) return false;
  const Epick::Triangle_3 a = triangle<Epick>(mesh, f);
  const Epick::Triangle_3 b = triangle<Epick>(mesh, g);
  if (shared == 0) return CGAL::do_intersect(a, b);
  return segment_meets_triangle(a[shared_f + 1], a[shared_f + 2], b) ||
         segment_meets_triangle(b[shared_g + 1], b[shared_g + 2], a);
}

glm::dvec3 rounded(const Epeck::Point_3& p) {
  const auto exact = CGAL::exact(p);  // rounding the exact value makes the result path-free
  return {CGAL::to_double(exact.x()), CGAL::to_double(exact.y()), CGAL::to_double(exact.z())};
}

bool lex_less(const glm::dvec3& p, const glm::dvec3& q) {
  return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z);
}

// The segment where faces f < g cross, endpoints in lexicographic order; none when they only
// touch at a point or overlap in their common plane (coplanar overlap draws no curve).
std::optional<FeatureEdge> crossing_segment(const Mesh& mesh, std::uint32_t f, std::uint32_t g) {
  const auto result = CGAL::intersection(triangle<Epeck>(mesh, f), triangle<Epeck>(mesh, g));
  if (!result) return std::nullopt;
  const Epeck::Segment_3* s = boost::get<Epeck::Segment_3>(&*result);
  if (!s) return std::nullopt;
  FeatureEdge fe;
  fe.a = rounded(s->source());
  fe.b = rounded(s->target());
  if (fe.a == fe.b) return std::nullopt;
  if (lex_less(fe.b, fe.a)) std::swap(fe.a, fe.b);
  fe.type = LineType::intersection;
  fe.edge = kNoEdge;
  fe.faces = {f, g};
  return fe;
}

using FacePair = std::pair<std::uint32_t, std::uint32_t>;

std::vector<FacePair> crossing_candidates(const Mesh& mesh) {
  std::vector<TriangleBox> boxes = triangle_boxes(mesh);
  tbb::enumerable_thread_specific<std::vector<FacePair>> found;
  const auto report = [&](const TriangleBox& p, const TriangleBox& q) {
    const std::uint32_t f = std::min(p.face, q.face), g = std::max(p.face, q.face);
    if (may_cross(mesh, f, g)) found.local().emplace_back(f, g);
  };
  // Closed boxes: touching boxes count, so exactly touching triangles are still tested.
  CGAL::box_self_intersection_d<CGAL::Parallel_tag>(
      boxes.begin(), boxes.end(), report, CGAL::Box_intersection_d::Box_traits_d<TriangleBox>(),
      std::ptrdiff_t(10), CGAL::Box_intersection_d::CLOSED);
  std::vector<FacePair> pairs;
  for (const auto& local : found) pairs.insert(pairs.end(), local.begin(), local.end());
  std::sort(pairs.begin(), pairs.end());  // thread order is arbitrary; face order is not
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

bool canonical_less(const FeatureEdge& p, const FeatureEdge& q) {
  if (p.a != q.a) return lex_less(p.a, q.a);
  if (p.b != q.b) return lex_less(p.b, q.b);
  return p.faces < q.faces;
}

}  // namespace

std::vector<FeatureEdge> find_intersection_lines(const Mesh& mesh, const Topology& topology) {
  LW_CHECK(topology.face_normals.size() == mesh.triangle_count());
  const std::vector<FacePair> pairs = crossing_candidates(mesh);
  std::vector<std::optional<FeatureEdge>> segments(pairs.size());
  tbb::parallel_for(std::size_t(0), pairs.size(), [&](std::size_t i) {
    segments[i] = crossing_segment(mesh, pairs[i].first, pairs[i].second);
  });
  std::vector<FeatureEdge> out;
  for (const auto& s : segments)
    if (s) out.push_back(*s);
  std::sort(out.begin(), out.end(), canonical_less);
  // A crossing that runs along a mesh edge is found from both faces of that edge: keep one.
  out.erase(std::unique(out.begin(), out.end(),
                        [](const FeatureEdge& p, const FeatureEdge& q) { return p.a == q.a && p.b == q.b; }),
            out.end());
  return out;
}

}  // namespace lw
