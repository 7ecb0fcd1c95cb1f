// Smooth contours (ContourMode::smooth): the zero set of n.v interpolated from corner normals.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "geometry/camera.h"
#include "geometry/primitives.h"
#include "lines/extract.h"

namespace lw {
namespace {

constexpr double kPi = 3.14159265358979323846;

ExtractOptions smooth_contours_only() {
  ExtractOptions o;
  o.types = LineTypeSet{}.add(LineType::contour);
  o.contours = ContourMode::smooth;
  return o;
}

Camera camera_looking_from(const glm::dvec3& eye, Projection projection) {
  Camera intrinsics;
  intrinsics.projection = projection;
  intrinsics.ortho_height = 3.0;
  return look_at(eye, {0, 0, 0}, {0, 1, 0}, intrinsics);
}

// The unit sphere with its exact normals (the positions) at every corner.
Mesh sphere_with_exact_normals(int rings, int segments) {
  Mesh m = make_uv_sphere({0, 0, 0}, 1.0, rings, segments);
  m.corner_normals.clear();
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) m.corner_normals.push_back(glm::normalize(m.positions[t[k]]));
  return m;
}

using Key = std::tuple<double, double, double>;

// Number of loops and whether every endpoint is shared by exactly two segments.
std::pair<int, bool> loops_of(const std::vector<FeatureEdge>& segments) {
  std::map<Key, std::vector<Key>> adjacent;
  for (const FeatureEdge& s : segments) {
    const Key a{s.a.x, s.a.y, s.a.z}, b{s.b.x, s.b.y, s.b.z};
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  bool degree_two = !adjacent.empty();
  for (const auto& [p, around] : adjacent) degree_two &= around.size() == 2;
  std::set<Key> seen;
  int loops = 0;
  for (const auto& [start, around] : adjacent) {
    if (!seen.insert(start).second) continue;
    ++loops;
    std::vector<Key> stack{start};
    while (!stack.empty()) {
      const Key p = stack.back();
      stack.pop_back();
      for (const Key& q : adjacent[p])
        if (seen.insert(q).second) stack.push_back(q);
    }
  }
  return {loops, degree_two};
}

// Distance from p to the segment between two corners of face f, minimised over its edges.
double distance_to_face_edges(const Mesh& mesh, std::uint32_t f, const glm::dvec3& p) {
  double best = 1e300;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 a = mesh.corner(f, k), b = mesh.corner(f, (k + 1) % 3);
    const double t = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
    best = std::min(best, glm::length(a + t * (b - a) - p));
  }
  return best;
}

TEST(SmoothContours, ExactSphereNormalsOrthographicGiveTheGreatCircle) {
  const Mesh sphere = sphere_with_exact_normals(24, 48);
  const Topology topo = build_topology(sphere);
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, 0.2, 1.0));
  const Camera cam = camera_looking_from(5.0 * d, Projection::orthographic);
  const auto segments = extract_feature_lines(sphere, topo, cam, smooth_contours_only());
  ASSERT_FALSE(segments.empty());
  // n = p at the corners makes g = -p.d linear, so its interpolated zero set is exactly where
  // the edges cross the plane p.d = 0.
  std::size_t sign_changes = 0;
  for (std::uint32_t f = 0; f < sphere.triangle_count(); ++f) {
    int positive = 0;
    for (int k = 0; k < 3; ++k) positive += glm::dot(glm::dvec3(sphere.corner_normals[3 * f + k]), -d) > 0;
    sign_changes += positive == 1 || positive == 2;
  }
  EXPECT_EQ(segments.size(), sign_changes);
  std::uint32_t previous_face = 0;
  for (const FeatureEdge& s : segments) {
    EXPECT_EQ(s.type, LineType::contour);
    EXPECT_EQ(s.edge, kNoEdge);
    EXPECT_EQ(s.faces[1], kNoFace);
    EXPECT_GE(s.faces[0], previous_face);  // face order
    previous_face = s.faces[0];
    EXPECT_NEAR(glm::dot(s.a, d), 0.0, 1e-5);
    EXPECT_NEAR(glm::dot(s.b, d), 0.0, 1e-5);
    EXPECT_LT(distance_to_face_edges(sphere, s.faces[0], s.a), 1e-6);
    EXPECT_LT(distance_to_face_edges(sphere, s.faces[0], s.b), 1e-6);
  }
  const auto [loops, degree_two] = loops_of(segments);
  EXPECT_EQ(loops, 1);
  EXPECT_TRUE(degree_two);  // neighbours compute shared endpoints bit for bit
}

TEST(SmoothContours, ExactSphereNormalsPerspectiveGiveTheTangentCircle) {
  // From an eye e outside the unit sphere the contour is the circle p.e = 1.
  const Mesh sphere = sphere_with_exact_normals(24, 48);
  const Topology topo = build_topology(sphere);
  const glm::dvec3 eye(1.2, 2.0, 3.5);
  const auto segments = extract_feature_lines(sphere, topo, camera_looking_from(eye, Projection::perspective),
                                              smooth_contours_only());
  ASSERT_FALSE(segments.empty());
  double length = 0;
  for (const FeatureEdge& s : segments) {
    EXPECT_NEAR(glm::dot(s.a, eye), 1.0, 1e-5);
    EXPECT_NEAR(glm::dot(s.b, eye), 1.0, 1e-5);
    length += glm::length(s.b - s.a);
  }
  // The chords lie inside the sphere, a bit inside the true circle of radius sqrt(1 - 1/|e|^2).
  const double circle = 2 * kPi * std::sqrt(1.0 - 1.0 / glm::dot(eye, eye));
  EXPECT_LT(length, circle);
  EXPECT_GT(length, 0.97 * circle);
  EXPECT_EQ(loops_of(segments).first, 1);
}

TEST(SmoothContours, ComputedNormalsWhenTheMeshHasNone) {
  const int rings = 24, segments_around = 48;
  const Mesh sphere = make_uv_sphere({0, 0, 0}, 1.0, rings, segments_around);
  ASSERT_FALSE(sphere.has_normals());
  const Topology topo = build_topology(sphere);
  const glm::dvec3 d = glm::normalize(glm::dvec3(-0.4, 0.3, 1.0));
  const auto segments = extract_feature_lines(sphere, topo, camera_looking_from(5.0 * d, Projection::orthographic),
                                              smooth_contours_only());
  ASSERT_FALSE(segments.empty());
  // Averaged normals are within a face's angular size of the radius.
  const double bound = std::sin(std::max(kPi / rings, 2 * kPi / segments_around));
  for (const FeatureEdge& s : segments) {
    EXPECT_EQ(s.edge, kNoEdge);  // a smooth sphere has no hard edge to fall back on
    EXPECT_LT(std::abs(glm::dot(s.a, d)), bound);
    EXPECT_LT(std::abs(glm::dot(s.b, d)), bound);
  }
  const auto [loops, degree_two] = loops_of(segments);
  EXPECT_EQ(loops, 1);
  EXPECT_TRUE(degree_two);
}

TEST(SmoothContours, HardEdgesKeepTheMeshContour) {
  // A cube's normals split at every edge: n.v is constant on each face, so the contour runs
  // along the edges, as in mesh mode: the hexagon from a corner view.
  const Mesh cube = make_box({0, 0, 0}, {1, 1, 1});
  const Topology topo = build_topology(cube);
  const glm::dvec3 c(0.5);
  for (const Projection projection : {Projection::perspective, Projection::orthographic}) {
    Camera intrinsics;
    intrinsics.projection = projection;
    const Camera cam = look_at(c + glm::dvec3(3.0), c, {0, 1, 0}, intrinsics);
    ExtractOptions mesh_mode = smooth_contours_only();
    mesh_mode.contours = ContourMode::mesh;
    const auto expected = extract_feature_lines(cube, topo, cam, mesh_mode);
    const auto got = extract_feature_lines(cube, topo, cam, smooth_contours_only());
    ASSERT_EQ(expected.size(), 6u);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].edge, expected[i].edge);
  }
}

TEST(SmoothContours, StableAndOnlyWhenAsked) {
  const Mesh torus = make_torus(1.0, 0.4, 48, 24);
  const Topology topo = build_topology(torus);
  const Camera cam = camera_looking_from({0.5, 2.5, 3.0}, Projection::perspective);
  const auto first = extract_feature_lines(torus, topo, cam, smooth_contours_only());
  const auto second = extract_feature_lines(torus, topo, cam, smooth_contours_only());
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].a, second[i].a);
    EXPECT_EQ(first[i].b, second[i].b);
    EXPECT_EQ(first[i].faces, second[i].faces);
  }
  // On a closed smooth surface the zero set closes: every endpoint joins two segments.
  EXPECT_TRUE(loops_of(first).second);
  ExtractOptions no_contours = smooth_contours_only();
  no_contours.types = LineTypeSet{}.add(LineType::border);
  EXPECT_TRUE(extract_feature_lines(torus, topo, cam, no_contours).empty());
}

}  // namespace
}  // namespace lw
