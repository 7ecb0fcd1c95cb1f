// CPU and GL shading of one camera differ only by rasterization: a few levels of 255 on
// average, per style.
#include <gtest/gtest.h>

#include "geometry/primitives.h"
#include "geometry/ray_scene.h"
#include "shading/gl/compare.h"
#include "shading/gl/render_gl.h"
#include "shading/shade.h"
#include "tests/gl/gl_test_scenes.h"
#include "tests/support/test_support.h"

namespace lw {
namespace {

struct StyleCase {
  ShadeStyle style;
  double max_mean_levels;
};

class GlShading : public ::testing::TestWithParam<StyleCase> {};

TEST_P(GlShading, MatchesCpuShading) {
  ASSERT_TRUE(gltest::have_context());
  const StyleCase c = GetParam();
  Mesh mesh = make_torus(1.0, 0.4, 48, 24);
  append_mesh(mesh, make_icosphere({0.0, 0.0, 0.0}, 0.5, 3));
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);
  Camera camera = frame_bounds(mesh_bounds(mesh), {30, 35}, gltest::square_camera(160));

  GlOptions options;
  options.shade.style = c.style;
  options.outlines = false;
  const Image gl = render_gl(mesh, topology, camera, options);
  const Image cpu = shade_image(mesh, scene, camera, options.shade);
  const ShadingDifference d = shading_difference(gl, cpu);
  const auto dir = testing::scratch_dir();
  write_image(gl, dir / "gl.png");
  write_image(cpu, dir / "cpu.png");
  write_image(shading_difference_image(gl, cpu), dir / "diff.png");
  EXPECT_LE(d.mean_levels, c.max_mean_levels) << shade_style_name(c.style) << ": max " << d.max_levels
                                              << ", over 16 levels " << d.over_16_fraction;
  std::printf("%s: mean %.3f levels, max %.0f, %.4f of pixels over 16\n", shade_style_name(c.style),
              d.mean_levels, d.max_levels, d.over_16_fraction);
}

INSTANTIATE_TEST_SUITE_P(Styles, GlShading,
                         ::testing::Values(StyleCase{ShadeStyle::toon, 2.0}, StyleCase{ShadeStyle::gooch, 2.0},
                                           StyleCase{ShadeStyle::hatch, 2.0}, StyleCase{ShadeStyle::pixel, 2.0},
                                           StyleCase{ShadeStyle::diffuse, 2.0}, StyleCase{ShadeStyle::flat, 2.0}),
                         [](const auto& style_case) { return std::string(shade_style_name(style_case.param.style)); });

// A scene's per-object looks (style, parameters, colour) reach the GL path as they reach the
// CPU one: the torus keeps the image-wide toon, the sphere (object 1) has its own look.
struct ObjectLookCase {
  const char* name;
  ObjectShade look;
};

class GlObjectLooks : public ::testing::TestWithParam<ObjectLookCase> {};

TEST_P(GlObjectLooks, MatchCpuShadingAndChangeTheImage) {
  ASSERT_TRUE(gltest::have_context());
  Mesh mesh = make_torus(1.0, 0.4, 48, 24);
  append_mesh(mesh, make_icosphere({0.0, 0.0, 0.0}, 0.5, 3));
  ASSERT_EQ(mesh.object_names.size(), 2u);
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);
  const Camera camera = frame_bounds(mesh_bounds(mesh), {30, 35}, gltest::square_camera(160));

  GlOptions plain;
  plain.outlines = false;
  GlOptions looks = plain;
  looks.shade.objects = {GetParam().look};
  const Image gl = render_gl(mesh, topology, camera, looks);
  const Image cpu = shade_image(mesh, scene, camera, looks.shade);
  const Image gl_plain = render_gl(mesh, topology, camera, plain);
  const auto dir = testing::scratch_dir();
  write_image(gl, dir / "gl.png");
  write_image(cpu, dir / "cpu.png");
  write_image(shading_difference_image(gl, cpu), dir / "diff.png");
  const ShadingDifference d = shading_difference(gl, cpu);
  EXPECT_LE(d.mean_levels, 2.0) << "max " << d.max_levels << ", over 16 levels " << d.over_16_fraction;
  // The look is drawn at all: the sphere, seen through the torus's hole, covers about 3% of the
  // image (2.6-2.7% of pixels change by more than 16 levels with each look).
  const ShadingDifference changed = shading_difference(gl, gl_plain);
  EXPECT_GT(changed.over_16_fraction, 0.02) << "the sphere's own look did not change the GL image";
}

ObjectShade sphere_look(ShadeStyle style, std::optional<glm::vec3> color = std::nullopt) {
  ObjectShade look;
  look.object_id = 1;
  look.style = style;
  look.color = color;
  return look;
}

INSTANTIATE_TEST_SUITE_P(Looks, GlObjectLooks,
                         ::testing::Values(ObjectLookCase{"gooch", sphere_look(ShadeStyle::gooch)},
                                           ObjectLookCase{"red_flat", sphere_look(ShadeStyle::flat, glm::vec3(0.9f, 0.1f, 0.1f))},
                                           ObjectLookCase{"hatch", sphere_look(ShadeStyle::hatch)}),
                         [](const auto& c) { return std::string(c.param.name); });

}  // namespace
}  // namespace lw
