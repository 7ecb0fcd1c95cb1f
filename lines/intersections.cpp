// Intersection lines: where surfaces of the mesh pass through each other.
// Broad phase: a BVH over the triangles' bounding boxes collided with itself
// (triangle_bvh.cpp); it works on any triangle soup, so non-manifold and open meshes are fine.
// Narrow phase: exact predicates (Epick) reject most candidate pairs, above all the mesh
// neighbours that only share a vertex; the survivors are intersected with exact constructions
// (Epeck), and endpoints are rounded from the exact values, so the same geometric point found
// through two triangle pairs rounds to the same double and the curves chain exactly.
// The broad phase has a work budget (intersections.h): a valid mesh can still hold
// quadratically many overlapping boxes (a hundred thousand long slivers crossing each other),
// and the search must end; when it stops early it says so.
#include <algorithm>
#include <array>
#include <optional>
#include <tuple>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "geometry/error.h"
#include "lines/extract.h"
#include "lines/extract_detail.h"
#include "lines/intersections.h"
#include "lines/triangle_bvh.h"

namespace lw {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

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

// The faces that span a plane; degenerate ones (two equal or three collinear corners) cannot
// cross anything along a curve and would trip CGAL's preconditions.
std::vector<std::uint32_t> proper_faces(const Mesh& mesh) {
  const std::size_t face_count = mesh.triangle_count();
  // Stacked copies of a triangle cannot cross anything their first copy does not, and a stack
  // of them would make the broad phase quadratic.
  const std::vector<std::uint8_t> duplicate = duplicate_triangles(mesh);
  std::vector<std::uint8_t> keep(face_count, 0);
  tbb::parallel_for(std::size_t(0), face_count,
                    [&](std::size_t f) { keep[f] = !duplicate[f] && !is_degenerate(mesh, std::uint32_t(f)); });
  std::vector<std::uint32_t> faces;
  faces.reserve(face_count);
  for (std::uint32_t f = 0; f < face_count; ++f)
    if (keep[f]) faces.push_back(f);
  return faces;
}

// ---------------------------------------------------------------------------------------------
// Floating-point filters. Each answers "certainly no crossing" only with a margin far above the
// rounding error of its few products (relative 1e-12 against about 1e-15), else defers to the
// exact CGAL tests. They matter on flat regions, where CGAL's own filters cannot certify the
// zero orientations of coplanar neighbours and fall back to slow exact arithmetic.

constexpr double kFilterTolerance = 1e-12;

struct Corners {
  std::array<glm::dvec3, 3> p;
};

Corners corners_of(const Mesh& mesh, std::uint32_t f) {
  return {{mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)}};
}

double squared(const glm::dvec3& v) { return glm::dot(v, v); }

// Is |value| certainly above tolerance * sqrt(scale2)? Squares avoid square roots in the hot path.
bool beyond(double value, double scale2) {
  return value * value > kFilterTolerance * kFilterTolerance * scale2;
}

// Are all of u's corners strictly on one side of t's plane?
bool strictly_one_side(const Corners& t, const Corners& u) {
  const glm::dvec3 e1 = t.p[1] - t.p[0], e2 = t.p[2] - t.p[0];
  const glm::dvec3 n = glm::cross(e1, e2);
  const double scale2 = squared(e1) * squared(e2);
  int above = 0, below = 0;
  for (const glm::dvec3& q : u.p) {
    const glm::dvec3 d = q - t.p[0];
    const double side = glm::dot(n, d);
    if (!beyond(side, scale2 * squared(d))) return false;
    (side > 0 ? above : below) += 1;
  }
  return above == 3 || below == 3;
}

// Separating-axis test of the two triangles projected along their planes' mean normal: if the
// shadows are disjoint, so are the triangles.
bool shadows_apart(const Corners& t, const Corners& u) {
  const glm::dvec3 nt = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
  const glm::dvec3 nu = glm::cross(u.p[1] - u.p[0], u.p[2] - u.p[0]);
  const double lt = glm::length(nt), lu = glm::length(nu);
  if (lt == 0.0 || lu == 0.0) return false;
  // Any direction works; one near both normals keeps the shadows large. Opposite windings of
  // coplanar faces would cancel, so align nu with nt first.
  const glm::dvec3 m = nt / lt + (glm::dot(nt, nu) < 0 ? -nu / lu : nu / lu);
  for (const Corners* c : {&t, &u}) {
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 edge = c->p[std::size_t((k + 1) % 3)] - c->p[std::size_t(k)];
      const glm::dvec3 axis = glm::cross(m, edge);
      double t_lo = 1e300, t_hi = -1e300, u_lo = 1e300, u_hi = -1e300, reach = 0.0;
      for (int i = 0; i < 3; ++i) {
        const glm::dvec3 dt = t.p[std::size_t(i)] - t.p[0], du = u.p[std::size_t(i)] - t.p[0];
        const double a = glm::dot(axis, dt), b = glm::dot(axis, du);
        t_lo = std::min(t_lo, a);
        t_hi = std::max(t_hi, a);
        u_lo = std::min(u_lo, b);
        u_hi = std::max(u_hi, b);
        reach = std::max({reach, glm::length(dt), glm::length(du)});
      }
      const double margin = kFilterTolerance * glm::length(m) * glm::length(edge) * reach;
      if (t_hi < u_lo - margin || u_hi < t_lo - margin) return true;
    }
  }
  return false;
}

// Triangles t = (A, B, C) and u = (A, D, E) share only corner A (t.p[0], u.p[0]). Seen along a
// direction m, each spans an angular sector around A; if a line through A separates the
// sectors, the faces meet only at A. Any m works as long as both sectors certainly turn
// anticlockwise about it (so each is narrower than half a turn); the sum of the two normals is
// one. s(p, q) = m.(p x q) > 0 when q is anticlockwise of p.
bool sectors_apart(const Corners& t, const Corners& u) {
  const glm::dvec3 b = t.p[1] - t.p[0], c = t.p[2] - t.p[0];
  const glm::dvec3 d = u.p[1] - u.p[0], e = u.p[2] - u.p[0];
  const glm::dvec3 m = glm::cross(b, c) + glm::cross(d, e);
  const double m2 = squared(m), b2 = squared(b), c2 = squared(c), d2 = squared(d), e2 = squared(e);
  // Certainly anticlockwise (sign = 1) or clockwise (sign = -1).
  const auto turns = [&](const glm::dvec3& p, double p2, const glm::dvec3& q, double q2, double sign) {
    const double v = sign * glm::dot(m, glm::cross(p, q));
    return v > 0 && beyond(v, m2 * p2 * q2);
  };
  if (!turns(b, b2, c, c2, 1) || !turns(d, d2, e, e2, 1)) return false;
  return (turns(c, c2, d, d2, 1) && turns(c, c2, e, e2, 1)) ||    // u anticlockwise of t's far side
         (turns(b, b2, d, d2, -1) && turns(b, b2, e, e2, -1)) ||  // u clockwise of t's near side
         (turns(e, e2, b, b2, 1) && turns(e, e2, c, c2, 1)) ||    // t anticlockwise of u's far side
         (turns(d, d2, b, b2, -1) && turns(d, d2, c, c2, -1));    // t clockwise of u's near side
}

// Rotates the corners so corner k comes first (keeping the winding).
Corners starting_at(const Corners& t, int k) {
  return {{t.p[std::size_t(k)], t.p[std::size_t((k + 1) % 3)], t.p[std::size_t((k + 2) % 3)]}};
}

// ---------------------------------------------------------------------------------------------
// Exact tests (CGAL, exact predicates).

// Do segment pq and the triangle meet?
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
//   0 shared: the triangle-triangle test.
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
  const Corners cf = corners_of(mesh, f), cg = corners_of(mesh, g);
  if (shared == 0) {
    if (strictly_one_side(cf, cg) || strictly_one_side(cg, cf) || shadows_apart(cf, cg)) return false;
    return CGAL::do_intersect(triangle<Epick>(mesh, f), triangle<Epick>(mesh, g));
  }
  if (sectors_apart(starting_at(cf, shared_f), starting_at(cg, shared_g))) return false;
  const Epick::Triangle_3 a = triangle<Epick>(mesh, f);
  const Epick::Triangle_3 b = triangle<Epick>(mesh, g);
  return segment_meets_triangle(a[shared_f + 1], a[shared_f + 2], b) ||
         segment_meets_triangle(b[shared_g + 1], b[shared_g + 2], a);
}

glm::dvec3 rounded(const Epeck::Point_3& p) {
  const auto exact = CGAL::exact(p);  // rounding the exact value makes the result path-free
  return {CGAL::to_double(exact.x()), CGAL::to_double(exact.y()), CGAL::to_double(exact.z())};
}

bool coplanar(const Mesh& mesh, std::uint32_t f, std::uint32_t g) {
  const Epick::Triangle_3 a = triangle<Epick>(mesh, f);
  for (int k = 0; k < 3; ++k)
    if (CGAL::orientation(a[0], a[1], a[2], point<Epick>(mesh, mesh.triangles[g][k])) != CGAL::COPLANAR)
      return false;
  return true;
}

bool lex_less(const glm::dvec3& p, const glm::dvec3& q) {
  return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z);
}

// The segment where faces f < g cross, endpoints in lexicographic order; none when they only
// touch at a point or overlap in their common plane (coplanar overlap draws no curve).
std::optional<FeatureEdge> crossing_segment(const Mesh& mesh, std::uint32_t f, std::uint32_t g) {
  if (coplanar(mesh, f, g)) return std::nullopt;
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

struct Candidates {
  std::vector<FacePair> pairs;
  IntersectionStats stats;
};

Candidates crossing_candidates(const Mesh& mesh, const IntersectionOptions& options) {
  Candidates out;
  const std::vector<std::uint32_t> faces = proper_faces(mesh);
  // The tree's build has long serial steps (its bounds, the recursion) and the fans' index is
  // serial too: side by side, each fills the other's idle core.
  std::optional<detail::FaceBoxTree> tree;
  std::vector<std::uint8_t> simple_fans;
  tbb::parallel_invoke([&] { tree.emplace(mesh, faces); },
                       [&] { simple_fans = detail::simple_fan_vertices(mesh, faces); });
  IntersectionStats& stats = out.stats;
  stats.faces = faces.size();
  stats.work_budget = std::max(options.min_work, options.work_per_face * faces.size());
  tbb::enumerable_thread_specific<std::vector<FacePair>> found;
  auto search = [&](bool parallel) {
    return tree->collide_with_itself(simple_fans, stats.work_budget, parallel, [&](std::uint32_t f, std::uint32_t g) {
      if (may_cross(mesh, f, g)) found.local().emplace_back(f, g);
    });
  };
  detail::BoxOverlapSearch broad = search(true);
  if (!broad.complete) {
    // Which pairs a parallel search reached before it stopped depends on the threads: redo it
    // in one fixed order, so the drawing does not change from run to run.
    for (auto& local : found) local.clear();
    broad = search(false);
  }
  stats.work = broad.work;
  stats.box_pairs = broad.visited;
  stats.budget_exhausted = !broad.complete;
  for (const auto& local : found) out.pairs.insert(out.pairs.end(), local.begin(), local.end());
  std::sort(out.pairs.begin(), out.pairs.end());  // thread order is arbitrary; face order is not
  stats.crossing_pairs = out.pairs.size();
  return out;
}

bool canonical_less(const FeatureEdge& p, const FeatureEdge& q) {
  if (p.a != q.a) return lex_less(p.a, q.a);
  if (p.b != q.b) return lex_less(p.b, q.b);
  return p.faces < q.faces;
}

}  // namespace

IntersectionSearch search_intersection_lines(const Mesh& mesh, const Topology& topology,
                                             const IntersectionOptions& options) {
  LW_CHECK(topology.face_normals.size() == mesh.triangle_count());
  Candidates candidates = crossing_candidates(mesh, options);
  const std::vector<FacePair>& pairs = candidates.pairs;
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
  return {std::move(out), candidates.stats};
}

std::string intersection_budget_warning(const IntersectionStats& stats) {
  return "intersection lines may be incomplete: the search stopped after " + std::to_string(stats.work) +
         " box tests on " + std::to_string(stats.faces) +
         " triangles whose bounding boxes overlap a lot (leave them out with --lines contour,border,crease)";
}

std::vector<FeatureEdge> find_intersection_lines(const Mesh& mesh, const Topology& topology) {
  return search_intersection_lines(mesh, topology).lines;
}

}  // namespace lw
