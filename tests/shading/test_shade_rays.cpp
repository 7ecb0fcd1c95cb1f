// The primary rays shade_image really casts (ShadeStats), on scenes where the count is known.
// The images are at most 32 px a side, one tile, so no pixel's first sample is traced twice:
// every pixel's first sample is one ray, and the pixels on the image's edge (whose neighbours
// are missing, so they are never open background nor flat) trace their other samples too.
#include <gtest/gtest.h>

#include "geometry/primitives.h"
#include "geometry/ray_scene.h"
#include "shading/gbuffer.h"
#include "shading/shade.h"
#include "tests/shading/test_shade_scenes.h"

namespace lw {
namespace {

using shade_test::front_camera;
using shade_test::lit_sphere;

constexpr int kWidth = 32, kHeight = 24;
constexpr std::size_t kPixels = std::size_t(kWidth) * kHeight;
constexpr std::size_t kEdgePixels = 2 * kWidth + 2 * kHeight - 4;  // 108

// The front camera turned round: the sphere at the origin is behind it.
Camera camera_looking_away() {
  return look_at({0, 0, 5}, {0, 0, 10}, {0, 1, 0}, front_camera(kWidth, kHeight));
}

TEST(ShadeRays, AnEmptyViewCastsOneRayAPixelBesideTheImageEdge) {
  const Mesh sphere = lit_sphere(glm::vec3(0.7f, 0.4f, 0.3f), 12);
  const RayScene scene(sphere);
  ShadeOptions o;
  o.samples = 4;
  const ShadeResult shaded = shade_image_with_stats(sphere, scene, camera_looking_away(), o, sphere.corner_normals);
  for (const glm::vec4& p : shaded.image.pixels) ASSERT_EQ(p, glm::vec4(o.background, 1.0f));
  EXPECT_EQ(shaded.stats.primary_rays, kPixels + kEdgePixels * 3);  // 768 + 324 = 1092
  EXPECT_EQ(shaded.stats.reused_hits, 0u);
  EXPECT_EQ(shaded.stats.samples, kPixels * 4);

  // One ray per sample without hit reuse, and one sample is one ray.
  o.reuse_hits = false;
  EXPECT_EQ(shade_image_with_stats(sphere, scene, camera_looking_away(), o, sphere.corner_normals).stats.primary_rays,
            kPixels * 4);
  o.reuse_hits = true;
  o.samples = 1;
  EXPECT_EQ(shade_image_with_stats(sphere, scene, camera_looking_away(), o, sphere.corner_normals).stats.primary_rays,
            kPixels);
}

// A plane filling an orthographic view in flat style: one colour and one depth everywhere, so
// every pixel off the edge is flat and shaded once.
TEST(ShadeRays, AFlatColourCastsOneRayAPixelBesideTheImageEdge) {
  Mesh plane = make_plane(0.0, 0.0, 0.0, 20.0, 1);
  set_single_object(plane, "plane", glm::vec3(0.2f, 0.5f, 0.8f));
  const RayScene scene(plane);
  ShadeOptions o;
  o.style = ShadeStyle::flat;
  o.samples = 4;
  const ShadeResult shaded =
      shade_image_with_stats(plane, scene, front_camera(kWidth, kHeight, 2.0), o, shading_normals(plane, 30.0));
  for (const glm::vec4& p : shaded.image.pixels) ASSERT_EQ(p, shaded.image.pixels.front());
  EXPECT_NE(shaded.image.pixels.front(), glm::vec4(o.background, 1.0f));
  EXPECT_EQ(shaded.stats.primary_rays, kPixels + kEdgePixels * 3);
  EXPECT_EQ(shaded.stats.reused_hits, 0u);  // edge pixels lend nothing: they lack a neighbour
}

// Without shading once where flat, every pixel but open background takes all its samples, each
// a ray or a lent hit: rays + lent hits = samples - 3 x (open background pixels), with the open
// background pixels counted here from first samples traced one by one.
TEST(ShadeRays, RaysAndLentHitsAreEverySampleOfPixelsNotOpenBackground) {
  const Mesh sphere = lit_sphere(glm::vec3(0.7f, 0.4f, 0.3f), 24);
  const RayScene scene(sphere);
  const Camera camera = front_camera(kWidth, kWidth);  // the sphere fills three quarters of it
  ShadeOptions o;
  o.style = ShadeStyle::diffuse;
  o.samples = 4;
  o.shade_once_where_flat = false;
  const SampleContext context = make_sample_context(sphere, scene, camera, sphere.corner_normals);
  auto misses = [&](int x, int y) {
    const glm::dvec2 p = sample_position(x, y, 0, o.samples, o.seed);
    return !trace_sample(context, p.x, p.y, false).hit;
  };
  std::size_t open_background = 0;
  for (int y = 1; y + 1 < kWidth; ++y)
    for (int x = 1; x + 1 < kWidth; ++x) {
      bool all = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) all = all && misses(x + dx, y + dy);
      open_background += all;
    }
  const std::size_t pixels = std::size_t(kWidth) * kWidth;
  ASSERT_GT(open_background, 0u);
  ASSERT_LT(open_background, pixels / 2);
  const ShadeResult shaded = shade_image_with_stats(sphere, scene, camera, o, sphere.corner_normals);
  EXPECT_EQ(shaded.stats.primary_rays + shaded.stats.reused_hits, pixels * 4 - open_background * 3);
  EXPECT_GT(shaded.stats.reused_hits, pixels / 4);  // the sphere's inside lends its hits
}

}  // namespace
}  // namespace lw
