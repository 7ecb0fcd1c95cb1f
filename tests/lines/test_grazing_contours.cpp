// Self-occlusion along grazing contours: a ray leaving a contour edge in the plane of an
// edge-on face next to it must not be stopped by the far edge of the following face, which in
// exact terms it passes over (issue #4: "no visible contour reported hidden by its own
// neighbours"). Embree alone, in float, hid a contour edge in 30 of these 40 views of the
// level-7 sphere (175 px in all), 3 at level 6 and 2 at level 5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/primitives.h"
#include "lines/visibility.h"
#include "test_visibility_support.h"

namespace lw {
namespace {

Camera sphere_view(const glm::dvec3& eye, double scale) {
  Camera camera;
  camera.fov_y_degrees = 36;
  camera.width = camera.height = 2048;
  camera.near_plane = 0.01 * scale;
  camera.far_plane = 1000.0 * scale;
  return look_at(eye * scale, {0, 0, 0}, {0, 1, 0}, camera);
}

// 40 directions spread over the sphere (a Fibonacci lattice), plus the one first reported.
std::vector<glm::dvec3> view_directions() {
  std::vector<glm::dvec3> eyes = {glm::dvec3(0.3, 3.2, 1.0)};
  for (int i = 0; i < 40; ++i) {
    const double z = -0.95 + 1.9 * (i + 0.5) / 40.0, phi = 2.399963229728653 * i;
    const double r = std::sqrt(1 - z * z);
    eyes.push_back(glm::dvec3(3.35 * r * std::cos(phi), 3.35 * z, 3.35 * r * std::sin(phi)));
  }
  return eyes;
}

// A convex mesh hides none of its own contour, from anywhere, exactly (no cleanup), at any
// scale; and the contour drawn is the sphere's outline, a circle of known image radius.
TEST(GrazingContours, ConvexSphereShowsItsWholeContourFromEveryDirection) {
  for (int level : {5, 6, 7}) {
    for (double scale : level == 6 ? std::vector<double>{1e-3, 1.0, 1e3} : std::vector<double>{1.0}) {
      Mesh sphere = make_icosphere({0, 0, 0}, 1.0, level);
      for (glm::vec3& p : sphere.positions) p *= float(scale);
      const Topology topology = build_topology(sphere);
      const RayScene scene(sphere);
      for (const glm::dvec3& eye : view_directions()) {
        const Camera camera = sphere_view(eye, scale);
        const auto features = testing::test_features(sphere, topology, camera);
        VisibilityOptions o;
        o.cleanup = false;
        o.max_qi = 100;
        const VisibilityResult r =
            resolve_visibility(sphere, topology, scene, camera, features.contours, features.occluders, o);
        EXPECT_EQ(r.stats.hidden_px_exact, 0.0) << "level " << level << " scale " << scale << " eye " << eye.x
                                                << "," << eye.y << "," << eye.z;
        for (const EdgePiece& piece : r.pieces) ASSERT_EQ(piece.qi, 0) << "level " << level;
        // The outline of a unit sphere seen from distance d: a circle of angular radius asin(1/d).
        const double d = glm::length(eye);
        const double radius_px = std::tan(std::asin(1.0 / d)) / std::tan(18.0 * std::numbers::pi / 180.0) * 1024.0;
        EXPECT_NEAR(r.stats.visible_px_exact / (2 * std::numbers::pi * radius_px), 1.0, 0.02) << "level " << level;
      }
    }
  }
}

// The exact check must not open cracks: lines whose visibility rays all pass, in exact terms,
// through the shared diagonal edge of a square plate in front of them (in float they hit one of
// its two triangles or the other, just off the edge) are hidden along their whole length. The
// lines are the 300 border edges of a strip behind the diagonal, so some rays land on each side.
TEST(GrazingContours, RaysThroughASharedEdgeStillMeetTheSurface) {
  constexpr int kSegments = 300;
  for (double scale : {1e-3, 1.0, 1e3}) {
    for (const glm::dvec3 eye : {glm::dvec3(0.3, 0.2, 5.0), glm::dvec3(-1.7, 0.9, 4.0), glm::dvec3(2.5, -2.0, 3.0)}) {
      const glm::dvec3 a(-1, -1, 1), b(1, 1, 1);  // the plate's diagonal
      Mesh mesh;
      const auto add = [&](const glm::dvec3& p) {
        mesh.positions.push_back(glm::vec3(p * scale));
        return std::uint32_t(mesh.positions.size() - 1);
      };
      const std::uint32_t p0 = add(a), p1 = add({1, -1, 1}), p2 = add(b), p3 = add({-1, 1, 1});
      mesh.triangles = {{p0, p1, p2}, {p0, p2, p3}};
      // The diagonal's central projection from the eye, pushed half as far again away: a strip
      // whose near border runs behind the diagonal.
      const auto behind = [&](double u) { return eye + 1.5 * (a + u * (b - a) - eye); };
      const glm::dvec3 across(0.3, -0.3, -0.5);
      std::vector<std::uint32_t> line, side;
      for (int k = 0; k <= kSegments; ++k) {
        const double u = 0.2 + 0.6 * k / kSegments;
        line.push_back(add(behind(u)));
        side.push_back(add(behind(u) + across));
      }
      for (int k = 0; k < kSegments; ++k) {
        mesh.triangles.push_back({line[k], line[k + 1], side[k]});
        mesh.triangles.push_back({line[k + 1], side[k + 1], side[k]});
      }
      const Topology topology = build_topology(mesh);
      const RayScene scene(mesh);
      Camera camera;
      camera.fov_y_degrees = 40;
      camera.width = camera.height = 1000;
      camera.near_plane = 0.01 * scale;
      camera.far_plane = 100.0 * scale;
      camera = look_at(eye * scale, {0, 0, 0}, {0, 1, 0}, camera);
      const auto features = testing::test_features(mesh, topology, camera);
      VisibilityOptions o;
      o.cleanup = false;
      o.max_qi = 5;
      o.verify_min_px = 0.5;  // three rays per piece
      const VisibilityResult r = resolve_visibility(mesh, topology, scene, camera, features.borders, features.occluders, o);
      std::vector<double> hidden(features.borders.size(), 0.0);
      std::vector<char> on_line(features.borders.size(), 0);
      const auto is_line_vertex = [&](const glm::dvec3& p) {
        return std::any_of(line.begin(), line.end(), [&](std::uint32_t v) { return glm::dvec3(mesh.positions[v]) == p; });
      };
      int lines_found = 0;
      for (std::size_t i = 0; i < features.borders.size(); ++i) {
        on_line[i] = is_line_vertex(features.borders[i].a) && is_line_vertex(features.borders[i].b);
        lines_found += on_line[i];
      }
      ASSERT_EQ(lines_found, kSegments);
      for (const EdgePiece& piece : r.pieces)
        if (on_line[piece.feature]) {
          EXPECT_GE(piece.qi, 1) << "scale " << scale << " eye " << eye.x << "," << eye.y << "," << eye.z;
          hidden[piece.feature] += piece.t1 - piece.t0;
        }
      for (std::size_t i = 0; i < features.borders.size(); ++i) {
        if (!on_line[i]) continue;
        EXPECT_NEAR(hidden[i], 1.0, 1e-9) << "scale " << scale << " feature " << i;
      }
    }
  }
}

}  // namespace
}  // namespace lw
