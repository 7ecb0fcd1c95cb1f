#include <gtest/gtest.h>

#include <cmath>

#include "geometry/camera.h"
#include "geometry/error.h"
#include "geometry/primitives.h"

namespace lw {
namespace {

Camera intrinsics(Projection projection, int w = 640, int h = 480) {
  Camera c;
  c.projection = projection;
  c.width = w;
  c.height = h;
  c.fov_y_degrees = 40;
  c.ortho_height = 3;
  return c;
}

class CameraProjection : public ::testing::TestWithParam<Projection> {};

TEST_P(CameraProjection, ProjectUnprojectRoundTrip) {
  const Camera cam = look_at({3, 2, 5}, {0, 0.5, 0}, {0, 1, 0}, intrinsics(GetParam()));
  for (const glm::dvec3 p : {glm::dvec3(0, 0, 0), glm::dvec3(0.3, -0.2, 0.9), glm::dvec3(-1, 1, -1)}) {
    const ImagePoint ip = project(cam, p);
    const glm::dvec3 back = unproject(cam, ip.x, ip.y, ip.depth);
    EXPECT_NEAR(glm::length(back - p), 0.0, 1e-9);
  }
}

TEST_P(CameraProjection, RayThroughProjectedPointPassesThroughIt) {
  const Camera cam = look_at({3, 2, 5}, {0, 0.5, 0}, {0, 1, 0}, intrinsics(GetParam()));
  const glm::dvec3 p(0.4, 0.1, -0.3);
  const ImagePoint ip = project(cam, p);
  const Ray ray = camera_ray(cam, ip.x, ip.y);
  EXPECT_NEAR(glm::length(glm::cross(p - ray.origin, ray.direction)), 0.0, 1e-9);
  EXPECT_NEAR(glm::length(ray.direction), 1.0, 1e-12);
}

// The clipped ray's ends lie on the near and far planes (distances along the view axis),
// whatever the pixel: the corners' rays are longer than the centre's.
TEST_P(CameraProjection, ClippedRayEndsOnTheNearAndFarPlanes) {
  Camera cam = look_at({3, 2, 5}, {0, 0.5, 0}, {0, 1, 0}, intrinsics(GetParam()));
  cam.near_plane = 0.5;
  cam.far_plane = 20.0;
  const Projector projector(cam);
  for (const glm::dvec2 px : {glm::dvec2(0, 0), glm::dvec2(320, 240), glm::dvec2(639.9, 3.2)}) {
    const Ray r = projector.clipped_ray(px.x, px.y);
    const double near_depth = project(cam, r.origin + r.tmin * r.direction).depth;
    const double far_depth = project(cam, r.origin + r.tmax * r.direction).depth;
    const double origin_depth = GetParam() == Projection::perspective ? 0.0 : project(cam, r.origin).depth;
    EXPECT_NEAR(near_depth - origin_depth, 0.5, 1e-9);
    EXPECT_NEAR(far_depth - origin_depth, 20.0, 1e-9);
    const ImagePoint through = project(cam, r.origin + 3.0 * r.direction);
    EXPECT_NEAR(through.x, px.x, 1e-9);
    EXPECT_NEAR(through.y, px.y, 1e-9);
  }
}

TEST_P(CameraProjection, TargetProjectsToImageCentreAndTopIsRowZero) {
  const Camera cam = look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, intrinsics(GetParam()));
  const ImagePoint centre = project(cam, {0, 0, 0});
  EXPECT_NEAR(centre.x, 320.0, 1e-9);
  EXPECT_NEAR(centre.y, 240.0, 1e-9);
  EXPECT_NEAR(centre.depth, 5.0, 1e-12);
  EXPECT_LT(project(cam, {0, 1, 0}).y, 240.0);  // world up is image up: smaller row
  EXPECT_GT(project(cam, {1, 0, 0}).x, 320.0);  // world +X is to the right seen from +Z
}

TEST_P(CameraProjection, FramingFitsEveryVertexInsideTheMargin) {
  const Mesh sphere = make_uv_sphere({2, -1, 0.5}, 0.7, 16, 32);
  for (const char* view : {"front", "back", "left", "right", "top", "bottom", "iso"}) {
    const Camera cam = frame_points(sphere.positions, named_view(view), intrinsics(GetParam()), 0.1);
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    for (const glm::vec3& p : sphere.positions) {
      const ImagePoint ip = project(cam, glm::dvec3(p));
      EXPECT_GT(ip.depth, cam.near_plane) << view;
      EXPECT_LT(ip.depth, cam.far_plane) << view;
      xmin = std::min(xmin, ip.x), xmax = std::max(xmax, ip.x);
      ymin = std::min(ymin, ip.y), ymax = std::max(ymax, ip.y);
    }
    // Inside the frame with a 10% margin of each side, and touching it on one axis.
    EXPECT_GE(xmin, 0.1 * 640 - 1e-6) << view;
    EXPECT_LE(xmax, 0.9 * 640 + 1e-6) << view;
    EXPECT_GE(ymin, 0.1 * 480 - 1e-6) << view;
    EXPECT_LE(ymax, 0.9 * 480 + 1e-6) << view;
    EXPECT_TRUE(std::abs(ymin - 48) < 2.0 || std::abs(xmin - 64) < 2.0) << view << " " << xmin << " " << ymin;
  }
}

INSTANTIATE_TEST_SUITE_P(BothProjections, CameraProjection,
                         ::testing::Values(Projection::perspective, Projection::orthographic));

TEST(Camera, NamedViewsLookFromTheirSide) {
  const Mesh box = make_box({-1, -1, -1}, {1, 1, 1});
  const Camera base = intrinsics(Projection::perspective);
  EXPECT_GT(camera_eye(frame_points(box.positions, named_view("front"), base)).z, 1.0);
  EXPECT_LT(camera_eye(frame_points(box.positions, named_view("back"), base)).z, -1.0);
  EXPECT_GT(camera_eye(frame_points(box.positions, named_view("right"), base)).x, 1.0);
  EXPECT_LT(camera_eye(frame_points(box.positions, named_view("left"), base)).x, -1.0);
  EXPECT_GT(camera_eye(frame_points(box.positions, named_view("top"), base)).y, 1.0);
  EXPECT_LT(camera_eye(frame_points(box.positions, named_view("bottom"), base)).y, -1.0);
  const Camera top = frame_points(box.positions, named_view("top"), base);
  EXPECT_LT(project(top, {0, 0, -1}).y, project(top, {0, 0, 1}).y);  // the back is up in a top view
  EXPECT_THROW(named_view("sideways"), InputError);
}

TEST(Camera, ClipMatrixMapsNearAndFarToUnitDepth) {
  Camera cam = look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, intrinsics(Projection::perspective));
  cam.near_plane = 1;
  cam.far_plane = 10;
  const glm::dmat4 clip = clip_from_camera(cam);
  const glm::dvec4 n = clip * glm::dvec4(0, 0, -1, 1), f = clip * glm::dvec4(0, 0, -10, 1);
  EXPECT_NEAR(n.z / n.w, -1.0, 1e-12);
  EXPECT_NEAR(f.z / f.w, 1.0, 1e-12);
  // The GL projection agrees with project(): same pixel for a point off the axis.
  const glm::dvec3 p(0.5, 0.25, -1);
  const glm::dvec4 c = clip * glm::dvec4(p - glm::dvec3(0, 0, 5), 1.0);
  const ImagePoint ip = project(cam, p);
  EXPECT_NEAR((c.x / c.w + 1) * 0.5 * cam.width, ip.x, 1e-9);
  EXPECT_NEAR((1 - c.y / c.w) * 0.5 * cam.height, ip.y, 1e-9);
}

}  // namespace
}  // namespace lw
