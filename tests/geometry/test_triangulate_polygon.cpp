// Triangulation of large polygons (constrained Delaunay, geometry/triangulate_polygon.cpp) and
// the importer's use of it: the triangles tile the polygon exactly (their areas add up to the
// polygon's, all wound like it), and rings that are not simple still give n-2 triangles of
// ring corners.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "geometry/import_detail.h"
#include "geometry/triangulate_polygon.h"

namespace lw {
namespace {

// A star of n corners (n even) alternating between radius 1 and `inner`.
std::vector<glm::dvec2> star(int n, double inner) {
  std::vector<glm::dvec2> p(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n, r = k % 2 ? inner : 1.0;
    p[std::size_t(k)] = {r * std::cos(a), r * std::sin(a)};
  }
  return p;
}

// n triangles (0, k, k+1) around the centre, each of area r_outer * r_inner * sin(2 pi / n) / 2.
double star_area(int n, double inner) { return n * 0.5 * inner * std::sin(2.0 * std::numbers::pi / n); }

double signed_area(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

struct Tiling {
  double area = 0;
  std::size_t not_positive = 0, bad_index = 0;
};

Tiling tiling_of(const std::vector<glm::dvec2>& ring, const std::vector<glm::uvec3>& triangles) {
  Tiling t;
  for (const glm::uvec3& tri : triangles) {
    if (tri.x >= ring.size() || tri.y >= ring.size() || tri.z >= ring.size()) {
      ++t.bad_index;
      continue;
    }
    const double a = signed_area(ring[tri.x], ring[tri.y], ring[tri.z]);
    t.area += a;
    t.not_positive += a <= 0;
  }
  return t;
}

TEST(TriangulatePolygon, HundredThousandCornerStarTilesItsArea) {
  const int n = 100'000;
  const std::vector<glm::dvec2> ring = star(n, 0.5);
  std::vector<glm::uvec3> triangles;
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(triangulate_simple_polygon(ring, triangles));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(triangles.size(), std::size_t(n - 2));
  const Tiling t = tiling_of(ring, triangles);
  EXPECT_EQ(t.bad_index, 0u);
  EXPECT_EQ(t.not_positive, 0u);
  EXPECT_NEAR(t.area / star_area(n, 0.5), 1.0, 1e-9);
  EXPECT_LT(seconds, 30.0);  // a hang guard, not a benchmark: about 0.5 s here (4 s under ASan); quadratic would be hours
}

TEST(TriangulatePolygon, Concave200GonTilesItsArea) {
  const std::vector<glm::dvec2> ring = star(200, 0.3);
  std::vector<glm::uvec3> triangles;
  ASSERT_TRUE(triangulate_simple_polygon(ring, triangles));
  ASSERT_EQ(triangles.size(), 198u);
  const Tiling t = tiling_of(ring, triangles);
  EXPECT_EQ(t.bad_index, 0u);
  EXPECT_EQ(t.not_positive, 0u);
  EXPECT_NEAR(t.area / star_area(200, 0.3), 1.0, 1e-9);
}

TEST(TriangulatePolygon, ClockwiseRingGivesClockwiseTriangles) {
  std::vector<glm::dvec2> ring = star(200, 0.3);
  std::reverse(ring.begin(), ring.end());
  std::vector<glm::uvec3> triangles;
  ASSERT_TRUE(triangulate_simple_polygon(ring, triangles));
  ASSERT_EQ(triangles.size(), 198u);
  const Tiling t = tiling_of(ring, triangles);
  EXPECT_EQ(t.not_positive, 198u);  // every one wound like the ring
  EXPECT_NEAR(-t.area / star_area(200, 0.3), 1.0, 1e-9);
}

// A figure eight: the ring crosses itself once in the middle.
std::vector<glm::dvec2> bow_tie(int n) {
  std::vector<glm::dvec2> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / n;  // no corner at the crossing
    p.push_back({std::sin(a), 0.5 * std::sin(2.0 * a)});
  }
  return p;
}

TEST(TriangulatePolygon, RefusesRingsThatAreNotSimple) {
  std::vector<glm::uvec3> triangles{{7, 8, 9}};
  EXPECT_FALSE(triangulate_simple_polygon(bow_tie(200), triangles));
  std::vector<glm::dvec2> repeated = star(200, 0.3);
  repeated[100] = repeated[50];
  EXPECT_FALSE(triangulate_simple_polygon(repeated, triangles));
  // A corner lying on another edge (touching, not crossing).
  std::vector<glm::dvec2> touching = star(200, 0.3);
  touching[100] = 0.5 * (touching[10] + touching[11]);
  EXPECT_FALSE(triangulate_simple_polygon(touching, triangles));
  const std::vector<glm::dvec2> collinear{{0, 0}, {1, 0}, {2, 0}, {3, 0}};
  EXPECT_FALSE(triangulate_simple_polygon(collinear, triangles));
  ASSERT_EQ(triangles.size(), 1u);  // left as it was
  EXPECT_EQ(triangles[0], glm::uvec3(7, 8, 9));
}

// The importer's entry point, on float corners in 3D (a tilted plane).
std::vector<glm::vec3> in_3d(const std::vector<glm::dvec2>& ring) {
  std::vector<glm::vec3> p;
  for (const glm::dvec2& q : ring) p.push_back(glm::vec3(float(q.x), float(q.y), float(0.5 * q.x + 0.25 * q.y)));
  return p;
}

// The ring's own area in its xy shadow (shoelace), for float corners.
double shoelace(const std::vector<glm::vec3>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const glm::dvec3 u(p[i]), v(p[(i + 1) % p.size()]);
    a += 0.5 * (u.x * v.y - u.y * v.x);
  }
  return a;
}

TEST(TriangulatePolygon, ImporterTriangulatesLargeConcavePolygonsInsideThem) {
  for (const int n : {200, 100'000}) {
    const std::vector<glm::vec3> points = in_3d(star(n, 0.5));
    std::vector<glm::uvec3> triangles;
    import_detail::triangulate_polygon(points, triangles);
    ASSERT_EQ(triangles.size(), std::size_t(n - 2)) << n;
    std::vector<glm::dvec2> shadow;
    for (const glm::vec3& q : points) shadow.push_back({q.x, q.y});
    const Tiling t = tiling_of(shadow, triangles);
    EXPECT_EQ(t.bad_index, 0u);
    EXPECT_EQ(t.not_positive, 0u) << n;  // a fan would flip about half of them
    EXPECT_NEAR(t.area / shoelace(points), 1.0, 1e-9) << n;
  }
}

TEST(TriangulatePolygon, ImporterFansRingsThatAreNotSimple) {
  for (const int n : {8, 200, 20'000}) {
    const std::vector<glm::vec3> points = in_3d(bow_tie(n));
    std::vector<glm::uvec3> triangles;
    import_detail::triangulate_polygon(points, triangles);
    ASSERT_EQ(triangles.size(), std::size_t(n - 2)) << n;
    for (const glm::uvec3& t : triangles) {
      EXPECT_LT(t.x, std::uint32_t(n));
      EXPECT_LT(t.y, std::uint32_t(n));
      EXPECT_LT(t.z, std::uint32_t(n));
    }
  }
}

}  // namespace
}  // namespace lw
