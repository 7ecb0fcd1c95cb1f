// Auto-framing centres the projected drawing: equal margins left and right, top and bottom,
// within 2% of the image, the tighter side at the asked margin, for perspective and
// orthographic views of meshes of several aspects (issue 17: the teapot had 326 px left and
// 78 px right).
#include <gtest/gtest.h>

#include <algorithm>

#include "geometry/camera.h"
#include "geometry/primitives.h"

namespace lw {
namespace {

struct Margins {
  double left = 0, right = 0, top = 0, bottom = 0;
};

Margins margins_of(const Mesh& mesh, const Camera& camera) {
  const Projector projector(camera);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const glm::vec3& p : mesh.positions) {
    const ImagePoint q = projector.project(glm::dvec3(p));
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  }
  return {x0, camera.width - x1, y0, camera.height - y1};
}

// An L of two boxes: most of its volume on one side and deep, so perspective projects that
// side larger, as a teapot's spout and handle do.
Mesh l_shape(double length, double height) {
  Mesh m = make_box({-length, 0, -0.5}, {length, 0.4, 0.5});
  append_mesh(m, make_box({length - 0.6, 0, -2.5}, {length, height, 0.5}));
  return m;
}

struct FramingCase {
  const char* name;
  Mesh mesh;
};

std::vector<FramingCase> framing_meshes() {
  std::vector<FramingCase> cases;
  cases.push_back({"wide L", l_shape(3.0, 1.0)});
  cases.push_back({"tall L", l_shape(0.8, 4.0)});
  Mesh tilted = make_box({-0.3, -2.0, -0.3}, {0.3, 2.0, 0.3});
  append_mesh(tilted, make_uv_sphere({1.5, 1.8, 1.0}, 0.6, 12, 24));
  cases.push_back({"post and ball", tilted});
  cases.push_back({"torus", make_torus(1.5, 0.4, 32, 16)});
  return cases;
}

TEST(Framing, AutoFramingCentresTheProjectedDrawing) {
  for (const FramingCase& c : framing_meshes())
    for (const Projection projection : {Projection::perspective, Projection::orthographic})
      for (const ViewAngles view : {named_view("iso"), named_view("front"), ViewAngles{30, 15}, ViewAngles{-120, 40}})
        for (const auto& [width, height] : {std::pair{800, 600}, std::pair{600, 800}, std::pair{1000, 400}}) {
          Camera intrinsics;
          intrinsics.projection = projection;
          intrinsics.fov_y_degrees = 30.0;
          intrinsics.width = width;
          intrinsics.height = height;
          const double margin = 0.05;
          const Camera camera = frame_points(c.mesh.positions, view, intrinsics, margin);
          const Margins m = margins_of(c.mesh, camera);
          const std::string what = std::string(c.name) + (projection == Projection::perspective ? " perspective" : " ortho") +
                                   " az " + std::to_string(view.azimuth_degrees) + " el " +
                                   std::to_string(view.elevation_degrees) + " " + std::to_string(width) + "x" +
                                   std::to_string(height);
          EXPECT_NEAR(m.left, m.right, 0.02 * width) << what;
          EXPECT_NEAR(m.top, m.bottom, 0.02 * height) << what;
          // Everything inside, and the tighter side at the margin (of the smaller image side,
          // per side, as frame_points documents, within a pixel).
          EXPECT_GE(std::min({m.left, m.right, m.top, m.bottom}), -0.5) << what;
          const double tight = std::min(std::min(m.left, m.right) / width, std::min(m.top, m.bottom) / height);
          EXPECT_NEAR(tight, margin, 0.01) << what;
        }
}

}  // namespace
}  // namespace lw
