// Gaps in a drawn outline where a mesh contour's fold vanishes for one edge: two cusps facing
// each other across an edge between two front faces (ExtractOptions::bridge_contour_cusps).
// A constructed cliff whose fold steps across one row, with known lengths, and the demo scene
// where the gap was seen.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "geometry/camera.h"
#include "geometry/import.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/chain.h"
#include "lines/extract.h"
#include "lines/line_types.h"
#include "lines/visibility.h"
#include "stroke_fixtures.h"
#include "test_support.h"

namespace lw {
namespace {

// ---- A cliff seen from above at 45 degrees ----
//
// A height field z = h(i, j) on the grid x = i (0..8), y = j (0..5), each quad split along
// (i+1, j)-(i, j+1). Seen orthographically along (0, 1, -1)/sqrt(2), a triangle faces away
// exactly when its plane drops by more than 1 per unit of y, and each triangle's y slope is
// the drop along one grid column, so the facings are known by construction. Columns 0-3
// drop by 1.5 between rows 2 and 3, columns 6-8 between rows 1 and 2: a cliff, whose far
// side faces away, folding the sheet (a Z in the image: the top edge is the visible outline,
// the bottom edge is hidden behind the ledge). Columns 4 and 5 drop by 0.75 twice, which does
// not fold. The left fold ends in a cusp at vertex (4, 2), the right one at (5, 2): both
// contour edges of each leave away from the other, along the edge (4, 2)-(5, 2) between two
// front faces. That is the configuration of the gap in the demo (see the DemoScene test).
constexpr int kColumns = 8, kRows = 5;
constexpr double kDrop = 1.5;

double cliff_height(int i, int j) {
  if (i <= 3) return j <= 2 ? kDrop : 0.0;
  if (i >= 6) return j <= 1 ? kDrop : 0.0;
  return j <= 1 ? kDrop : (j == 2 ? 0.5 * kDrop : 0.0);
}

std::uint32_t grid_vertex(int i, int j) { return std::uint32_t(j * (kColumns + 1) + i); }

Mesh cliff_mesh() {
  Mesh m;
  for (int j = 0; j <= kRows; ++j)
    for (int i = 0; i <= kColumns; ++i) m.positions.push_back(glm::vec3(float(i), float(j), float(cliff_height(i, j))));
  for (int j = 0; j < kRows; ++j)
    for (int i = 0; i < kColumns; ++i) {
      const std::uint32_t a = grid_vertex(i, j), b = grid_vertex(i + 1, j), c = grid_vertex(i + 1, j + 1),
                          d = grid_vertex(i, j + 1);
      m.triangles.push_back({a, b, d});  // normals up (+z)
      m.triangles.push_back({b, c, d});
    }
  return m;
}

// Orthographic, `px` image pixels per world unit, looking along (0, 1, -1)/sqrt(2): image x is
// world x, image up is (y + z)/sqrt(2).
Camera cliff_camera(double px) {
  Camera intrinsics;
  intrinsics.projection = Projection::orthographic;
  intrinsics.width = 400;
  intrinsics.height = 300;
  intrinsics.ortho_height = intrinsics.height / px;
  const glm::dvec3 target(4.0, 2.5, 0.75);
  const glm::dvec3 eye = target + 20.0 * glm::normalize(glm::dvec3(0.0, -1.0, 1.0));
  Camera camera = look_at(eye, target, {0.0, 1.0, 0.0}, intrinsics);
  camera.near_plane = 0.1;
  camera.far_plane = 100.0;
  return camera;
}

std::uint32_t edge_between(const Topology& topo, std::uint32_t v, std::uint32_t w) {
  const auto lo = std::min(v, w), hi = std::max(v, w);
  for (std::uint32_t e = 0; e < topo.edges.size(); ++e)
    if (topo.edges[e].v0 == lo && topo.edges[e].v1 == hi) return e;
  return kNoEdge;
}

std::set<std::uint32_t> contour_edges(const Mesh& mesh, const Topology& topo, const Camera& camera, bool bridges) {
  ExtractOptions options;
  options.types = LineTypeSet{}.add(LineType::contour);
  options.bridge_contour_cusps = bridges;
  std::set<std::uint32_t> out;
  for (const FeatureEdge& fe : extract_feature_lines(mesh, topo, camera, options)) out.insert(fe.edge);
  return out;
}

// Vertices reachable from `from` along the given edges.
std::set<std::uint32_t> reachable(const Topology& topo, const std::set<std::uint32_t>& edges, std::uint32_t from) {
  std::multimap<std::uint32_t, std::uint32_t> next;
  for (const std::uint32_t e : edges) {
    next.insert({topo.edges[e].v0, topo.edges[e].v1});
    next.insert({topo.edges[e].v1, topo.edges[e].v0});
  }
  std::set<std::uint32_t> seen{from};
  std::vector<std::uint32_t> todo{from};
  while (!todo.empty()) {
    const std::uint32_t v = todo.back();
    todo.pop_back();
    for (auto [it, end] = next.equal_range(v); it != end; ++it)
      if (seen.insert(it->second).second) todo.push_back(it->second);
  }
  return seen;
}

// The render command's line drawing (apps/pipeline.cpp draw_lines): default line types,
// contours, borders and non-manifold edges as occluders, visible lines, chains tidied at 2 px.
std::vector<Polyline> draw(const Mesh& mesh, const Topology& topo, const RayScene& rays, const Camera& camera,
                           bool bridges) {
  const LineTypeSet occluder_types =
      LineTypeSet{}.add(LineType::contour).add(LineType::border).add(LineType::nonmanifold);
  ExtractOptions options;
  options.types.bits |= occluder_types.bits;
  options.bridge_contour_cusps = bridges;
  std::vector<FeatureEdge> features, occluders;
  for (const FeatureEdge& f : extract_feature_lines(mesh, topo, camera, options)) {
    if (occluder_types.has(f.type)) occluders.push_back(f);
    if (default_line_types().has(f.type)) features.push_back(f);
  }
  const VisibilityResult visibility = resolve_visibility(mesh, topo, rays, camera, features, occluders);
  return chain_pieces(camera, features, visibility.pieces, ChainOptions{2.0});
}

std::vector<Polyline> visible_contours(const std::vector<Polyline>& chains) {
  std::vector<Polyline> out;
  std::copy_if(chains.begin(), chains.end(), std::back_inserter(out),
               [](const Polyline& c) { return c.type == LineType::contour && c.visible(); });
  return out;
}

TEST(ContourGaps, CliffFacingsAreTheConstructedOnes) {
  const Mesh mesh = cliff_mesh();
  const Topology topo = build_topology(mesh);
  const Camera camera = cliff_camera(30.0);
  // A triangle faces away exactly when the column drop along one of its sides exceeds 1.
  for (int j = 0; j < kRows; ++j)
    for (int i = 0; i < kColumns; ++i)
      for (int upper = 0; upper < 2; ++upper) {
        const int column = i + upper;
        const bool away = cliff_height(column, j + 1) - cliff_height(column, j) < -1.0;
        const auto f = std::uint32_t(2 * (j * kColumns + i) + upper);
        EXPECT_EQ(is_front_facing(mesh, topo, camera, f), !away) << "quad " << i << "," << j << " upper " << upper;
      }
}

TEST(ContourGaps, ExactContourStopsAtTwoCuspsOneEdgeApart) {
  const Mesh mesh = cliff_mesh();
  const Topology topo = build_topology(mesh);
  const Camera camera = cliff_camera(30.0);
  const std::set<std::uint32_t> exact = contour_edges(mesh, topo, camera, false);
  const std::uint32_t bridge = edge_between(topo, grid_vertex(4, 2), grid_vertex(5, 2));
  ASSERT_NE(bridge, kNoEdge);
  // Left fold: rows 2 and 3 from the border to (4, 2) and (3, 3), closed by the diagonal
  // (4, 2)-(3, 3); right fold: rows 1 and 2 from (5, 2) to the border, and (5, 2)-(6, 1).
  EXPECT_EQ(exact.size(), 4u + 3u + 1u + 3u + 2u + 1u);
  EXPECT_EQ(exact.count(bridge), 0u);
  EXPECT_EQ(reachable(topo, exact, grid_vertex(4, 2)).count(grid_vertex(5, 2)), 0u);
  // With bridges: exactly that one edge more, which joins the two folds into one line.
  const std::set<std::uint32_t> bridged = contour_edges(mesh, topo, camera, true);
  std::set<std::uint32_t> expected = exact;
  expected.insert(bridge);
  EXPECT_EQ(bridged, expected);
  EXPECT_EQ(reachable(topo, bridged, grid_vertex(0, 2)).count(grid_vertex(8, 1)), 1u);
}

TEST(ContourGaps, CliffOutlineIsOneUnbrokenLineAtAnyScale) {
  const Mesh mesh = cliff_mesh();
  const Topology topo = build_topology(mesh);
  const RayScene rays(mesh);
  // Visible outline (image lengths in units of px): the top of the left cliff, 3 across,
  // stepping down to the left cusp (1 across, 0.75/sqrt(2) down), the bridge (1 across), up
  // to the right cliff's top (1 across, 0.25/sqrt(2)) and along it (2 across).
  const double left = 3.0 + std::sqrt(1.0 + 0.75 * 0.75 / 2.0);
  const double right = 2.0 + std::sqrt(1.0 + 0.25 * 0.25 / 2.0);
  for (const double px : {12.0, 30.0}) {
    SCOPED_TRACE(px);
    const Camera camera = cliff_camera(px);
    // Exact contours: two strokes with a gap of one edge (px pixels: far more than tidying
    // bridges).
    const std::vector<Polyline> exact = visible_contours(draw(mesh, topo, rays, camera, false));
    ASSERT_EQ(exact.size(), 2u);
    std::vector<double> lengths{polyline_length_2d(exact[0]), polyline_length_2d(exact[1])};
    std::sort(lengths.begin(), lengths.end());
    EXPECT_NEAR(lengths[0], right * px, 1e-6 * px);
    EXPECT_NEAR(lengths[1], left * px, 1e-6 * px);
    // Bridged: one open stroke from border to border, the sum plus the bridge.
    const std::vector<Polyline> bridged = visible_contours(draw(mesh, topo, rays, camera, true));
    ASSERT_EQ(bridged.size(), 1u);
    EXPECT_FALSE(bridged[0].closed);
    EXPECT_NEAR(polyline_length_2d(bridged[0]), (left + 1.0 + right) * px, 1e-6 * px);
    const glm::dvec2 a(bridged[0].points.front()), b(bridged[0].points.back());
    EXPECT_NEAR(std::abs(b.x - a.x), kColumns * px, 1e-6 * px);
  }
}

// ---- The demo scene ----

struct Window {
  glm::dvec2 lo, hi;
  bool holds(glm::dvec2 p) const { return p.x >= lo.x && p.y >= lo.y && p.x <= hi.x && p.y <= hi.y; }
};

std::vector<glm::dvec2> open_ends_in(const std::vector<Polyline>& chains, const Window& window) {
  std::vector<glm::dvec2> out;
  for (const Polyline& c : chains)
    if (!c.closed)
      for (const glm::dvec3& p : {c.points.front(), c.points.back()})
        if (window.holds(glm::dvec2(p))) out.push_back(glm::dvec2(p));
  return out;
}

// `linework render data/demo/demo.obj --azimuth 20 --elevation 28 --size 1600x1000`, as framed
// before issue 17 centred the projection (the bounding-box centre on the view axis; the centred
// view has no cusp pair there): the blob's inner outline (a bump in front of its top) had a gap
// at about (363, 263). The mesh
// contour there is exact: the left fold ends in a cusp at one vertex, the right fold in a cusp
// at the next, and the edge between them has two front faces, by far more than rounding.
TEST(ContourGaps, DemoBlobOutlineHasNoGapWithBridges) {
  const Mesh mesh = load_mesh(testing::source_dir() / "data/demo/demo.obj");
  const Topology topo = build_topology(mesh);
  const RayScene rays(mesh);
  Camera intrinsics;  // the render command's camera for --azimuth/--elevation, before issue 17
  intrinsics.width = 1600;
  intrinsics.height = 1000;
  const Camera camera = frame_points(mesh.positions, {20.0, 28.0}, intrinsics, 0.05, false);
  const Window window{{330.0, 235.0}, {400.0, 295.0}};

  const std::vector<Polyline> exact = visible_contours(draw(mesh, topo, rays, camera, false));
  const std::vector<glm::dvec2> ends = open_ends_in(exact, window);
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_NEAR(glm::distance(ends[0], ends[1]), 4.09, 0.01);
  // The two ends are mesh vertices joined by one edge between two front faces.
  std::vector<std::uint32_t> cusp;
  for (const glm::dvec2 end : ends)
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
      const ImagePoint p = project(camera, mesh.position(v));
      if (glm::distance(glm::dvec2(p.x, p.y), end) < 1e-6) cusp.push_back(v);
    }
  ASSERT_EQ(cusp.size(), 2u);
  const std::uint32_t e = edge_between(topo, cusp[0], cusp[1]);
  ASSERT_NE(e, kNoEdge);
  const glm::dvec3 eye = camera_eye(camera);
  for (const std::uint32_t f : topo.faces_of(e)) {
    // n.(eye - p) of about 0.05 (0.3 degrees from edge-on, 10.7 units away), against rounding
    // of the float positions of about 1e-4: the faces really face the eye.
    const double facing = glm::dot(topo.face_normals[f], eye - mesh.corner(f, 0));
    EXPECT_GT(facing, 0.04);
    EXPECT_LT(facing, 0.08);
  }
  EXPECT_EQ(contour_edges(mesh, topo, camera, false).count(e), 0u);

  // Bridged: no stroke ends there, and the outline runs over the gap.
  const std::vector<Polyline> bridged = visible_contours(draw(mesh, topo, rays, camera, true));
  EXPECT_TRUE(open_ends_in(bridged, window).empty());
  for (int k = 0; k <= 20; ++k) {
    const glm::dvec2 q = ends[0] + (ends[1] - ends[0]) * (k / 20.0);
    EXPECT_LT(testing::distance_to_polylines(q, bridged), 0.5) << "at " << q.x << ", " << q.y;
  }
}

}  // namespace
}  // namespace lw
