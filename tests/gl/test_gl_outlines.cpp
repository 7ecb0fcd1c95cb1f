// The report's geometry-shader outlines on the software renderer, measured against the exact
// mesh contour.
#include <gtest/gtest.h>

#include "geometry/primitives.h"
#include "shading/gl/adjacency.h"
#include "shading/gl/compare.h"
#include "shading/gl/render_gl.h"
#include "tests/gl/gl_test_scenes.h"
#include "tests/support/test_support.h"

namespace lw {
namespace {

using gltest::have_context;

Image mask_image(const LineMask& mask) {
  Image image(mask.width, mask.height, glm::vec4(1.0f));
  for (std::size_t i = 0; i < mask.on.size(); ++i)
    if (mask.on[i]) image.pixels[i] = glm::vec4(0, 0, 0, 1);
  return image;
}

TEST(GlContext, HeadlessContextIsOpenGl45Core) {
  ASSERT_TRUE(have_context());
  const std::string description = shared_headless_context().description();
  EXPECT_NE(description.find("4."), std::string::npos) << description;
}

TEST(GlOutlines, IcosphereRecallAgainstExactContour) {
  ASSERT_TRUE(have_context());
  const Mesh mesh = make_icosphere(glm::dvec3(0.0), 1.0, 3);
  const Topology topology = build_topology(mesh);
  // Off centre, upper left, so a missing y flip would put the lines in the wrong place.
  Camera camera = look_at({0.6, -0.4, 6.0}, {0.6, -0.4, 0.0}, {0, 1, 0}, gltest::square_camera(256));
  const LineMask gl = render_gl_lines(mesh, topology, camera, GlOptions{});
  const std::vector<Polyline> exact = gltest::mesh_contour_lines(mesh, topology, camera);
  const LineMask exact_mask = rasterize_polylines(exact, camera.width, camera.height);
  const LineMatch m = match_lines(exact_mask, gl, 1);
  const auto dir = testing::scratch_dir();
  write_image(mask_image(gl), dir / "gl.png");
  write_image(line_difference_image(exact_mask, gl), dir / "diff.png");
  EXPECT_GT(m.exact_pixels, 300u);
  EXPECT_GE(m.recall, 0.9) << m.exact_covered << " of " << m.exact_pixels;
  EXPECT_GE(m.precision, 0.9) << m.gl_near_exact << " of " << m.gl_pixels;
}

}  // namespace
}  // namespace lw
