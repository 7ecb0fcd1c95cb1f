// Crease-aware corner normals on meshes with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "geometry/normals.h"
#include "geometry/primitives.h"
#include "geometry/topology.h"

namespace lw {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<glm::vec3> normals_of(const Mesh& mesh, double crease_degrees = 30.0) {
  const std::vector<glm::vec3> n = compute_corner_normals(mesh, build_topology(mesh), crease_degrees);
  EXPECT_EQ(n.size(), 3 * mesh.triangle_count());
  for (const glm::vec3& v : n) EXPECT_NEAR(glm::length(v), 1.0f, 1e-5f);
  return n;
}

double angle_degrees(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / kPi;
}

TEST(CornerNormals, BoxIsFlat) {
  const Mesh box = make_box({-1, -2, -3}, {1, 2, 3});
  const auto normals = normals_of(box);
  for (std::uint32_t f = 0; f < box.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_LT(angle_degrees(normals[3 * f + k], face_normal(box, f)), 1e-4);
}

TEST(CornerNormals, BoxAboveTheCreaseAngleAveragesItsThreeFaces) {
  const Mesh box = make_box({0, 0, 0}, {1, 1, 1});
  const auto normals = normals_of(box, 100.0);
  // Each face contributes a right angle at every cube corner: the result is the diagonal.
  for (std::uint32_t f = 0; f < box.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 diagonal = glm::normalize(box.corner(f, k) - glm::dvec3(0.5));
      EXPECT_LT(angle_degrees(normals[3 * f + k], diagonal), 1e-4);
    }
}

TEST(CornerNormals, FineSphereIsSmoothAndRadial) {
  const glm::dvec3 center(1, 2, 3);
  for (const Mesh& sphere : {make_uv_sphere(center, 2.0, 48, 96), make_icosphere(center, 2.0, 4)}) {
    const auto normals = normals_of(sphere);
    double worst = 0.0;
    for (std::uint32_t f = 0; f < sphere.triangle_count(); ++f)
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, angle_degrees(normals[3 * f + k], sphere.corner(f, k) - center));
    EXPECT_LT(worst, 0.5);
    // Flat normals would be off by about half the facet angle.
    double flat_worst = 0.0;
    for (std::uint32_t f = 0; f < sphere.triangle_count(); ++f)
      flat_worst = std::max(flat_worst, angle_degrees(face_normal(sphere, f), sphere.corner(f, 0) - center));
    EXPECT_GT(flat_worst, 2.0);
  }
}

TEST(CornerNormals, CylinderSidesAreSmoothAndCapsStayHard) {
  const int segments = 32;
  const Mesh cylinder = make_cylinder(1.0, 0.0, 2.0, segments, /*open=*/false);
  const auto normals = normals_of(cylinder);
  int cap_corners = 0, side_corners = 0;
  for (std::uint32_t f = 0; f < cylinder.triangle_count(); ++f) {
    const glm::dvec3 fn = face_normal(cylinder, f);
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 n(normals[3 * f + k]);
      if (std::abs(fn.y) > 0.99) {  // a cap: exactly its face normal, even on the rim
        ++cap_corners;
        EXPECT_LT(angle_degrees(n, fn), 1e-4);
      } else {  // the side: radial and horizontal, not bent toward the caps
        ++side_corners;
        const glm::dvec3 p = cylinder.corner(f, k);
        EXPECT_LT(angle_degrees(n, glm::dvec3(p.x, 0.0, p.z)), 1e-3);
      }
    }
  }
  EXPECT_EQ(cap_corners, 2 * segments * 3);
  EXPECT_EQ(side_corners, 2 * segments * 3);
}

// Two triangles folded along the x axis by `fold_degrees`.
Mesh folded_pair(double fold_degrees) {
  Mesh m;
  const double a = fold_degrees * kPi / 180.0;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5f, float(-std::cos(a)), float(std::sin(a))}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}};
  return m;
}

TEST(CornerNormals, CreaseThresholdSplitsOrJoins) {
  const Mesh fold = folded_pair(10.0);
  const auto smooth = normals_of(fold, 30.0);
  const auto hard = normals_of(fold, 5.0);
  // Smooth: the corners on the shared edge agree and lie between the two face normals.
  EXPECT_LT(angle_degrees(smooth[0], smooth[4]), 1e-5);  // vertex 0 in both faces
  EXPECT_LT(angle_degrees(smooth[1], smooth[3]), 1e-5);  // vertex 1 in both faces
  EXPECT_NEAR(angle_degrees(smooth[0], face_normal(fold, 0)), 5.0, 1e-3);
  // The corners off the edge see only their own face.
  EXPECT_LT(angle_degrees(smooth[2], face_normal(fold, 0)), 1e-5);
  // Hard: every corner keeps its face normal.
  for (std::uint32_t f = 0; f < 2; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_LT(angle_degrees(hard[3 * f + k], face_normal(fold, f)), 1e-5);
}

TEST(CornerNormals, BordersNonManifoldAndMisorientedEdgesStayHard) {
  // Three coplanar-ish fins around the edge (0,1): non-manifold, so no corner is shared.
  Mesh fins;
  fins.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0.01f}, {0.5, 0, 1}};
  fins.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const auto n = normals_of(fins, 179.0);
  for (std::uint32_t f = 0; f < 3; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_LT(angle_degrees(n[3 * f + k], face_normal(fins, f)), 1e-5);

  // A flat pair wound in opposite directions: averaging would cancel; each keeps its own.
  Mesh flipped;
  flipped.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}};
  flipped.triangles = {{0, 1, 2}, {0, 1, 3}};
  const auto m = normals_of(flipped, 30.0);
  for (std::uint32_t f = 0; f < 2; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_LT(angle_degrees(m[3 * f + k], face_normal(flipped, f)), 1e-5);
}

TEST(CornerNormals, DegenerateTrianglesBorrowFromNeighboursOrGetPlusZ) {
  Mesh m;
  // A square in the XZ plane facing +Y, a zero-area triangle on its edge (0,1), and an
  // isolated zero-area triangle.
  m.positions = {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}, {5, 5, 5}, {6, 5, 5}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 0, 0}, {4, 5, 5}};
  ASSERT_NEAR(face_normal(m, 0).y, 1.0, 1e-12);
  const auto n = normals_of(m);
  for (int k = 0; k < 3; ++k) EXPECT_LT(angle_degrees(n[6 + k], {0, 1, 0}), 1e-5) << "corner " << k;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(n[9 + k], glm::vec3(0, 0, 1));
  // The square itself is flat and unaffected.
  for (int c = 0; c < 6; ++c) EXPECT_LT(angle_degrees(n[c], {0, 1, 0}), 1e-5);
}

TEST(CornerNormals, AngleWeightingIgnoresHowAFlatRegionIsSplit) {
  // A vertex at a ridge between a face split into many thin triangles and one big triangle:
  // angle weighting gives both sides equal say (the ridge bisector); area or count weighting
  // would not.
  Mesh m;
  m.positions = {{0, 0, 0}, {0, 0, 1}};  // the ridge edge along z
  const double half = 10.0 * kPi / 180.0;  // faces tilted +-10 degrees from horizontal
  const int thin = 8;
  for (int i = 0; i <= thin; ++i) {
    const double t = double(i) / thin;
    m.positions.push_back(glm::vec3(float(std::cos(half)), float(-std::sin(half)), float(t)));
  }
  const auto left = std::uint32_t(m.positions.size());
  m.positions.push_back(glm::vec3(float(-std::cos(half)), float(-std::sin(half)), 0.0f));
  m.positions.push_back(glm::vec3(float(-std::cos(half)), float(-std::sin(half)), 1.0f));
  // Right side: fan of thin triangles from vertex 0 plus one to close the strip to vertex 1.
  for (int i = 0; i < thin; ++i) m.triangles.push_back({0, std::uint32_t(2 + i + 1), std::uint32_t(2 + i)});
  m.triangles.push_back({0, 1, std::uint32_t(2 + thin)});
  // Left side: two triangles.
  m.triangles.push_back({0, left, 1});
  m.triangles.push_back({1, left, left + 1});
  const auto n = normals_of(m);
  // Vertex 0's corner normal should be the bisector, straight up.
  for (std::uint32_t f = 0; f < m.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.triangles[f][k] == 0) {
        EXPECT_LT(angle_degrees(n[3 * f + k], {0, 1, 0}), 1e-3) << "face " << f;
      }
}

TEST(CornerNormals, OfSomeFacesAreTheSameBitsAsOfAll) {
  // compute_corner_normals_of serves smooth contours on meshes whose normals nothing else
  // needs: it must give exactly what the whole-mesh pass gives (the lines then do not depend
  // on whether a shaded output asked for all the normals). Creases, degenerate faces (the hex
  // nut's) and a noisy blob; every third face, and a run of faces.
  Mesh nut = make_hex_nut(1.0, 0.5, 0.6, 4);
  nut.triangles.push_back({nut.triangles[0][0], nut.triangles[0][0], nut.triangles[0][1]});  // degenerate
  for (const Mesh& mesh : {nut, make_blob(20000, 3), make_torus(1.0, 0.4, 24, 12)}) {
    const Topology topology = build_topology(mesh);
    for (const double crease : {30.0, 180.0}) {
      const std::vector<glm::vec3> all = compute_corner_normals(mesh, topology, crease);
      std::vector<std::uint32_t> faces;
      for (std::uint32_t f = 0; f < mesh.triangle_count(); f += 3) faces.push_back(f);
      for (std::uint32_t f = 0; f < 40 && f < mesh.triangle_count(); ++f) faces.push_back(f);
      faces.push_back(std::uint32_t(mesh.triangle_count() - 1));
      std::sort(faces.begin(), faces.end());
      faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
      const std::vector<glm::vec3> some = compute_corner_normals_of(mesh, topology, faces, crease);
      ASSERT_EQ(some.size(), 3 * faces.size());
      for (std::size_t i = 0; i < faces.size(); ++i)
        for (int k = 0; k < 3; ++k) ASSERT_EQ(some[3 * i + std::size_t(k)], all[3 * faces[i] + std::size_t(k)]) << "face " << faces[i];
    }
  }
}

}  // namespace
}  // namespace lw
