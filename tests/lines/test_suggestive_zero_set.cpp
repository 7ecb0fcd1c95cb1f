// The zero set of radial curvature where it runs through vertices: on CAD meshes (CGAL's
// anchor_dense.off, fandisk_large.off) flat parts have k_r = 0 exactly, and two faces on either
// side of an edge between two such vertices each drew that edge, which chained into a closed
// chain of two points. A plane with a curvature field written by hand puts the zeros exactly
// where each case needs them; the answers are those of the piecewise-linear field itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "geometry/curvature.h"
#include "geometry/primitives.h"
#include "geometry/topology.h"
#include "lines/extract.h"

namespace lw {
namespace {

constexpr int kCells = 6;         // the plane is kCells x kCells squares ...
constexpr double kSide = 2.0;     // ... over [-1, 1]^2 at z = 0
constexpr double kStep = kSide / kCells;

// The plane's vertex (i, j) in grid steps, recovered from its position.
glm::ivec2 grid_index(const glm::vec3& p) {
  return {int(std::lround((p.x + 1.0) / kStep)), int(std::lround((p.y + 1.0) / kStep))};
}

// Both principal curvatures k(i, j) at vertex (i, j), so k_r = k sin^2 from any view, and a
// curvature derivative that makes every zero of k_r pass the suggestive test for eyes above
// +x, +y (D_w k_r > 0).
Curvature isotropic_field(const Mesh& plane, const std::function<double(int, int)>& k) {
  Curvature c;
  for (const glm::vec3& p : plane.positions) {
    const glm::ivec2 ij = grid_index(p);
    const auto value = float(k(ij.x, ij.y));
    c.normals.push_back({0, 0, 1});
    c.k1.push_back(value);
    c.k2.push_back(value);
    c.dir1.push_back({1, 0, 0});
    c.dir2.push_back({0, 1, 0});
    c.dcurv.push_back({1.0f, 1.0f, 1.0f, 1.0f});
  }
  c.feature_size = kStep;
  return c;
}

std::vector<FeatureEdge> suggestive_contours(const Mesh& plane, const Curvature& curvature) {
  ExtractOptions o;
  o.types = LineTypeSet{}.add(LineType::suggestive);
  o.suggestive_threshold = 0.0;
  // Orthographic, so sin^2 of the view angle, by which k_r scales k, is the same at every vertex
  // and k_r's zeros are k's.
  Camera intrinsics;
  intrinsics.projection = Projection::orthographic;
  intrinsics.ortho_height = 4.0;
  intrinsics.width = 400;
  intrinsics.height = 300;
  const Camera camera = look_at({3, 4, 5}, {0, 0, 0}, {0, 0, 1}, intrinsics);
  return extract_feature_lines(plane, build_topology(plane), camera, o, &curvature);
}

// The invariant the corpus test holds on chains: no two segments with the same two ends.
std::size_t segments_drawn_twice(const std::vector<FeatureEdge>& lines) {
  std::set<std::array<double, 6>> seen;
  std::size_t twice = 0;
  for (const FeatureEdge& fe : lines) {
    std::array<double, 3> a{fe.a.x, fe.a.y, fe.a.z}, b{fe.b.x, fe.b.y, fe.b.z};
    if (b < a) std::swap(a, b);
    twice += !seen.insert({a[0], a[1], a[2], b[0], b[1], b[2]}).second;
  }
  return twice;
}

double total_length(const std::vector<FeatureEdge>& lines) {
  double sum = 0.0;
  for (const FeatureEdge& fe : lines) sum += glm::length(fe.b - fe.a);
  return sum;
}

const Mesh& plane() {
  static const Mesh mesh = make_plane(0, 0, 0, kSide, kCells);
  return mesh;
}

// The anchor's case: a line of zero vertices with k_r > 0 on both sides. The field touches
// zero there without changing sign, so there is no zero crossing (it used to be drawn twice).
TEST(SuggestiveZeroSet, AZeroLineBetweenPositiveSidesIsNoContour) {
  const auto lines = suggestive_contours(plane(), isotropic_field(plane(), [](int i, int) { return std::abs(i - 3); }));
  EXPECT_EQ(segments_drawn_twice(lines), 0u);
  EXPECT_TRUE(lines.empty()) << lines.size() << " segments";
}

// A flat patch (k = 0) beside a curved part of one sign: still no sign change, no contour along
// the patch's border.
TEST(SuggestiveZeroSet, AFlatPatchBesideOneSignIsNoContour) {
  for (const double sign : {1.0, -1.0}) {
    const auto lines =
        suggestive_contours(plane(), isotropic_field(plane(), [&](int i, int) { return sign * std::max(0, i - 3); }));
    EXPECT_TRUE(lines.empty()) << "sign " << sign << ": " << lines.size() << " segments";
  }
}

// k = x: zero on the column of vertices x = 0, negative on one side, positive on the other.
// The contour is that column, drawn once: every segment on x = 0, total length the plane's side.
TEST(SuggestiveZeroSet, ASignChangeAlongEdgesIsDrawnOnce) {
  for (const double sign : {1.0, -1.0}) {
    const auto lines = suggestive_contours(plane(), isotropic_field(plane(), [&](int i, int) { return sign * (i - 3); }));
    EXPECT_EQ(segments_drawn_twice(lines), 0u) << "sign " << sign;
    EXPECT_NEAR(total_length(lines), kSide, 1e-6) << "sign " << sign;
    for (const FeatureEdge& fe : lines) {
      EXPECT_NEAR(fe.a.x, 0.0, 1e-6);
      EXPECT_NEAR(fe.b.x, 0.0, 1e-6);
    }
  }
}

// k = x + y: zero on the anti-diagonal, which runs through vertices and across the faces
// between them (the plane's quads are split along the other diagonal). Each segment runs from a
// vertex to the middle of a diagonal edge; together they are the whole anti-diagonal.
TEST(SuggestiveZeroSet, ASignChangeThroughVerticesAcrossFaces) {
  const auto lines = suggestive_contours(plane(), isotropic_field(plane(), [](int i, int j) { return i + j - kCells; }));
  EXPECT_EQ(segments_drawn_twice(lines), 0u);
  EXPECT_NEAR(total_length(lines), kSide * std::sqrt(2.0), 1e-6);
  EXPECT_EQ(lines.size(), std::size_t(2 * kCells));
  for (const FeatureEdge& fe : lines) {
    EXPECT_NEAR(fe.a.x + fe.a.y, 0.0, 1e-6);
    EXPECT_NEAR(fe.b.x + fe.b.y, 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace lw
