// The report's section 2.3: feathering gaps between consecutive quads (and PctExtend against
// them), and quads clipped by the depth test where they overlap nearby surfaces.
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "geometry/primitives.h"
#include "geometry/ray_scene.h"
#include "shading/gl/compare.h"
#include "shading/gl/render_gl.h"
#include "tests/gl/gl_test_scenes.h"
#include "tests/support/test_support.h"

namespace lw {
namespace {

Image zoom(const Image& in, int k) {
  Image out(in.width * k, in.height * k);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) out.at(x, y) = in.at(x / k, y / k);
  return out;
}

Image mask_image(const LineMask& mask) {
  Image image(mask.width, mask.height, glm::vec4(1.0f));
  for (std::size_t i = 0; i < mask.on.size(); ++i)
    if (mask.on[i]) image.pixels[i] = glm::vec4(0, 0, 0, 1);
  return image;
}

// Figures 5 and 6 of the report: without extension, notches open between consecutive quads
// at every convex turn of a coarse contour; PctExtend closes them.
TEST(GlFlaws, PctExtendClosesFeatheringGaps) {
  ASSERT_TRUE(gltest::have_context());
  const Mesh mesh = make_icosphere(glm::dvec3(0.0), 1.0, 1);
  const Topology topology = build_topology(mesh);
  const Camera camera = frame_bounds(mesh_bounds(mesh), {20, 15}, gltest::square_camera(200));
  const std::vector<Polyline> exact = gltest::mesh_contour_lines(mesh, topology, camera);
  ASSERT_EQ(exact.size(), 1u);  // one closed loop around a convex mesh
  ASSERT_TRUE(exact[0].closed);
  const auto dir = testing::scratch_dir();
  const auto gaps = [&](double pct) {
    GlOptions o;
    o.pct_extend = pct;
    o.edge_width_px = 4.0;
    const LineMask gl = render_gl_lines(mesh, topology, camera, o);
    write_image(zoom(mask_image(gl), 2), dir / ("pct_" + std::to_string(pct) + ".png"));
    GapOptions g;
    g.band_width_px = o.edge_width_px;
    return find_gaps(exact, gl, g);
  };
  const GapStats without = gaps(0.0), with = gaps(0.1);
  std::printf("PctExtend 0: %d gaps (%.1f px); PctExtend 0.1: %d gaps (%.1f px), of %.1f px\n", without.gaps,
              without.gap_length_px, with.gaps, with.gap_length_px, without.chain_length_px);
  // The level-1 icosphere's contour has about a dozen corners, most of them notched.
  EXPECT_GE(without.gaps, 5);
  EXPECT_LT(with.gaps, without.gaps);
  EXPECT_LE(with.gaps, 1);
  // The lines themselves are all there (recall at the line is not what feathering hurts).
  EXPECT_GT(without.covered_length_px, 0.9 * without.chain_length_px);
}

// A box floating a hair (gap) above a floor, seen from above: the box's bottom contour edges
// (side face front facing, bottom face back facing) are visible, but their quads lie outside
// the box, over the floor in front of them, and the depth test clips them (the report's
// section 2.3: "it falls behind the part of the mesh that is nearby").
struct FloorScene {
  Mesh mesh;
  Topology topology;
  Camera camera;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bottom_edges;  // the box's visible bottom contour
  std::vector<std::pair<std::uint32_t, std::uint32_t>> top_edges;     // its contour against the sky
};

FloorScene make_floor_scene(double gap) {
  FloorScene s;
  s.mesh = make_plane(0.0, 0.0, 0.0, 6.0, 4);
  transform_mesh(s.mesh, glm::rotate(glm::dmat4(1.0), -0.5 * 3.14159265358979323846, glm::dvec3(1, 0, 0)));
  const std::uint32_t box_first_vertex = std::uint32_t(s.mesh.vertex_count());
  append_mesh(s.mesh, make_box({-0.5, gap, -0.5}, {0.5, 1.0 + gap, 0.5}));
  s.topology = build_topology(s.mesh);
  Camera intrinsics = gltest::square_camera(256);
  s.camera = look_at({2.2, 2.0, 3.4}, {0.0, 0.4, 0.0}, {0, 1, 0}, intrinsics);
  s.camera.near_plane = 0.1;
  s.camera.far_plane = 50.0;
  for (const auto& [a, b] : gltest::mesh_contour_edges(s.mesh, s.topology, s.camera)) {
    if (a < box_first_vertex) continue;  // the floor has no contour, only borders
    const bool bottom = s.mesh.positions[a].y < 0.5f && s.mesh.positions[b].y < 0.5f;
    (bottom ? s.bottom_edges : s.top_edges).emplace_back(a, b);
  }
  return s;
}

TEST(GlFlaws, DepthTestClipsQuadsOverNearbySurfaces) {
  ASSERT_TRUE(gltest::have_context());
  const FloorScene s = make_floor_scene(1e-4);
  ASSERT_EQ(s.bottom_edges.size(), 2u);  // the two bottom edges facing the camera

  // The exact path keeps these edges: a ray from each edge's midpoint to the eye, ignoring the
  // edge's own faces (as lines/visibility.h does), meets nothing.
  const RayScene scene(s.mesh);
  for (const auto& [a, b] : s.bottom_edges) {
    const glm::dvec3 mid = 0.5 * (s.mesh.position(a) + s.mesh.position(b));
    const glm::dvec3 eye = camera_eye(s.camera);
    const Ray ray{mid, glm::normalize(eye - mid), 1e-6, glm::length(eye - mid)};
    std::vector<std::uint32_t> own;
    for (std::uint32_t f = 0; f < s.mesh.triangle_count(); ++f) {
      const glm::uvec3 t = s.mesh.triangles[f];
      const int shared = int(t.x == a || t.x == b) + int(t.y == a || t.y == b) + int(t.z == a || t.z == b);
      if (shared == 2) own.push_back(f);
    }
    EXPECT_FALSE(scene.occluded(ray, own)) << "bottom edge " << a << "-" << b << " should be visible";
  }

  const OffscreenGl gl(s.mesh, s.topology);
  GlOptions o;
  o.pct_extend = 0.0;  // the quads' depth is then exactly their edge's (see the next test)
  const LineMask standard = gl.render_lines(s.camera, o, EdgeDepthTest::standard);
  const LineMask at_edge = gl.render_lines(s.camera, o, EdgeDepthTest::at_edge);
  const std::vector<Polyline> bottom = gltest::chain_edges(s.mesh, s.camera, s.bottom_edges);
  const std::vector<Polyline> top = gltest::chain_edges(s.mesh, s.camera, s.top_edges);
  const DepthClipLoss bottom_loss = depth_clip_loss(bottom, standard, at_edge);
  const DepthClipLoss top_loss = depth_clip_loss(top, standard, at_edge);
  std::printf("bottom: %.1f px, standard covers %.1f, at_edge %.1f, lost %.1f (%.0f%%); top lost %.1f of %.1f\n",
              bottom_loss.chain_length_px, bottom_loss.covered_standard_px, bottom_loss.covered_at_edge_px,
              bottom_loss.lost_px, 100.0 * bottom_loss.lost_fraction, top_loss.lost_px, top_loss.chain_length_px);

  const auto dir = testing::scratch_dir();
  const LineMask exact_mask = rasterize_polylines(bottom, s.camera.width, s.camera.height);
  write_image(mask_image(standard), dir / "standard.png");
  write_image(mask_image(at_edge), dir / "at_edge.png");
  write_image(zoom(line_difference_image(exact_mask, standard, 1, &at_edge), 2), dir / "bottom_diff.png");
  write_image(gl.render(s.camera, o), dir / "shaded.png");

  ASSERT_GT(bottom_loss.chain_length_px, 100.0);
  // Nearly all of the bottom line is lost to the depth test; the edge-depth test keeps it.
  EXPECT_GT(bottom_loss.lost_fraction, 0.8);
  EXPECT_GT(bottom_loss.covered_at_edge_px, 0.95 * bottom_loss.chain_length_px);
  // The contour against the background loses nothing.
  ASSERT_GT(top_loss.chain_length_px, 100.0);
  EXPECT_LT(top_loss.lost_fraction, 0.02);
  EXPECT_GT(top_loss.covered_standard_px, 0.95 * top_loss.chain_length_px);
}

// A side effect of the report's construction: A and B take e0's depth but sit ext beyond e0
// (C and D likewise beyond e1), so an extended quad's depth along its edge is stretched: in
// front of the edge at one end, behind it at the other. On the floor scene that brings part
// of the clipped line back (and would clip other lines more): PctExtend changes visibility.
TEST(GlFlaws, PctExtendSkewsQuadDepth) {
  ASSERT_TRUE(gltest::have_context());
  const FloorScene s = make_floor_scene(1e-4);
  const OffscreenGl gl(s.mesh, s.topology);
  const std::vector<Polyline> bottom = gltest::chain_edges(s.mesh, s.camera, s.bottom_edges);
  const auto covered = [&](double pct) {
    GlOptions o;
    o.pct_extend = pct;
    const LineMask standard = gl.render_lines(s.camera, o, EdgeDepthTest::standard);
    const LineMask at_edge = gl.render_lines(s.camera, o, EdgeDepthTest::at_edge);
    return depth_clip_loss(bottom, standard, at_edge).covered_standard_px;
  };
  const double straight = covered(0.0), stretched = covered(0.25);
  std::printf("bottom line covered: %.1f px at PctExtend 0, %.1f px at 0.25\n", straight, stretched);
  EXPECT_GT(stretched, straight + 20.0);
}

}  // namespace
}  // namespace lw
