// Known answers for the shading styles: the pure per-pixel functions and shade_image on
// procedural scenes with analytic normals.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "geometry/error.h"
#include "geometry/ray_scene.h"
#include "shading/gbuffer.h"
#include "shading/shade.h"
#include "tests/shading/test_shade_scenes.h"

namespace lw {
namespace {

using shade_test::front_camera;
using shade_test::lit_sphere;

}  // namespace
}  // namespace lw
namespace lw {
namespace {
using shade_test::front_camera;
using shade_test::lit_sphere;

constexpr float kByte = 1.0f / 255.0f;

void expect_near_rgb(const glm::vec4& actual, const glm::vec3& expected, float tolerance, const char* what) {
  EXPECT_NEAR(actual.r, expected.r, tolerance) << what;
  EXPECT_NEAR(actual.g, expected.g, tolerance) << what;
  EXPECT_NEAR(actual.b, expected.b, tolerance) << what;
}

// ---- pure functions ----

TEST(ToonBand, HasExactlyLevelsValues) {
  for (int levels : {2, 3, 4, 7}) {
    std::set<float> values;
    for (int i = 0; i <= 1000; ++i) values.insert(toon_band(float(i) / 1000.0f, levels, 0.0f));
    ASSERT_EQ(int(values.size()), levels);
    EXPECT_EQ(*values.begin(), 0.0f);
    EXPECT_EQ(*values.rbegin(), 1.0f);
  }
  EXPECT_EQ(toon_band(0.49f, 2, 0.0f), 0.0f);
  EXPECT_EQ(toon_band(0.51f, 2, 0.0f), 1.0f);
  EXPECT_FLOAT_EQ(toon_band(0.5f, 3, 0.0f), 0.5f);  // middle band of three
}

TEST(ToonBand, SoftEdgesBlendOnlyNearBoundaries) {
  // Boundary at 0.25 of 4 levels, width 0.04: halfway at the boundary, hard outside.
  EXPECT_NEAR(toon_band(0.25f, 4, 0.04f), 0.5f / 3.0f, 1e-5f);
  EXPECT_FLOAT_EQ(toon_band(0.2f, 4, 0.04f), 0.0f);
  EXPECT_FLOAT_EQ(toon_band(0.3f, 4, 0.04f), 1.0f / 3.0f);
  const float inside = toon_band(0.24f, 4, 0.04f);
  EXPECT_GT(inside, 0.0f);
  EXPECT_LT(inside, 0.5f / 3.0f);
}

TEST(ToonColor, SpecularBandIsTheHighlightColour) {
  ToonParams p;
  const glm::vec3 n(0, 0, 1), v(0, 0, 1), kd(0.5f, 0.2f, 0.1f);
  expect_near_rgb(glm::vec4(toon_color(kd, n, n, v, 1.0f, 0.2f, p), 1), p.specular_color, 1e-6f, "highlight");
  p.specular = false;
  expect_near_rgb(glm::vec4(toon_color(kd, n, n, v, 1.0f, 0.2f, p), 1), kd, 1e-6f, "full band");
  // In shadow: the darkest band, ambient only, and no highlight even with specular on.
  p.specular = true;
  expect_near_rgb(glm::vec4(toon_color(kd, n, n, v, 0.0f, 0.2f, p), 1), kd * 0.2f, 1e-6f, "shadow");
}

TEST(ToonColor, SpecularCutoffIsTheRootOfTheBandsLowerEdge) {
  ToonParams p;
  p.shininess = 40.0f;
  p.specular_threshold = 0.9f;
  p.edge_width = 0.04f;
  const float lower = p.specular_threshold - 0.5f * p.edge_width;
  const float cutoff = toon_specular_cutoff(p);
  EXPECT_LT(std::pow(cutoff, p.shininess), lower);
  EXPECT_NEAR(cutoff, std::pow(lower, 1.0f / p.shininess), 1e-4f);
  p.specular = false;
  EXPECT_EQ(toon_specular_cutoff(p), 0.0f);
}

TEST(ToonColor, PrecomputedCutoffGivesTheSameColoursForInterleavedLooks) {
  // Two looks shaded alternately, as two objects in one image are: each keeps its own highlight.
  ToonParams tight, broad;
  tight.shininess = 200.0f;
  broad.shininess = 4.0f;
  broad.edge_width = 0.1f;
  const float tight_cut = toon_specular_cutoff(tight), broad_cut = toon_specular_cutoff(broad);
  const glm::vec3 kd(0.3f, 0.5f, 0.7f), l(0, 0, 1), v(0, 0, 1);
  int highlighted_broad = 0, highlighted_tight = 0;
  for (int i = 0; i <= 200; ++i) {
    const float a = 0.5f * float(i) / 200.0f;  // angle from the half vector, radians
    const glm::vec3 n(std::sin(a), 0.0f, std::cos(a));
    for (const auto& [p, cut] : {std::pair{tight, tight_cut}, std::pair{broad, broad_cut}}) {
      const glm::vec3 direct = toon_color(kd, n, l, v, 1.0f, 0.2f, p);
      const glm::vec3 cached = toon_color(kd, n, l, v, 1.0f, 0.2f, p, cut);
      expect_near_rgb(glm::vec4(cached, 1), direct, 0.0f, "same colour");
      const bool white = direct == p.specular_color;
      (p.shininess > 100.0f ? highlighted_tight : highlighted_broad) += white ? 1 : 0;
    }
  }
  // The broad highlight covers more angles than the tight one, and both exist.
  EXPECT_GT(highlighted_tight, 0);
  EXPECT_GT(highlighted_broad, highlighted_tight);
}

TEST(Gooch, TonesFollowThePaper) {
  GoochParams p;  // the 1998 paper's figure: b = y = 0.4, alpha = 0.2, beta = 0.6
  p.cool = {0.0f, 0.0f, 0.4f};
  p.warm = {0.4f, 0.4f, 0.0f};
  p.alpha = 0.2f;
  p.beta = 0.6f;
  const glm::vec3 kd(1.0f, 0.0f, 0.0f);
  const GoochTones t = gooch_tones(kd, p);
  expect_near_rgb(glm::vec4(t.cool, 1), {0.2f, 0.0f, 0.4f}, 1e-6f, "cool = (0,0,b) + alpha kd");
  expect_near_rgb(glm::vec4(t.warm, 1), {1.0f, 0.4f, 0.0f}, 1e-6f, "warm = (y,y,0) + beta kd");
  GoochParams no_spec = p;
  no_spec.specular = 0;
  const glm::vec3 l(0, 0, 1), v(0, 0, 1);
  expect_near_rgb(glm::vec4(gooch_color(l, l, v, kd, no_spec), 1), t.warm, 1e-6f, "facing the light");
  expect_near_rgb(glm::vec4(gooch_color(-l, l, v, kd, no_spec), 1), t.cool, 1e-6f, "facing away");
  expect_near_rgb(glm::vec4(gooch_color(glm::vec3(1, 0, 0), l, v, kd, no_spec), 1), 0.5f * (t.cool + t.warm),
                  1e-6f, "perpendicular");
}

TEST(HatchBlend, MatchesTheReportsTable) {
  const std::array<float, 6> h{0.9f, 0.75f, 0.6f, 0.45f, 0.3f, 0.15f};
  struct Row {
    float intensity, expected;
  };
  // f = 6 (intensity - i/6); mix(a, b, f) = a (1 - f) + b f, threshold by threshold.
  const Row table[] = {
      {0.0f, h[5]},                      {1.0f / 12, 0.5f * (h[5] + h[4])},
      {1.0f / 6, h[4]},                  {0.25f, 0.5f * (h[4] + h[3])},
      {2.0f / 6, h[3]},                  {0.5f, h[2]},
      {7.0f / 12, 0.5f * (h[2] + h[1])}, {4.0f / 6, h[1]},
      {0.75f, 0.5f * (h[1] + h[0])},     {5.0f / 6, h[0]},
      {11.0f / 12, 0.5f * (h[0] + 1.0f)}, {1.0f, 1.0f},
      {-0.5f, h[5]},                     {1.5f, 1.0f},  // clamped
  };
  for (const Row& r : table) EXPECT_NEAR(hatch_blend(r.intensity, h), r.expected, 1e-5f) << r.intensity;
  EXPECT_FLOAT_EQ(hatch_f(0.5f, 2.0f, 1.0f / 6.0f), 1.0f);
}

TEST(Pixelate, EquationEightSnapsToTheTopLeftCorner) {
  const glm::vec2 s = pixel_snap({13.7f, 5.2f}, 4.0f);
  EXPECT_FLOAT_EQ(s.x, 12.0f);
  EXPECT_FLOAT_EQ(s.y, 4.0f);
  const glm::vec2 t = pixelate_texcoord({0.3f, 0.71f}, {64.0f, 64.0f}, 8.0f);
  EXPECT_FLOAT_EQ(t.x, 16.0f / 64.0f);
  EXPECT_FLOAT_EQ(t.y, 40.0f / 64.0f);
}

Image noise_image(int w, int h) {
  Image image(w, h);
  std::uint32_t state = 12345;
  for (glm::vec4& p : image.pixels) {
    auto next = [&] {
      state = state * 1664525u + 1013904223u;
      return float(state >> 8) / 16777216.0f;
    };
    const float a = 0.5f + 0.5f * next();
    p = glm::vec4(next() * a, next() * a, next() * a, a);
  }
  return image;
}

TEST(Pixelate, EveryBlockIsUniformAndEqualsItsTopLeftSample) {
  const Image original = noise_image(50, 37);  // sizes not multiples of the block
  Image image = original;
  pixelate_image(image, 8, PixelateMode::top_left, 0);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      ASSERT_EQ(image.at(x, y), original.at(x / 8 * 8, y / 8 * 8)) << x << "," << y;
}

TEST(Pixelate, AverageModeTakesTheBlockMean) {
  const Image original = noise_image(20, 12);
  Image image = original;
  pixelate_image(image, 8, PixelateMode::average, 0);
  glm::vec4 sum(0.0f);  // the partial block at the right edge: x 16..19, y 8..11
  for (int y = 8; y < 12; ++y)
    for (int x = 16; x < 20; ++x) sum += original.at(x, y);
  for (int y = 8; y < 12; ++y)
    for (int x = 16; x < 20; ++x)
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(image.at(x, y)[c], sum[c] / 16.0f, 1e-6f);
}

TEST(Pixelate, PaletteLimitsTheColours) {
  Image image = noise_image(64, 64);
  pixelate_image(image, 4, PixelateMode::average, 5);
  std::set<std::array<float, 3>> straight;
  for (const glm::vec4& p : image.pixels) {
    const glm::vec3 c = glm::vec3(p) / p.a;
    straight.insert({std::round(c.r * 1e4f), std::round(c.g * 1e4f), std::round(c.b * 1e4f)});
  }
  EXPECT_LE(straight.size(), 5u);
  EXPECT_GE(straight.size(), 4u);  // noise has plenty of colours to split
}

TEST(Palette, ObjectsGetDistinctColours) {
  EXPECT_NE(palette_color(0), palette_color(1));
  EXPECT_EQ(palette_color(0), palette_color(10));
  for (std::uint32_t i = 0; i < 10; ++i) {
    const glm::vec3 c = palette_color(i);
    EXPECT_GT(std::max({c.r, c.g, c.b}), 0.2f);
    EXPECT_LE(std::max({c.r, c.g, c.b}), 1.0f);
  }
}

TEST(ShadeStyleName, RoundTripsAndRejectsUnknown) {
  for (ShadeStyle s : {ShadeStyle::toon, ShadeStyle::gooch, ShadeStyle::hatch, ShadeStyle::pixel,
                       ShadeStyle::flat, ShadeStyle::diffuse})
    EXPECT_EQ(parse_shade_style(shade_style_name(s)), s);
  EXPECT_THROW(parse_shade_style("cel"), InputError);
}

// ---- shade_image ----

TEST(ShadeImage, ToonSphereShowsExactlyNShades) {
  const glm::vec3 kd(0.7f, 0.4f, 0.3f);
  const Mesh sphere = lit_sphere(kd);
  const RayScene scene(sphere);
  const Camera camera = front_camera(160, 160);
  for (int levels : {3, 4, 5}) {
    ShadeOptions o;
    o.style = ShadeStyle::toon;
    o.toon.levels = levels;
    o.toon.specular = false;
    o.samples = 4;
    o.background = glm::vec3(0.0f);
    const Image image = shade_image(sphere, scene, camera, o);
    // Pixels whose 5x5 neighbourhood is one colour: band interiors, away from the anti-aliased
    // rim and band edges.
    std::map<std::array<int, 3>, int> counts;
    for (int y = 2; y < image.height - 2; ++y)
      for (int x = 2; x < image.width - 2; ++x) {
        const glm::vec4 c = image.at(x, y);
        if (c.a < 1.0f || c == glm::vec4(0, 0, 0, 1)) continue;
        bool uniform = true;
        for (int dy = -2; dy <= 2 && uniform; ++dy)
          for (int dx = -2; dx <= 2 && uniform; ++dx) uniform = image.at(x + dx, y + dy) == c;
        if (uniform) ++counts[{int(std::lround(c.r * 1e5f)), int(std::lround(c.g * 1e5f)), int(std::lround(c.b * 1e5f))}];
      }
    std::set<std::array<int, 3>> expected;
    for (int k = 0; k < levels; ++k) {
      const glm::vec3 e = kd * lit(float(k) / float(levels - 1), o.ambient);
      expected.insert({int(std::lround(e.r * 1e5f)), int(std::lround(e.g * 1e5f)), int(std::lround(e.b * 1e5f))});
    }
    std::set<std::array<int, 3>> seen;
    for (const auto& [color, count] : counts) seen.insert(color);
    EXPECT_EQ(seen, expected) << levels << " levels";
  }
}

TEST(ShadeImage, GoochFacingTheLightIsWarmAndAwayIsCool) {
  // An orthographic view of a plane facing the camera: every pixel has n = v = (0,0,1).
  Mesh plane = make_plane(0, 0, 0, 4.0, 2);
  const glm::vec3 kd(0.5f, 0.2f, 0.1f);
  set_single_object(plane, "plane", kd);
  const RayScene scene(plane);
  const Camera camera = front_camera(32, 32, 2.0);
  ShadeOptions o;
  o.style = ShadeStyle::gooch;
  o.gooch.specular = 0.2f;
  o.gooch.cool = {0.0f, 0.0f, 0.4f};  // b = y = 0.4, alpha = 0.2, beta = 0.6
  o.gooch.warm = {0.4f, 0.4f, 0.0f};
  o.gooch.alpha = 0.2f;
  o.gooch.beta = 0.6f;
  o.samples = 1;
  const GoochTones tones = gooch_tones(kd, o.gooch);
  const glm::vec3 k_warm = glm::vec3(0.4f, 0.4f, 0.0f) + 0.6f * kd;
  const glm::vec3 k_cool = glm::vec3(0.0f, 0.0f, 0.4f) + 0.2f * kd;
  expect_near_rgb(glm::vec4(tones.warm, 1), k_warm, 1e-6f, "k_warm");

  o.light_dir = {0, 0, 1};  // l = n: I = k_warm, highlight (n.h)^s = 1
  Image lit_image = shade_image(plane, scene, camera, o);
  expect_near_rgb(lit_image.at(16, 16), k_warm + glm::vec3(0.2f), kByte, "facing the light");
  o.light_dir = {0, 0, -1};  // l = -n: I = k_cool, no highlight
  Image dark_image = shade_image(plane, scene, camera, o);
  expect_near_rgb(dark_image.at(5, 20), k_cool, kByte, "facing away");

  // On a sphere the side towards the light is warmer (more red than blue) than the far side.
  const Mesh sphere = lit_sphere(kd);
  const RayScene sphere_scene(sphere);
  o.light_dir = {-1, 0, 0.3f};
  const Image s = shade_image(sphere, sphere_scene, front_camera(64, 64, 2.4), o);
  const glm::vec4 left = s.at(12, 32), right = s.at(52, 32);
  EXPECT_GT(left.r - left.b, 0.3f);
  EXPECT_LT(right.r - right.b, 0.0f);
}

TEST(ShadeImage, SupersampledEdgesHaveIntermediateValues) {
  Mesh box = make_box(glm::dvec3(-0.7), glm::dvec3(0.7));
  set_single_object(box, "box", glm::vec3(0.0f));
  const RayScene scene(box);
  Camera camera = front_camera(48, 48);
  camera = look_at(glm::dvec3(1.0, 0.6, 5.0), glm::dvec3(0.0), glm::dvec3(0.2, 1, 0), camera);  // slanted edges
  ShadeOptions o;
  o.style = ShadeStyle::flat;  // black box on white: edge pixels are pure coverage
  const auto count_intermediate = [&](int samples) {
    o.samples = samples;
    const Image image = shade_image(box, scene, camera, o);
    int n = 0;
    for (const glm::vec4& p : image.pixels) n += (p.r > 0.02f && p.r < 0.98f) ? 1 : 0;
    return n;
  };
  EXPECT_EQ(count_intermediate(1), 0);
  EXPECT_GT(count_intermediate(9), 40);
}

TEST(ShadeImage, IsDeterministicAndTransparentBackgroundIsPremultiplied) {
  const Mesh sphere = lit_sphere(glm::vec3(0.3f, 0.6f, 0.9f), 16);
  const RayScene scene(sphere);
  ShadeOptions o;
  o.transparent = true;
  o.samples = 5;
  const Image a = shade_image(sphere, scene, front_camera(40, 30), o);
  const Image b = shade_image(sphere, scene, front_camera(40, 30), o);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(a.at(0, 0), glm::vec4(0.0f));
  EXPECT_EQ(a.at(20, 15).a, 1.0f);
  int partial = 0;
  for (const glm::vec4& p : a.pixels) {
    EXPECT_LE(std::max({p.r, p.g, p.b}), p.a + 1e-6f);
    partial += (p.a > 0.0f && p.a < 1.0f) ? 1 : 0;
  }
  EXPECT_GT(partial, 10);
}

TEST(ShadeImage, ShadowsTakeTheirOwnToonBand) {
  // A plane at z = 0 facing the camera, a box in front of it; light from the right front, so
  // the box's shadow falls on the plane to its left: x in [-1.5, 0] at y in [-0.5, 0.5].
  Mesh plane = make_plane(0, 0, 0, 4.0, 1);
  set_single_object(plane, "plane", glm::vec3(0.8f));
  Mesh box = make_box(glm::dvec3(-0.5, -0.5, 0.5), glm::dvec3(0.5, 0.5, 1.0));
  set_single_object(box, "box", glm::vec3(0.8f));
  Mesh scene_mesh = plane;
  append_mesh(scene_mesh, box);
  const RayScene scene(scene_mesh);
  const Camera camera = front_camera(64, 64, 4.0);  // 16 pixels per unit, x = -1 at pixel 16
  ShadeOptions o;
  o.style = ShadeStyle::toon;
  o.toon.specular = false;
  o.light_dir = {1, 0, 1};
  o.samples = 1;
  const Image lit_image = shade_image(scene_mesh, scene, camera, o);
  o.shadows = true;
  const Image shadowed = shade_image(scene_mesh, scene, camera, o);
  const float expected_lit = 0.8f * lit(toon_band(std::sqrt(0.5f), o.toon.levels, 0.0f), o.ambient);
  EXPECT_NEAR(lit_image.at(16, 32).r, expected_lit, 1e-5f);
  EXPECT_NEAR(shadowed.at(16, 32).r, 0.8f * o.ambient * o.shadow_level, 1e-5f);  // below the darkest band
  EXPECT_NEAR(shadowed.at(48, 32).r, expected_lit, 1e-5f);  // right of the box: lit
  EXPECT_NEAR(shadowed.at(16, 5).r, expected_lit, 1e-5f);   // above the shadow: lit
}

TEST(ShadeImage, ScreenPixelationMakesUniformBlocks) {
  const Mesh sphere = lit_sphere(glm::vec3(0.7f, 0.4f, 0.3f), 16);
  const RayScene scene(sphere);
  ShadeOptions o;
  o.style = ShadeStyle::gooch;
  o.pixelate.block_px = 6;
  o.samples = 2;
  const Image image = shade_image(sphere, scene, front_camera(40, 40), o);
  o.pixelate.block_px = 0;
  const Image smooth = shade_image(sphere, scene, front_camera(40, 40), o);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      ASSERT_EQ(image.at(x, y), smooth.at(x / 6 * 6, y / 6 * 6)) << x << "," << y;
}

TEST(ShadeImage, MissingNormalsAreComputed) {
  // A box without normals shades flat: each face one colour under diffuse light.
  Mesh box = make_box(glm::dvec3(-0.7), glm::dvec3(0.7));
  set_single_object(box, "box", glm::vec3(0.8f));
  ASSERT_FALSE(box.has_normals());
  const RayScene scene(box);
  ShadeOptions o;
  o.style = ShadeStyle::diffuse;
  o.light_dir = {0, 0, 1};
  o.samples = 1;
  const Image image = shade_image(box, scene, front_camera(32, 32), o);
  EXPECT_NEAR(image.at(16, 16).r, 0.8f, 1e-4f);  // front face, n = l
  EXPECT_NEAR(image.at(7, 24).r, 0.8f, 1e-4f);  // near a corner: still flat, split at the crease
}

TEST(ShadeImage, RejectsBadOptions) {
  const Mesh sphere = lit_sphere(glm::vec3(0.5f), 8);
  const RayScene scene(sphere);
  ShadeOptions o;
  o.samples = 0;
  EXPECT_THROW(shade_image(sphere, scene, front_camera(8, 8), o), InputError);
  o = {};
  o.toon.levels = 1;
  EXPECT_THROW(shade_image(sphere, scene, front_camera(8, 8), o), InputError);
}

TEST(GBuffer, DepthNormalAndCoverageOfASphere) {
  const Mesh sphere = lit_sphere(glm::vec3(0.5f), 64);
  const RayScene scene(sphere);
  const Camera camera = front_camera(64, 64, 2.5);
  const GBuffer g = build_gbuffer(sphere, scene, camera, 4);
  const std::size_t centre = g.index(32, 32);
  EXPECT_NEAR(g.depth[centre], 4.0f, 2e-3f);  // eye at z = 5, sphere front at z = 1
  EXPECT_NEAR(g.normal[centre].z, 1.0f, 1e-3f);
  EXPECT_EQ(g.coverage[centre], 1.0f);
  EXPECT_EQ(g.coverage[g.index(0, 0)], 0.0f);
  EXPECT_EQ(g.triangle[g.index(0, 0)], kNoSurface);
  EXPECT_TRUE(std::isinf(g.depth[g.index(0, 0)]));
  int partial = 0;
  for (float c : g.coverage) partial += (c > 0 && c < 1) ? 1 : 0;
  EXPECT_GT(partial, 20);
}

TEST(SamplePosition, StratifiedInsideThePixel) {
  for (int n : {1, 4, 5, 9}) {
    std::set<std::pair<int, int>> cells;
    const int cols = int(std::ceil(std::sqrt(double(n))));
    const int rows = (n + cols - 1) / cols;
    for (int k = 0; k < n; ++k) {
      const glm::dvec2 p = sample_position(7, 3, k, n, 1);
      ASSERT_GE(p.x, 7.0);
      ASSERT_LT(p.x, 8.0);
      ASSERT_GE(p.y, 3.0);
      ASSERT_LT(p.y, 4.0);
      cells.insert({int((p.x - 7) * cols), int((p.y - 3) * rows)});
    }
    EXPECT_EQ(int(cells.size()), n);  // one sample per stratum
  }
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

TEST(ShadeImage, ReusedHitsMatchOneRayPerSample) {
  const Mesh sphere = lit_sphere(glm::vec3(0.7f, 0.4f, 0.3f), 24);
  const RayScene scene(sphere);
  ShadeOptions o;
  o.style = ShadeStyle::diffuse;  // smooth, so a tiny barycentric difference stays tiny
  o.samples = 4;
  const Image reused = shade_image(sphere, scene, front_camera(64, 64), o);
  o.reuse_hits = false;
  const Image exact = shade_image(sphere, scene, front_camera(64, 64), o);
  for (std::size_t i = 0; i < exact.pixels.size(); ++i)
    ASSERT_LT(glm::length(reused.pixels[i] - exact.pixels[i]), 1e-4f) << i;
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

// Shading once per pixel where the neighbourhood is flat must not be visible: toon and Gooch
// against one shading per sample, in 8-bit sRGB as written.
TEST(ShadeImage, ShadingOnceWhereFlatMatchesShadingEverySample) {
  const Mesh sphere = make_icosphere({0, 0, 0}, 1.0, 4);
  const RayScene scene(sphere);
  for (ShadeStyle style : {ShadeStyle::toon, ShadeStyle::gooch}) {
    ShadeOptions o;
    o.style = style;
    o.samples = 4;
    const Image once = shade_image(sphere, scene, front_camera(160, 160), o);
    o.shade_once_where_flat = false;
    const Image every = shade_image(sphere, scene, front_camera(160, 160), o);
    double total = 0;
    int worst = 0;
    for (std::size_t i = 0; i < once.pixels.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        const int d = std::abs(int(std::lround(255 * srgb_from_linear(once.pixels[i][c]))) -
                               int(std::lround(255 * srgb_from_linear(every.pixels[i][c]))));
        total += d;
        worst = std::max(worst, d);
      }
    EXPECT_LE(worst, 2) << int(style);
    EXPECT_LT(total / double(3 * once.pixels.size()), 0.05) << int(style);
  }
}

}  // namespace
}  // namespace lw
