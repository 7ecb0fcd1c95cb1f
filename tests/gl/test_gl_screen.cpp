// What the GL path puts on screen, per pixel: anti-aliasing from the multisampled framebuffer
// (issue 17: "the preview anti-aliases"), and the pixel style's blocks on the image grid on a
// mesh without uvs, with the outline on the same grid (issue 17: "the GL preview pixelates in
// screen space when a mesh has no uvs").
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "geometry/primitives.h"
#include "shading/gl/framebuffer.h"
#include "shading/gl/render_gl.h"
#include "shading/shade.h"
#include "tests/gl/gl_test_scenes.h"
#include "tests/support/test_support.h"

namespace lw {
namespace {

// A black unit square turned 20 degrees in its plane, seen head-on by an orthographic camera
// 2 units high on white: every edge is tilted, so every edge pixel is partly covered.
struct TiltedSquare {
  Mesh mesh;
  Topology topology;
  Camera camera;
  double perimeter_px = 0;
};

TiltedSquare tilted_square(int size) {
  TiltedSquare s;
  s.mesh = make_plane(0.0, 0.0, 0.0, 1.0, 1);
  const double a = 20.0 * 3.14159265358979 / 180.0;
  for (glm::vec3& p : s.mesh.positions)
    p = glm::vec3(float(std::cos(a) * p.x - std::sin(a) * p.y), float(std::sin(a) * p.x + std::cos(a) * p.y), p.z);
  set_single_object(s.mesh, "ink", glm::vec3(0.0f));
  s.topology = build_topology(s.mesh);
  Camera intrinsics = gltest::square_camera(size);
  intrinsics.projection = Projection::orthographic;
  intrinsics.ortho_height = 2.0;
  s.camera = look_at({0.0, 0.0, 5.0}, {0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, intrinsics);
  fit_clip_planes(s.camera, mesh_bounds(s.mesh));
  s.perimeter_px = 4.0 * double(size) / 2.0;
  return s;
}

// Pixels strictly between ink (0) and paper (1), in linear red.
int intermediate_pixels(const Image& image) {
  int n = 0;
  for (const glm::vec4& p : image.pixels) n += p.r > 0.02f && p.r < 0.98f ? 1 : 0;
  return n;
}

Image render_square(const TiltedSquare& s, int samples) {
  GlOptions options;
  options.shade.style = ShadeStyle::flat;
  options.shade.samples = samples;
  options.outlines = false;
  return render_gl(s.mesh, s.topology, s.camera, options);
}

TEST(GlAntialias, EdgesAreGreyWithSamplesAndHardWithout) {
  ASSERT_TRUE(gltest::have_context());
  ASSERT_GE(max_msaa_samples(), 4) << "the GL driver offers no 4-sample framebuffers";
  const TiltedSquare s = tilted_square(96);
  const Image aa = render_square(s, 4), hard = render_square(s, 1);
  const auto dir = testing::scratch_dir();
  write_image(aa, dir / "samples4.png");
  write_image(hard, dir / "samples1.png");
  // The square is drawn at all, and its inside is solid ink (44 x 44 px of its 48 x 48).
  EXPECT_LT(aa.at(48, 48).r, 0.001f);
  EXPECT_GT(aa.at(2, 2).r, 0.999f);
  // Every pixel an edge crosses is a blend with 4 samples: about the perimeter (192 px) and more
  // on tilted edges (each crosses 1 + tan(20 deg) pixels per row); 0.5 of it is a loose floor.
  const int grey4 = intermediate_pixels(aa);
  EXPECT_GT(double(grey4), 0.5 * s.perimeter_px) << grey4 << " grey pixels along " << s.perimeter_px << " px of edge";
  // One sample per pixel: each pixel is ink or paper, nothing between.
  EXPECT_EQ(intermediate_pixels(hard), 0);
  std::printf("grey pixels along %.0f px of edge: %d with 4 samples, %d with 1\n", s.perimeter_px, grey4,
              intermediate_pixels(hard));
}

// The colour of each block of `block` px (aligned to the image's top-left corner, the last row
// and column of blocks clipped), or nullopt when its pixels differ.
std::optional<glm::vec4> block_colour(const Image& image, int x0, int y0, int block) {
  const glm::vec4 c = image.at(x0, y0);
  for (int y = y0; y < std::min(y0 + block, image.height); ++y)
    for (int x = x0; x < std::min(x0 + block, image.width); ++x)
      if (image.at(x, y) != c) return std::nullopt;
  return c;
}

struct BlockCount {
  int blocks = 0, uniform = 0, ink = 0;
  std::set<std::tuple<float, float, float>> colours;  // of the uniform blocks, paper and ink included
};

BlockCount count_blocks(const Image& image, int block) {
  BlockCount n;
  for (int y0 = 0; y0 < image.height; y0 += block)
    for (int x0 = 0; x0 < image.width; x0 += block) {
      ++n.blocks;
      const std::optional<glm::vec4> c = block_colour(image, x0, y0, block);
      if (!c) continue;
      ++n.uniform;
      n.ink += c->r == 0.0f && c->g == 0.0f && c->b == 0.0f ? 1 : 0;
      n.colours.emplace(c->r, c->g, c->b);
    }
  return n;
}

// An icosphere and a box (no uvs, so no texture snapping: the blocks are the screen pass's) at
// 128 x 96, which 6 px blocks do not divide: the right column and bottom row are clipped.
struct NoUvScene {
  Mesh mesh;
  Topology topology;
  Camera camera;
};

NoUvScene no_uv_scene() {
  NoUvScene s;
  s.mesh = make_icosphere({0.0, 0.0, 0.0}, 1.0, 3);
  append_mesh(s.mesh, make_box({1.2, -0.8, -0.6}, {2.4, 0.4, 0.6}));
  s.topology = build_topology(s.mesh);
  Camera intrinsics;
  intrinsics.width = 128;
  intrinsics.height = 96;
  s.camera = frame_bounds(mesh_bounds(s.mesh), {20, 25}, intrinsics);
  return s;
}

TEST(GlPixelBlocks, WithoutUvsEveryBlockIsSolidOutlineIncluded) {
  ASSERT_TRUE(gltest::have_context());
  const NoUvScene s = no_uv_scene();
  ASSERT_FALSE(s.mesh.has_uvs());
  GlOptions options;
  options.shade.style = ShadeStyle::pixel;
  options.shade.pixelate.block_px = 6;
  const Image image = render_gl(s.mesh, s.topology, s.camera, options);
  write_image(image, testing::scratch_dir() / "pixel6.png");
  const BlockCount n = count_blocks(image, 6);
  // 22 x 16 blocks, every one a single colour: the lines too are whole blocks on the grid.
  EXPECT_EQ(n.blocks, 22 * 16);
  EXPECT_EQ(n.uniform, n.blocks) << n.blocks - n.uniform << " blocks are not one colour";
  // Shaded blocks, not one flat colour: the lit sphere alone gives dozens of shades.
  EXPECT_GT(n.colours.size(), 20u);
  // The outline is there, in blocks: the sphere's is about 2 pi 30 px = 31 blocks round.
  EXPECT_GT(n.ink, 25);
  std::printf("%d blocks, %d uniform, %zu colours, %d ink blocks\n", n.blocks, n.uniform, n.colours.size(), n.ink);
}

TEST(GlPixelBlocks, PaletteOfEightHoldsEveryBlockAndTheInk) {
  ASSERT_TRUE(gltest::have_context());
  const NoUvScene s = no_uv_scene();
  GlOptions options;
  options.shade.style = ShadeStyle::pixel;
  options.shade.pixelate.block_px = 6;
  options.shade.pixelate.palette_colors = 8;
  const Image image = render_gl(s.mesh, s.topology, s.camera, options);
  write_image(image, testing::scratch_dir() / "pixel6_palette8.png");
  const BlockCount n = count_blocks(image, 6);
  EXPECT_EQ(n.uniform, n.blocks);
  // At most 8 colours plus paper, the ink one of the 8.
  EXPECT_LE(n.colours.size(), 9u);
  EXPECT_GE(n.colours.size(), 4u);
  EXPECT_TRUE(n.colours.count({0.0f, 0.0f, 0.0f})) << "the line colour is not in the palette";
  EXPECT_GT(n.ink, 25);
}

}  // namespace
}  // namespace lw
