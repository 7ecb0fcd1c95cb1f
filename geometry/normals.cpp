// Crease-aware corner normals. The corners around a vertex fall into "smooth groups": two
// corners at the same vertex belong together when their faces meet across a smooth,
// manifold, consistently wound edge through that vertex. A union-find over the 3F corners,
// fed once per such edge, builds the groups in (almost) linear time; each group's normal is
// the angle-weighted sum of its faces' normals (Thürmer and Wüthrich's weighting, which does
// not depend on how a flat region happens to be triangulated).
#include "geometry/normals.h"

#include <cmath>
#include <numbers>
#include <numeric>

#include "geometry/error.h"

namespace lw {

namespace {

class CornerSets {
 public:
  explicit CornerSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::uint32_t(0)); }

  std::uint32_t find(std::uint32_t c) {
    while (parent_[c] != c) {
      parent_[c] = parent_[parent_[c]];  // path halving
      c = parent_[c];
    }
    return c;
  }

  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent_[a] = b;  // the smaller index is the root: deterministic
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Corner (3f + k) of face f at vertex v; the first one if a degenerate face repeats v.
std::uint32_t corner_at(const Mesh& mesh, std::uint32_t f, std::uint32_t v) {
  const glm::uvec3& t = mesh.triangles[f];
  const std::uint32_t k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
  return 3 * f + k;
}

// The interior angle of face f at corner k, robust for slivers (atan2, not acos).
double corner_angle(const Mesh& mesh, std::uint32_t f, int k) {
  const glm::dvec3 a = mesh.corner(f, k), b = mesh.corner(f, (k + 1) % 3), c = mesh.corner(f, (k + 2) % 3);
  const glm::dvec3 u = b - a, w = c - a;
  return std::atan2(glm::length(glm::cross(u, w)), glm::dot(u, w));
}

}  // namespace

std::vector<glm::vec3> compute_corner_normals(const Mesh& mesh, const Topology& topology, double crease_degrees) {
  const auto faces = std::uint32_t(mesh.triangles.size());
  LW_CHECK(topology.face_edges.size() == faces && topology.face_normals.size() == faces);
  const double crease = crease_degrees * std::numbers::pi / 180.0;
  const std::vector<glm::dvec3>& face_normals = topology.face_normals;
  auto degenerate = [&](std::uint32_t f) { return face_normals[f] == glm::dvec3(0.0); };

  CornerSets sets(3 * std::size_t(faces));
  for (const TopoEdge& e : topology.edges) {
    if (!e.is_manifold() || !e.consistent || e.dihedral > crease) continue;
    if (degenerate(e.face0) || degenerate(e.face1)) continue;
    for (std::uint32_t v : {e.v0, e.v1}) sets.unite(corner_at(mesh, e.face0, v), corner_at(mesh, e.face1, v));
  }

  std::vector<glm::dvec3> sums(3 * std::size_t(faces), glm::dvec3(0.0));
  for (std::uint32_t f = 0; f < faces; ++f) {
    if (degenerate(f)) continue;
    for (int k = 0; k < 3; ++k) sums[sets.find(3 * f + std::uint32_t(k))] += corner_angle(mesh, f, k) * face_normals[f];
  }

  std::vector<glm::vec3> normals(3 * std::size_t(faces), glm::vec3(0.0f, 0.0f, 1.0f));
  for (std::uint32_t f = 0; f < faces; ++f) {
    if (degenerate(f)) continue;
    for (std::uint32_t k = 0; k < 3; ++k) {
      const glm::dvec3 sum = sums[sets.find(3 * f + k)];
      const double len = glm::length(sum);
      // Angles can all be zero only on numerically flat faces; fall back to the face normal.
      normals[3 * f + k] = glm::vec3(len > 0.0 ? sum / len : face_normals[f]);
    }
  }

  // A degenerate face borrows the normal of a non-degenerate neighbour at the same vertex,
  // across one of the two edges at that corner.
  for (std::uint32_t f = 0; f < faces; ++f) {
    if (!degenerate(f)) continue;
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.triangles[f][k];
      bool found = false;
      for (std::uint32_t e : {topology.face_edges[f][k], topology.face_edges[f][(k + 2) % 3]}) {
        if (e == kNoEdge || found) continue;
        for (std::uint32_t g : topology.faces_of(e)) {
          if (g == f || degenerate(g)) continue;
          normals[3 * f + k] = normals[corner_at(mesh, g, v)];
          found = true;
          break;
        }
      }
    }
  }
  return normals;
}

}  // namespace lw
