// Per-vertex curvature (Rusinkiewicz 2004) against the analytic curvatures of spheres,
// cylinders and tori, at any scale, and finite on hostile meshes.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "geometry/curvature.h"
#include "geometry/primitives.h"
#include "geometry/topology.h"

#include "test_meshes.h"

namespace lw {
namespace {

constexpr double kPi = 3.14159265358979323846;

Curvature curvature_of(const Mesh& mesh) {
  const Curvature c = compute_curvature(mesh, build_topology(mesh));
  EXPECT_EQ(c.size(), mesh.vertex_count());
  return c;
}

// An open tube of radius r around +Y, from y = 0 to `length`.
Mesh make_tube(double r, double length, int segments, int rings) {
  return lw::testing::make_tube(r, 0.0, length, segments, rings);
}

Mesh scaled(Mesh mesh, double s) {
  transform_mesh(mesh, glm::scale(glm::dmat4(1.0), glm::dvec3(s)));
  return mesh;
}

double angle_to_line_degrees(const glm::dvec3& a, const glm::dvec3& line) {
  const double c = std::abs(glm::dot(glm::normalize(a), glm::normalize(line)));
  return std::acos(std::min(1.0, c)) * 180.0 / kPi;
}

void expect_frames_orthonormal(const Curvature& c) {
  for (std::size_t v = 0; v < c.size(); ++v) {
    const glm::dvec3 n(c.normals[v]), d1(c.dir1[v]), d2(c.dir2[v]);
    ASSERT_NEAR(glm::length(n), 1.0, 1e-5);
    ASSERT_NEAR(glm::length(d1), 1.0, 1e-5);
    ASSERT_NEAR(glm::dot(n, d1), 0.0, 1e-5);
    ASSERT_LT(glm::length(d2 - glm::cross(n, d1)), 1e-5);
    ASSERT_GE(c.k1[v], c.k2[v]);
  }
}

// Both curvatures 1/r within 2% at every vertex, for spheres of radius r at any scale.
TEST(Curvature, SphereHasBothCurvaturesOneOverR) {
  for (const double r : {1e-3, 0.5, 1.0, 1e3}) {
    const Mesh sphere = make_icosphere({0.2 * r, -0.1 * r, 0.3 * r}, r, 4);
    const Curvature c = curvature_of(sphere);
    expect_frames_orthonormal(c);
    double worst = 0.0;
    for (std::size_t v = 0; v < c.size(); ++v) {
      worst = std::max(worst, std::abs(c.k1[v] * r - 1.0));
      worst = std::max(worst, std::abs(c.k2[v] * r - 1.0));
    }
    EXPECT_LT(worst, 0.02) << "r = " << r;
  }
}

// A UV sphere has very uneven triangles (slivers at the poles): still within 2%.
TEST(Curvature, UvSphereWithUnevenTrianglesStaysWithinTwoPercent) {
  const Curvature c = curvature_of(make_uv_sphere({0, 0, 0}, 2.0, 48, 96));
  double worst = 0.0;
  for (std::size_t v = 0; v < c.size(); ++v)
    worst = std::max({worst, std::abs(c.k1[v] * 2.0 - 1.0), std::abs(c.k2[v] * 2.0 - 1.0)});
  EXPECT_LT(worst, 0.02);
}

// The derivative of curvature vanishes on a sphere (constant curvature).
TEST(Curvature, SphereCurvatureDoesNotChange) {
  const double r = 2.0;
  const Curvature c = curvature_of(make_icosphere({0, 0, 0}, r, 4));
  double worst = 0.0;
  for (const auto& d : c.dcurv)
    for (const float x : d) worst = std::max(worst, std::abs(double(x)) * r * r);
  EXPECT_LT(worst, 0.05);  // relative to 1/r^2, the scale of a changing curvature
}

// Cylinder of radius r: 1/r around the circumference, 0 along the axis, directions within 5
// degrees, upright and tilted, at any scale.
TEST(Curvature, CylinderHasOneOverRAroundAndZeroAlong) {
  const glm::dmat4 tilt = glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1, 0.3, 0.5)));
  for (const bool tilted : {false, true})
    for (const double s : {1e-3, 1.0, 1e3}) {
      const double r = 0.4 * s;
      Mesh tube = make_tube(r, 3.0 * s, 64, 60);
      if (tilted) transform_mesh(tube, tilt);
      const glm::dvec3 axis = tilted ? glm::dvec3(tilt * glm::dvec4(0, 1, 0, 0)) : glm::dvec3(0, 1, 0);
      const Curvature c = curvature_of(tube);
      expect_frames_orthonormal(c);
      double worst_k1 = 0.0, worst_k2 = 0.0, worst_dir = 0.0;
      for (std::size_t v = 0; v < c.size(); ++v) {
        worst_k1 = std::max(worst_k1, std::abs(c.k1[v] * r - 1.0));
        worst_k2 = std::max(worst_k2, std::abs(c.k2[v] * r));
        // dir2 (zero curvature) along the axis; dir1 around, so perpendicular to it.
        worst_dir = std::max(worst_dir, angle_to_line_degrees(glm::dvec3(c.dir2[v]), axis));
        worst_dir = std::max(worst_dir, 90.0 - angle_to_line_degrees(glm::dvec3(c.dir1[v]), axis));
      }
      EXPECT_LT(worst_k1, 0.02) << "tilted " << tilted << " scale " << s;
      EXPECT_LT(worst_k2, 0.02) << "tilted " << tilted << " scale " << s;
      EXPECT_LT(worst_dir, 5.0) << "tilted " << tilted << " scale " << s;
    }
}

// Torus with major radius R and minor radius r, at minor angle v: 1/r around the tube and
// cos v / (R + r cos v) around the axis (negative on the inner half), where cos v is the
// vertex's distance from the axis less R, over r. The derivative of the second along the tube
// is d/ds [cos v / (R + r cos v)] = -R sin v / (r (R + r cos v)^2).
TEST(Curvature, TorusMatchesAnalyticCurvatures) {
  for (const double s : {1e-3, 1.0, 1e3}) {
    const double big = 1.0 * s, small = 0.35 * s;
    const Curvature c = curvature_of(make_torus(big, small, 192, 96));
    const Mesh torus = make_torus(big, small, 192, 96);
    double worst_tube = 0.0, worst_ring = 0.0, worst_derivative = 0.0, worst_dir = 0.0;
    for (std::uint32_t v = 0; v < c.size(); ++v) {
      const glm::dvec3 p = torus.position(v);
      const double rho = std::hypot(p.x, p.z), cos_v = (rho - big) / small, sin_v = p.y / small;
      const double ring = cos_v / rho;
      worst_tube = std::max(worst_tube, std::abs(c.k1[v] * small - 1.0));
      worst_ring = std::max(worst_ring, std::abs(c.k2[v] - ring) * small);
      // Around the axis: the horizontal direction perpendicular to the radius.
      const glm::dvec3 around = glm::normalize(glm::dvec3(p.z, 0.0, -p.x));
      worst_dir = std::max(worst_dir, angle_to_line_degrees(glm::dvec3(c.dir2[v]), around));
      // Along the tube, increasing v: (-sin v cos-part, cos v, ...) in the radial plane.
      const glm::dvec3 radial = glm::normalize(glm::dvec3(p.x, 0.0, p.z));
      const glm::dvec3 along = -sin_v * radial + cos_v * glm::dvec3(0, 1, 0);
      const double expected = -big * sin_v / (small * (big + small * cos_v) * (big + small * cos_v));
      const double sign = glm::dot(glm::dvec3(c.dir1[v]), along) > 0.0 ? 1.0 : -1.0;
      worst_derivative = std::max(worst_derivative, std::abs(sign * c.dcurv[v][2] - expected) * small * small);
    }
    EXPECT_LT(worst_tube, 0.02) << "scale " << s;
    EXPECT_LT(worst_ring, 0.02) << "scale " << s;  // relative to 1/r, the largest curvature
    EXPECT_LT(worst_dir, 5.0) << "scale " << s;
    EXPECT_LT(worst_derivative, 0.05) << "scale " << s;  // relative to 1/r^2
  }
}

// Scaling a mesh by s scales its curvatures by 1/s and derivatives by 1/s^2, directions alike.
TEST(Curvature, ScalesInverselyWithTheMesh) {
  const Mesh blob = make_blob(20000, 3);
  const Curvature base = curvature_of(blob);
  for (const double s : {1e-3, 1e3}) {
    const Curvature c = curvature_of(scaled(blob, s));
    double worst_k = 0.0, worst_d = 0.0, worst_dir = 0.0, kmax = 0.0, dmax = 0.0;
    for (std::size_t v = 0; v < c.size(); ++v) {
      kmax = std::max(kmax, std::abs(double(base.k1[v])));
      dmax = std::max(dmax, std::abs(double(base.dcurv[v][0])));
    }
    for (std::size_t v = 0; v < c.size(); ++v) {
      worst_k = std::max(worst_k, std::abs(c.k1[v] * s - base.k1[v]) / kmax);
      worst_k = std::max(worst_k, std::abs(c.k2[v] * s - base.k2[v]) / kmax);
      for (int j = 0; j < 4; ++j)
        worst_d = std::max(worst_d, std::abs(c.dcurv[v][std::size_t(j)] * s * s - base.dcurv[v][std::size_t(j)]) / dmax);
      if (base.k1[v] - base.k2[v] > 0.1 * kmax)  // directions are defined away from umbilics
        worst_dir = std::max(worst_dir, angle_to_line_degrees(glm::dvec3(c.dir1[v]), glm::dvec3(base.dir1[v])));
    }
    EXPECT_LT(worst_k, 1e-3) << "scale " << s;
    EXPECT_LT(worst_d, 1e-3) << "scale " << s;
    EXPECT_LT(worst_dir, 0.5) << "scale " << s;
    EXPECT_NEAR(c.feature_size, base.feature_size * s, 1e-4 * base.feature_size * s);
  }
}

// A flat sheet has no curvature, borders included.
TEST(Curvature, PlaneIsFlat) {
  const Curvature c = curvature_of(make_plane(0, 0, 1, 2.0, 10));
  for (std::size_t v = 0; v < c.size(); ++v) {
    EXPECT_NEAR(c.k1[v], 0.0f, 1e-5f);
    EXPECT_NEAR(c.k2[v], 0.0f, 1e-5f);
    EXPECT_NEAR(c.normals[v].z, 1.0f, 1e-6f);
  }
}

// Open, non-manifold and degenerate input: every value finite, every frame unit and tangent.
TEST(Curvature, HostileMeshGivesFiniteValues) {
  Mesh m = make_plane(0, 0, 0, 1.0, 4);
  const auto n = std::uint32_t(m.positions.size());
  m.positions.push_back({0.0f, 0.0f, 0.5f});    // n: a fin on an inner edge (non-manifold)
  m.positions.push_back({0.3f, 0.3f, 0.0f});    // n+1: collinear with corners 0 and 2 of the plane
  m.positions.push_back({5.0f, 5.0f, 5.0f});    // n+2: isolated vertex, used by no triangle
  m.positions.push_back({1e-30f, 0.0f, 0.0f});  // n+3: a hair from vertex 12, the plane's centre
  const glm::uvec3 t0 = m.triangles[10];
  m.triangles.push_back({t0[0], t0[1], n});                 // fin
  m.triangles.push_back({t0[1], t0[0], n});                 // fin's back, same edge again
  m.triangles.push_back({t0[0], t0[0], t0[1]});             // repeated index
  m.triangles.push_back({0, 0, 0});                         // a point
  m.triangles.push_back({0, n + 1, 12});                    // collinear (zero area)
  m.triangles.push_back(m.triangles[3]);                    // a duplicate
  m.triangles.push_back({m.triangles[5][0], m.triangles[5][2], m.triangles[5][1]});  // flipped copy
  m.triangles.push_back({12, n + 3, 7});                    // a sliver
  m.object_ids.resize(m.triangles.size(), 0);
  m.material_ids.resize(m.triangles.size(), 0);
  const Curvature c = curvature_of(m);
  for (std::size_t v = 0; v < c.size(); ++v) {
    ASSERT_TRUE(std::isfinite(c.k1[v]) && std::isfinite(c.k2[v])) << v;
    ASSERT_GE(c.k1[v], c.k2[v]);
    for (const float x : c.dcurv[v]) ASSERT_TRUE(std::isfinite(x)) << v;
    ASSERT_NEAR(glm::length(glm::dvec3(c.normals[v])), 1.0, 1e-5) << v;
    ASSERT_NEAR(glm::length(glm::dvec3(c.dir1[v])), 1.0, 1e-5) << v;
    ASSERT_NEAR(glm::dot(glm::dvec3(c.dir1[v]), glm::dvec3(c.normals[v])), 0.0, 1e-5) << v;
  }
  EXPECT_EQ(c.k1[n + 2], 0.0f);  // no faces: no curvature
  EXPECT_TRUE(std::isfinite(c.feature_size));
}

TEST(Curvature, EmptyMeshGivesEmptyCurvature) {
  Mesh m;
  const Curvature c = compute_curvature(m, build_topology(m));
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(c.feature_size, 0.0);
}

// Euler's formula in the helpers: k(w) between k2 and k1, equal at the principal directions.
TEST(Curvature, NormalCurvatureFollowsEulersFormula) {
  const double r = 0.4;
  const Curvature c = curvature_of(make_tube(r, 2.0, 48, 40));
  const std::uint32_t v = 100;
  EXPECT_NEAR(normal_curvature(c, v, glm::dvec3(c.dir1[v])), c.k1[v], 1e-5);
  EXPECT_NEAR(normal_curvature(c, v, glm::dvec3(c.dir2[v])), c.k2[v], 1e-5);
  const glm::dvec3 diagonal = glm::normalize(glm::dvec3(c.dir1[v]) + glm::dvec3(c.dir2[v]));
  EXPECT_NEAR(normal_curvature(c, v, diagonal), 0.5 * (c.k1[v] + c.k2[v]), 1e-5);
  EXPECT_NEAR(curvature_derivative(c, v, glm::dvec3(c.dir1[v])), c.dcurv[v][0], 1e-6);
  EXPECT_NEAR(curvature_derivative(c, v, -glm::dvec3(c.dir2[v])), -c.dcurv[v][3], 1e-6);
}

}  // namespace
}  // namespace lw
