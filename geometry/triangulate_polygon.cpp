// Large-polygon triangulation: CGAL's constrained Delaunay triangulation of the ring's corners
// with the ring's edges as constraints, then the faces inside the ring, found by flooding
// outward-in from the infinite face and counting crossed constraints (odd = inside).
//
// The translation unit builds without GMP (CGAL_NO_GMP): lw_geometry links no CGAL libraries,
// and the rare exact fallbacks of the predicates then use Boost.Multiprecision. The kernel is
// a type of our own (Epick's definition under another name, in an anonymous namespace), so no
// CGAL template here is instantiated with the same arguments as in lw_lines, which is built
// with GMP: the two configurations cannot clash at link time.
#define CGAL_NO_GMP 1
#include "geometry/triangulate_polygon.h"

#include <algorithm>
#include <exception>
#include <queue>
#include <utility>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Filtered_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace lw {
namespace {

// Exact predicates, inexact constructions (no constructions happen: constraints may not
// intersect, so no new points are made).
struct Kernel
    : CGAL::Filtered_kernel_adaptor<
          CGAL::Type_equality_wrapper<CGAL::Simple_cartesian<double>::Base<Kernel>::Type, Kernel>, true> {};

// Per face: how many constraints separate it from the infinite face (-1 = not reached yet).
struct FaceInfo {
  int nesting = -1;
};

using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<
    Kernel, CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Intersecting constraints throw instead of creating intersection points.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::No_constraint_intersection_tag>;

bool has_repeated_points(std::span<const glm::dvec2> ring) {
  std::vector<std::pair<double, double>> sorted(ring.size());
  for (std::size_t i = 0; i < ring.size(); ++i) sorted[i] = {ring[i].x, ring[i].y};
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
}

// Nesting levels by breadth-first flooding: across an unconstrained edge the level stays, across
// a constrained one it grows by one. Every finite face is reached (the triangulation is
// connected), each edge looked at twice: O(n).
void mark_nesting(Cdt& cdt) {
  std::queue<Cdt::Face_handle> same_level, next_level;
  cdt.infinite_face()->info().nesting = 0;
  same_level.push(cdt.infinite_face());
  int level = 0;
  while (!same_level.empty()) {
    while (!same_level.empty()) {
      const Cdt::Face_handle f = same_level.front();
      same_level.pop();
      for (int i = 0; i < 3; ++i) {
        const Cdt::Face_handle g = f->neighbor(i);
        if (g->info().nesting != -1) continue;
        if (cdt.is_constrained({f, i})) {
          next_level.push(g);  // its level is set when the next round takes it
        } else {
          g->info().nesting = level;
          same_level.push(g);
        }
      }
    }
    ++level;
    std::queue<Cdt::Face_handle> round;
    while (!next_level.empty()) {
      const Cdt::Face_handle g = next_level.front();
      next_level.pop();
      if (g->info().nesting != -1) continue;
      g->info().nesting = level;
      round.push(g);
    }
    std::swap(same_level, round);
  }
}

}  // namespace

bool triangulate_simple_polygon(std::span<const glm::dvec2> ring, std::vector<glm::uvec3>& out) {
  const std::size_t n = ring.size();
  if (n < 3 || has_repeated_points(ring)) return false;
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> vertex(n);
  try {
    std::vector<std::pair<Cdt::Point, std::uint32_t>> points(n);
    for (std::size_t i = 0; i < n; ++i) points[i] = {Cdt::Point(ring[i].x, ring[i].y), std::uint32_t(i)};
    cdt.insert(points.begin(), points.end());  // spatially sorted: O(n log n)
    if (cdt.number_of_vertices() != n || cdt.dimension() != 2) return false;
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) vertex[v->info()] = v;
    for (std::size_t i = 0; i < n; ++i) cdt.insert_constraint(vertex[i], vertex[(i + 1) % n]);
  } catch (const std::exception&) {  // Intersection_of_constraints_exception: not simple
    return false;
  }
  // Constraints through other corners would have been split at them: the ring is simple only
  // if no new vertex appeared and every inside face sits at nesting level 1.
  if (cdt.number_of_vertices() != n) return false;
  mark_nesting(cdt);
  std::vector<glm::uvec3> inside;
  inside.reserve(n - 2);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const int level = f->info().nesting;
    if (level > 1) return false;  // an island: the ring winds around some region twice
    if (level == 1) inside.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  if (inside.size() != n - 2) return false;
  // CGAL's faces wind anticlockwise; a clockwise ring wants them the other way round.
  double twice_area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 &a = ring[i], &b = ring[(i + 1) % n];
    twice_area += a.x * b.y - a.y * b.x;
  }
  if (twice_area < 0)
    for (glm::uvec3& t : inside) std::swap(t.y, t.z);
  out.insert(out.end(), inside.begin(), inside.end());
  return true;
}

}  // namespace lw
