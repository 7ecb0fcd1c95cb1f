// Intersection lines: analytic lengths, closed loops, a brute-force reference, determinism,
// and speed on a large clean mesh.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include "geometry/primitives.h"
#include "lines/extract.h"
#include "lines/line_types.h"

namespace lw {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Key = std::tuple<double, double, double>;
Key key(const glm::dvec3& p) { return {p.x, p.y, p.z}; }

// Curves formed by segments joined at exactly equal endpoints.
struct Curves {
  double length = 0;
  int components = 0;
  int odd_vertices = 0;   // curve ends (0 when every curve closes)
  bool all_degree_two = false;
};

Curves curves_of(const std::vector<FeatureEdge>& segments) {
  Curves c;
  std::map<Key, std::vector<Key>> adjacent;
  for (const FeatureEdge& s : segments) {
    c.length += glm::length(s.b - s.a);
    adjacent[key(s.a)].push_back(key(s.b));
    adjacent[key(s.b)].push_back(key(s.a));
  }
  c.all_degree_two = !adjacent.empty();
  for (const auto& [p, around] : adjacent) {
    c.all_degree_two &= around.size() == 2;
    c.odd_vertices += int(around.size() % 2);
  }
  std::set<Key> seen;
  for (const auto& [start, around] : adjacent) {
    if (!seen.insert(start).second) continue;
    ++c.components;
    std::vector<Key> stack{start};
    while (!stack.empty()) {
      const Key p = stack.back();
      stack.pop_back();
      for (const Key& q : adjacent[p])
        if (seen.insert(q).second) stack.push_back(q);
    }
  }
  return c;
}

std::vector<FeatureEdge> intersections(const Mesh& mesh) { return find_intersection_lines(mesh, build_topology(mesh)); }

Mesh two_boxes() {
  Mesh m = make_box({0, 0, 0}, {1, 1, 1});
  append_mesh(m, make_box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  return m;
}

// Rotation about the x axis through `pivot`.
glm::dmat4 rotate_x_about(double radians, const glm::dvec3& pivot) {
  const double c = std::cos(radians), s = std::sin(radians);
  glm::dmat4 r(1.0);
  r[1][1] = c;
  r[1][2] = s;
  r[2][1] = -s;
  r[2][2] = c;
  glm::dmat4 to(1.0), back(1.0);
  to[3] = glm::dvec4(-pivot, 1.0);
  back[3] = glm::dvec4(pivot, 1.0);
  return back * r * to;
}

// Brute-force reference in plain doubles for meshes in general position: the total length of
// the crossings of all face pairs that share no vertex.
double reference_length(const Mesh& mesh) {
  const auto crossing = [&](std::uint32_t f, std::uint32_t g, glm::dvec3 out[2]) {
    const glm::dvec3 n = glm::cross(mesh.corner(f, 1) - mesh.corner(f, 0), mesh.corner(f, 2) - mesh.corner(f, 0));
    double d[3];
    for (int k = 0; k < 3; ++k) d[k] = glm::dot(n, mesh.corner(g, k) - mesh.corner(f, 0));
    int n_out = 0;
    for (int k = 0; k < 3; ++k) {
      const int j = (k + 1) % 3;
      if ((d[k] < 0) != (d[j] < 0) && n_out < 2)
        out[n_out++] = mesh.corner(g, k) + d[k] / (d[k] - d[j]) * (mesh.corner(g, j) - mesh.corner(g, k));
    }
    return n_out == 2;
  };
  double total = 0;
  for (std::uint32_t f = 0; f < mesh.triangle_count(); ++f)
    for (std::uint32_t g = f + 1; g < mesh.triangle_count(); ++g) {
      bool shared = false;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) shared |= mesh.triangles[f][i] == mesh.triangles[g][j];
      if (shared) continue;
      glm::dvec3 sg[2], sf[2];
      if (!crossing(f, g, sg) || !crossing(g, f, sf)) continue;  // g's chord on f's plane, f's on g's
      const glm::dvec3 dir = glm::normalize(sg[1] - sg[0]);
      const double g0 = glm::dot(sg[0], dir), g1 = glm::dot(sg[1], dir);
      const double f0 = glm::dot(sf[0], dir), f1 = glm::dot(sf[1], dir);
      const double lo = std::max(std::min(g0, g1), std::min(f0, f1));
      const double hi = std::min(std::max(g0, g1), std::max(f0, f1));
      if (hi > lo) total += hi - lo;
    }
  return total;
}

// Is p on triangle f (within tol of its plane and inside its edges)?
bool on_face(const Mesh& mesh, std::uint32_t f, const glm::dvec3& p, double tol) {
  const glm::dvec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
  const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
  if (std::abs(glm::dot(p - a, n)) > tol) return false;
  const glm::dvec3 corners[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 e = corners[(k + 1) % 3] - corners[k];
    if (glm::dot(glm::cross(e, p - corners[k]), n) < -tol * glm::length(e)) return false;
  }
  return true;
}

void expect_segments_on_their_faces(const Mesh& mesh, const std::vector<FeatureEdge>& segments) {
  for (const FeatureEdge& s : segments) {
    EXPECT_EQ(s.type, LineType::intersection);
    EXPECT_EQ(s.edge, kNoEdge);
    ASSERT_LT(s.faces[0], s.faces[1]);
    ASSERT_LT(s.faces[1], mesh.triangle_count());
    for (const std::uint32_t f : s.faces) {
      EXPECT_TRUE(on_face(mesh, f, s.a, 1e-6)) << "face " << f;
      EXPECT_TRUE(on_face(mesh, f, s.b, 1e-6)) << "face " << f;
    }
    EXPECT_GT(glm::length(s.b - s.a), 0.0);
  }
}

TEST(Intersections, OverlappingCubesMeetInOneClosedLoopOfLengthThree) {
  // Unit cube A and B = A + (0.5, 0.5, 0.5): on each of A's faces x = 1, y = 1, z = 1 the
  // boundary of B draws two segments of length 0.5 (along B's faces at 0.5): 6 x 0.5 = 3.
  const Mesh mesh = two_boxes();
  const auto segments = intersections(mesh);
  const Curves c = curves_of(segments);
  EXPECT_NEAR(c.length, 3.0, 1e-12);
  EXPECT_EQ(c.components, 1);
  EXPECT_TRUE(c.all_degree_two);  // the loop closes exactly
  expect_segments_on_their_faces(mesh, segments);
  for (const FeatureEdge& s : segments) {
    EXPECT_LT(s.faces[0], 12u);  // one face from each box
    EXPECT_GE(s.faces[1], 12u);
    // The hexagonal loop's vertices: every coordinate is 0.5 or 1.
    for (const glm::dvec3& p : {s.a, s.b})
      for (int d = 0; d < 3; ++d) EXPECT_TRUE(p[d] == 0.5 || p[d] == 1.0 || (p[d] > 0.5 && p[d] < 1.0));
  }
}

TEST(Intersections, TiltedPlaneCutsTheCubeInARectangle) {
  // A plane through the cube's centre tilted by theta about x: the section is a rectangle
  // 1 by 1/cos(theta), perimeter 2 + 2/cos(theta). The plane is open and non-closed.
  const double theta = 20.0 * kPi / 180.0;
  Mesh plane = make_plane(0.5, 0.5, 0.5, 3.0, 5);
  transform_mesh(plane, rotate_x_about(theta, {0.5, 0.5, 0.5}));
  Mesh mesh = make_box({0, 0, 0}, {1, 1, 1});
  append_mesh(mesh, plane);
  const auto segments = intersections(mesh);
  const Curves c = curves_of(segments);
  EXPECT_NEAR(c.length, 2.0 + 2.0 / std::cos(theta), 1e-5);  // plane vertices are floats
  EXPECT_NEAR(c.length, reference_length(mesh), 1e-9);
  EXPECT_EQ(c.components, 1);
  EXPECT_TRUE(c.all_degree_two);
  expect_segments_on_their_faces(mesh, segments);
}

TEST(Intersections, SpherePiercingABoxFaceDrawsACircle) {
  // As the teapot's spout pierces its body: an icosphere through the box's top face meets it
  // in a polygon close to the circle of radius sqrt(r^2 - h^2).
  const double r = 0.4, h = 0.05;
  Mesh mesh = make_box({0, 0, 0}, {1, 1, 1});
  append_mesh(mesh, make_icosphere({0.47, 0.52, 1.0 + h}, r, 3));
  const auto segments = intersections(mesh);
  const Curves c = curves_of(segments);
  const double circle = 2 * kPi * std::sqrt(r * r - h * h);
  EXPECT_NEAR(c.length, circle, 0.02 * circle);
  EXPECT_LT(c.length, circle);  // chords of the sphere's polygons are inside the circle
  EXPECT_NEAR(c.length, reference_length(mesh), 1e-9);
  EXPECT_EQ(c.components, 1);
  EXPECT_TRUE(c.all_degree_two);
  expect_segments_on_their_faces(mesh, segments);
}

// A sheet folded through itself: the plane grid's x runs along the curve (sin 2t, 0.8 sin t) in
// the xz-plane, t from -0.4 to pi + 0.4, which crosses itself at the origin (t = 0 and t = pi);
// y stays. One connected mesh whose two far-apart parts cross along the y axis, length 2.
Mesh folded_sheet() {
  Mesh sheet = make_plane(0, 0, 0, 2.0, 20);
  for (glm::vec3& p : sheet.positions) {
    const double t = -0.4 + (double(p.x) + 1.0) / 2.0 * (kPi + 0.8);
    p = glm::vec3(float(std::sin(2 * t)), p.y, float(0.8 * std::sin(t)));
  }
  return sheet;
}

TEST(Intersections, SheetFoldedThroughItselfWithinOneMesh) {
  const Mesh sheet = folded_sheet();
  const auto segments = intersections(sheet);
  const Curves c = curves_of(segments);
  EXPECT_NEAR(c.length, 2.0, 1e-6);
  EXPECT_NEAR(c.length, reference_length(sheet), 1e-9);
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.odd_vertices, 2);  // one open curve from border to border
  expect_segments_on_their_faces(sheet, segments);
  for (const FeatureEdge& s : segments) {
    EXPECT_NEAR(s.a.x, 0.0, 0.05);  // near the crossing of the polygonal curve
    EXPECT_NEAR(s.b.z, 0.0, 0.05);
  }
}

TEST(Intersections, FacesSharingOneVertexCanStillCross) {
  // T1 lies in z = 0; T2 shares its corner A = 0 and dips through T1's plane: they cross from
  // A to the midpoint of T2's far edge, (0.4, 0.4, 0), inside T1.
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.6f, 0.2f, -0.5f}, {0.2f, 0.6f, 0.5f}};
  mesh.triangles = {{0, 1, 2}, {0, 3, 4}};
  mesh.object_ids = {0, 0};
  mesh.material_ids = {0, 0};
  mesh.object_names = {"fold"};
  mesh.materials = {Material{}};
  const auto segments = intersections(mesh);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].a, glm::dvec3(0.0));
  EXPECT_NEAR(segments[0].b.x, 0.4, 1e-7);
  EXPECT_NEAR(segments[0].b.y, 0.4, 1e-7);
  EXPECT_EQ(segments[0].b.z, 0.0);
  EXPECT_EQ(segments[0].faces, (std::array<std::uint32_t, 2>{0, 1}));
}

TEST(Intersections, PiercingFinGivesTwoOpenSegmentsOfKnownLength) {
  // A quad in the plane y = 0.5 through the cube's -x and +x faces, z in [0.25, 0.75].
  Mesh mesh = make_box({0, 0, 0}, {1, 1, 1});
  Mesh fin;
  fin.positions = {{-0.5f, 0.5f, 0.25f}, {1.5f, 0.5f, 0.25f}, {1.5f, 0.5f, 0.75f}, {-0.5f, 0.5f, 0.75f}};
  fin.triangles = {{0, 1, 2}, {0, 2, 3}};
  fin.object_ids = {0, 0};
  fin.material_ids = {0, 0};
  fin.object_names = {"fin"};
  fin.materials = {Material{}};
  append_mesh(mesh, fin);
  const auto segments = intersections(mesh);
  const Curves c = curves_of(segments);
  EXPECT_NEAR(c.length, 1.0, 1e-12);
  EXPECT_EQ(c.components, 2);
  EXPECT_EQ(c.odd_vertices, 4);
  for (const FeatureEdge& s : segments) EXPECT_TRUE((s.a.x == 0 && s.b.x == 0) || (s.a.x == 1 && s.b.x == 1));
}

TEST(Intersections, BoxRestingOnABoxDrawsTheContactOutlineOnce) {
  // Touching faces: the coplanar contact draws nothing, the upper box's side faces meet the
  // lower top along the contact square (perimeter 2), each piece once.
  Mesh mesh = make_box({0, 0, 0}, {1, 1, 1});
  append_mesh(mesh, make_box({0.25, 1, 0.25}, {0.75, 2, 0.75}));
  const auto segments = intersections(mesh);
  const Curves c = curves_of(segments);
  EXPECT_NEAR(c.length, 2.0, 1e-12);
  EXPECT_EQ(c.components, 1);
  EXPECT_TRUE(c.all_degree_two);
  for (const FeatureEdge& s : segments) EXPECT_TRUE(s.a.y == 1 && s.b.y == 1);
}

TEST(Intersections, CleanMeshesHaveNone) {
  Mesh apart = make_box({0, 0, 0}, {1, 1, 1});
  append_mesh(apart, make_box({2, 0, 0}, {3, 1, 1}));
  for (const Mesh& mesh : {make_box({0, 0, 0}, {1, 1, 1}), make_uv_sphere({0, 0, 0}, 1, 24, 48),
                           make_icosphere({0, 0, 0}, 1, 3), make_torus(1.0, 0.3, 32, 16),
                           make_cylinder(1, 0, 1, 32, true), make_cylinder(1, 0, 1, 32, false),
                           make_plane(0, 0, 0, 1, 8), make_blob(20000, 7), apart})
    EXPECT_TRUE(intersections(mesh).empty()) << mesh.source;
}

TEST(Intersections, DoNotDependOnTriangleOrderOrObjectIds) {
  const Mesh mesh = two_boxes();
  const auto first = intersections(mesh);
  const auto again = intersections(mesh);
  ASSERT_EQ(first.size(), again.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].a, again[i].a);
    EXPECT_EQ(first[i].b, again[i].b);
    EXPECT_EQ(first[i].faces, again[i].faces);
  }
  Mesh reversed = mesh;
  std::reverse(reversed.triangles.begin(), reversed.triangles.end());
  set_single_object(reversed, "one", {1, 1, 1});  // within one object: the same curves
  const auto other = intersections(reversed);
  ASSERT_EQ(other.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(other[i].a, first[i].a);
    EXPECT_EQ(other[i].b, first[i].b);
  }
}

TEST(Intersections, ExtractAppendsThemLastWhenAsked) {
  const Mesh mesh = two_boxes();
  const Topology topo = build_topology(mesh);
  ExtractOptions options;
  const auto lines = extract_feature_lines(mesh, topo, Camera{}, options);
  const auto segments = find_intersection_lines(mesh, topo);
  ASSERT_GE(lines.size(), segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const FeatureEdge& fe = lines[lines.size() - segments.size() + i];
    EXPECT_EQ(fe.a, segments[i].a);
    EXPECT_EQ(fe.faces, segments[i].faces);
  }
  options.types = parse_line_types("contour,border,crease");
  for (const FeatureEdge& fe : extract_feature_lines(mesh, topo, Camera{}, options))
    EXPECT_NE(fe.type, LineType::intersection);
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

TEST(Intersections, MillionTriangleCleanBlobIsFast) {
  const Mesh blob = make_blob(1'000'000);
  ASSERT_GT(blob.triangle_count(), 900'000u);
  const Topology topo = build_topology(blob);
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  const auto segments = find_intersection_lines(blob, topo);
  const double cpu = process_cpu_seconds() - cpu_start;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("find_intersection_lines: %zu triangles, %.3f s wall, %.3f s cpu\n", blob.triangle_count(),
              wall, cpu);
  EXPECT_TRUE(segments.empty());
  // CPU time, not wall time: the build machine is shared. About 0.7 s here; the pairwise
  // narrow phase without the fan shortcut took twice that, and a quadratic path would take hours.
  EXPECT_LT(cpu, 3.0);
}

}  // namespace
}  // namespace lw
