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

}  // namespace
}  // namespace lw
