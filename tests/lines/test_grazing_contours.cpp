// Self-occlusion along grazing contours: a ray leaving a contour edge in the plane of an
// edge-on face next to it must not be stopped by the far edge of the following face, which in
// exact terms it passes over (issue #4: "no visible contour reported hidden by its own
// neighbours"). Embree alone, in float, hid a contour edge in 30 of these 40 views of the
// level-7 sphere (175 px in all), 3 at level 6 and 2 at level 5.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace lw
