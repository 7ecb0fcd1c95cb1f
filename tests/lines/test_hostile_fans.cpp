// Valid but hostile meshes: 100k slivers sharing one corner (a disk fanned from a boundary
// vertex, a star fanned around its centre, a concave star fanned from a boundary vertex, which
// flips half its slivers), and thousands of long slivers whose boxes all overlap. The
// visibility pass and the intersection search must stay near-linear on them and still give
// the known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry/primitives.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/extract.h"
#include "lines/intersections.h"
#include "lines/visibility.h"
#include "test_visibility_support.h"

namespace lw {
namespace {

constexpr int kCorners = 100'000;

// The plane a fan lies in; points are (u, v) in it, the origin at the world origin.
struct Plane {
  glm::dvec3 u, v, normal;
  glm::vec3 at(double a, double b) const { return glm::vec3(a * u + b * v); }
};

// z = 0, as most flat caps in files are. The visibility tests use it: in a tilted plane every
// ray near the fan passes through the bounding boxes of thousands of its slivers, and Embree's
// traversal, not the visibility pass, becomes the cost (see the lead's notes on RayScene).
const Plane kFlat{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

// Tilted, so that no axis-aligned shortcut of the intersection search applies and the float
// corners are not exactly coplanar.
Plane tilted_plane() {
  const glm::dvec3 u = glm::normalize(glm::dvec3(1.0, 0.0, 0.3));
  const glm::dvec3 n = glm::normalize(glm::cross(u, glm::dvec3(0.2, 1.0, 0.1)));
  return {u, glm::cross(n, u), n};
}
const Plane kTilted = tilted_plane();

Mesh fan_mesh(std::vector<glm::vec3> positions, std::vector<glm::uvec3> triangles) {
  Mesh mesh;
  mesh.positions = std::move(positions);
  mesh.triangles = std::move(triangles);
  mesh.object_ids.assign(mesh.triangles.size(), 0);
  mesh.material_ids.assign(mesh.triangles.size(), 0);
  mesh.object_names = {"fan"};
  mesh.materials = {Material{}};
  return mesh;
}

// Corner k of the ring, at angle 2 pi k / n: radius 1, or for a star 1 and 0.5 alternately.
// The centre is at `centre` (in the plane), so the corner at angle 0 can be the origin: the
// apex of a fan then has small coordinates, and float rounding cannot flip its thin slivers.
glm::dvec2 ring_corner(int k, bool star, glm::dvec2 centre) {
  const double a = 2.0 * std::numbers::pi * k / kCorners, r = star && k % 2 ? 0.5 : 1.0;
  return centre + r * glm::dvec2(std::cos(a), std::sin(a));
}

// A convex disk (100000-gon) fanned from its corner 0.
Mesh disk_fanned_from_corner(const Plane& plane) {
  std::vector<glm::vec3> p;
  for (int k = 0; k < kCorners; ++k) {
    const glm::dvec2 q = ring_corner(k, false, {-1.0, 0.0});
    p.push_back(plane.at(q.x, q.y));
  }
  std::vector<glm::uvec3> t;
  for (std::uint32_t k = 1; k + 1 < std::uint32_t(kCorners); ++k) t.push_back({0, k, k + 1});
  return fan_mesh(std::move(p), std::move(t));
}

// A star fanned around its centre (vertex 0).
Mesh star_fanned_from_centre(const Plane& plane) {
  std::vector<glm::vec3> p{plane.at(0, 0)};
  for (int k = 0; k < kCorners; ++k) {
    const glm::dvec2 q = ring_corner(k, true, {0.0, 0.0});
    p.push_back(plane.at(q.x, q.y));
  }
  std::vector<glm::uvec3> t;
  for (std::uint32_t k = 0; k < std::uint32_t(kCorners); ++k) t.push_back({0, 1 + k, 1 + (k + 1) % kCorners});
  return fan_mesh(std::move(p), std::move(t));
}

// A disk fanned from corner 0 whose ring folds back and forth (corner angles 1.75, 1.25,
// 3.75, 3.25, ... steps): every other sliver winds backwards, so ~50k contour edges radiate
// from corner 0 and every one of them passes through its pixel.
Mesh folded_fan_from_corner(const Plane& plane) {
  const double step = 2.0 * std::numbers::pi / (kCorners + 2);
  std::vector<glm::vec3> p{plane.at(0, 0)};
  for (int k = 1; k < kCorners; ++k) {
    const double a = step * (k + (k % 2 ? 0.75 : -0.75));
    p.push_back(plane.at(std::cos(a) - 1.0, std::sin(a)));
  }
  std::vector<glm::uvec3> t;
  for (std::uint32_t k = 1; k + 1 < std::uint32_t(kCorners); ++k) t.push_back({0, k, k + 1});
  return fan_mesh(std::move(p), std::move(t));
}

// The border of a fan is its ring: the ring's length from the mesh's own float corners.
double ring_length(const Mesh& mesh, std::uint32_t first, std::uint32_t count) {
  double length = 0;
  for (std::uint32_t k = 0; k < count; ++k)
    length += glm::length(mesh.position(first + (k + 1) % count) - mesh.position(first + k));
  return length;
}

// Orthographic, looking straight at the plane, 2.5 units of it high on 800x600 pixels.
Camera facing_camera(const Plane& plane, const glm::dvec2& centre) {
  const glm::dvec3 target = centre.x * plane.u + centre.y * plane.v;
  Camera c = testing::ortho_intrinsics(2.5, 800, 600);
  c = look_at(target + 10.0 * plane.normal, target, plane.v, c);
  c.near_plane = 1.0;
  c.far_plane = 20.0;
  return c;
}

// Quadratic work on these meshes took minutes; linear takes a second or two. The tests bound
// the work by its counters (pair tests per feature, the search's work units), not by the
// clock, which a loaded machine or a sanitizer stretches.

struct Drawn {
  VisibilityResult result;
  std::vector<FeatureEdge> features;
  std::size_t contours = 0;
};

Drawn resolve_front_view(const Mesh& mesh, const Camera& camera) {
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);
  const testing::TestFeatures f = testing::test_features(mesh, topology, camera);
  Drawn d;
  d.features = f.all;
  d.contours = f.contours.size();
  d.result = resolve_visibility(mesh, topology, scene, camera, d.features, f.occluders);
  return d;
}

double visible_border_px(const Camera& camera, const Drawn& d) {
  double px = 0;
  for (const EdgePiece& p : d.result.pieces)
    if (p.qi == 0 && d.features[p.feature].type == LineType::border)
      px += piece_length_px(camera, d.features[p.feature], p);
  return px;
}

// Every border of a flat fan faces the eye with nothing in front: it is all visible.
void expect_whole_border_visible(const Mesh& mesh, const Camera& camera, double ring_world_length) {
  const Drawn d = resolve_front_view(mesh, camera);
  const double px_per_unit = camera.height / camera.ortho_height;
  EXPECT_NEAR(visible_border_px(camera, d) / (ring_world_length * px_per_unit), 1.0, 1e-6);
  // Near-linear work, where all pairs would be 100k tests per feature.
  EXPECT_LT(double(d.result.stats.crossing_tests) / double(d.result.stats.features), 1000.0);
}

TEST(HostileFans, DiskFannedFromACornerShowsItsWholeBorder) {
  const Mesh mesh = disk_fanned_from_corner(kFlat);
  expect_whole_border_visible(mesh, facing_camera(kFlat, {-1.0, 0.0}), ring_length(mesh, 0, kCorners));
}

TEST(HostileFans, StarFannedFromItsCentreShowsItsWholeBorder) {
  const Mesh mesh = star_fanned_from_centre(kFlat);
  expect_whole_border_visible(mesh, facing_camera(kFlat, {0.0, 0.0}), ring_length(mesh, 1, kCorners));
}

// The case that made the crossing grid quadratic: every contour passes through corner 0.
TEST(HostileFans, ContoursRadiatingFromOneCornerStayNearLinear) {
  const Mesh mesh = folded_fan_from_corner(kFlat);
  const Camera camera = facing_camera(kFlat, {-1.0, 0.0});
  const Drawn d = resolve_front_view(mesh, camera);
  ASSERT_GT(d.contours, 45'000u);  // between the slivers winding either way
  const VisibilityStats& s = d.result.stats;
  EXPECT_GT(s.crowded_cells, 0u);
  // Near-linear: a few hundred pair tests per feature, where all pairs would be 200k.
  EXPECT_LT(double(s.crossing_tests) / double(s.features), 1000.0);
  const double px_per_unit = camera.height / camera.ortho_height;
  EXPECT_NEAR(visible_border_px(camera, d) / (ring_length(mesh, 0, kCorners) * px_per_unit), 1.0, 1e-6);
}

// The same split rule cannot change the answer on an ordinary mesh: no cell is crowded there.
TEST(HostileFans, OrdinaryMeshesHaveNoCrowdedCells) {
  const Mesh mesh = make_torus(1.0, 0.4, 96, 48);
  Camera camera = testing::perspective_intrinsics(800, 600, 40.0);
  camera = look_at({0.5, 2.0, 3.5}, {0, 0, 0}, {0, 1, 0}, camera);
  camera.near_plane = 0.1;
  camera.far_plane = 100.0;
  const Drawn d = resolve_front_view(mesh, camera);
  EXPECT_GT(d.result.stats.crossing_splits, 0u);
  EXPECT_EQ(d.result.stats.crowded_cells, 0u);
  EXPECT_EQ(d.result.stats.crowded_cell_splits, 0u);
}

// The star's border is 100000 spikes 0.5 units long, 0.015 px apart at the rim: long occluders
// lying densely side by side. Quadtrees down to kSaturatedCellPx along every spike took
// quadratic time and memory (a 1M-corner star: minutes and 10 GB); the quadtree budget
// leaves the densest squares to rays.
TEST(HostileFans, DenseSpikesStayWithinTheQuadtreeBudget) {
  const Mesh mesh = star_fanned_from_centre(kFlat);
  const Camera camera = facing_camera(kFlat, {0.0, 0.0});
  const Drawn d = resolve_front_view(mesh, camera);
  const VisibilityStats& s = d.result.stats;
  EXPECT_GT(s.squares_saturated_by_budget, 0u);
  EXPECT_LT(double(s.crossing_tests) / double(s.features), 1000.0);  // all pairs would be 100k
  const double px_per_unit = camera.height / camera.ortho_height;
  EXPECT_NEAR(visible_border_px(camera, d) / (ring_length(mesh, 1, kCorners) * px_per_unit), 1.0, 1e-6);
}

// Squares left to rays give the answer the crossing tests give: a smaller star, partly behind
// a bar, resolved with a tiny quadtree budget and with an unlimited one.
TEST(HostileFans, SquaresLeftToRaysGiveTheSameVisibility) {
  constexpr std::uint32_t n = 20'000;
  std::vector<glm::vec3> p{glm::vec3(0.0f)};
  for (std::uint32_t k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n, r = k % 2 ? 0.5 : 1.0;
    p.push_back(kFlat.at(r * std::cos(a), r * std::sin(a)));
  }
  std::vector<glm::uvec3> t;
  for (std::uint32_t k = 0; k < n; ++k) t.push_back({0, 1 + k, 1 + (k + 1) % n});
  Mesh mesh = fan_mesh(std::move(p), std::move(t));
  append_mesh(mesh, make_box({-0.3, -1.2, 0.5}, {0.3, 1.2, 1.0}));  // between the eye and the star
  const Camera camera = facing_camera(kFlat, {0.0, 0.0});
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);
  const testing::TestFeatures f = testing::test_features(mesh, topology, camera);
  const auto star_border = [&](const VisibilityResult& r, bool visible) {
    double px = 0;
    for (const EdgePiece& piece : r.pieces) {
      const FeatureEdge& e = f.all[piece.feature];
      if (e.type == LineType::border && std::abs(e.a.z) < 1e-9 && (piece.qi == 0) == visible)
        px += piece_length_px(camera, e, piece);
    }
    return px;
  };
  VisibilityOptions tiny = testing::exact_all_levels(), unlimited = tiny;
  tiny.max_quad_entries = 50'000;
  unlimited.max_quad_entries = std::size_t(1) << 40;
  const VisibilityResult rays = resolve_visibility(mesh, topology, scene, camera, f.all, f.occluders, tiny);
  const VisibilityResult pairs = resolve_visibility(mesh, topology, scene, camera, f.all, f.occluders, unlimited);
  ASSERT_GT(rays.stats.squares_saturated_by_budget, 0u);
  ASSERT_EQ(pairs.stats.squares_saturated_by_budget, 0u);
  const double visible = star_border(pairs, true), hidden = star_border(pairs, false);
  ASSERT_GT(hidden, 0.1 * (visible + hidden));  // the bar hides a good part
  EXPECT_NEAR(star_border(rays, true) / visible, 1.0, 1e-3);
  EXPECT_NEAR(star_border(rays, false) / hidden, 1.0, 1e-3);
}

IntersectionSearch search(const Mesh& mesh, const IntersectionOptions& options = {}) {
  return search_intersection_lines(mesh, build_topology(mesh), options);
}

// Slivers sharing a corner whose fan winds once are skipped a whole subtree at a time.
TEST(HostileFans, FansOfSliversNeedNoPairTests) {
  for (const Mesh& mesh : {disk_fanned_from_corner(kTilted), star_fanned_from_centre(kTilted)}) {
    const IntersectionSearch s = search(mesh);
    EXPECT_TRUE(s.lines.empty());
    EXPECT_FALSE(s.stats.budget_exhausted);
    EXPECT_LT(s.stats.work, 10 * mesh.triangle_count());
  }
}

// n long thin slivers through one region, in parallel planes z = x + h_i: every pair of boxes
// overlaps, no two slivers meet.
Mesh crossing_slivers(int n) {
  std::vector<glm::vec3> p;
  std::vector<glm::uvec3> t;
  for (int i = 0; i < n; ++i) {
    const double a = std::numbers::pi * (i + 0.5) / n, h = 1e-4 * i;
    const glm::dvec2 d(std::cos(a), std::sin(a)), side(-1e-3 * std::sin(a), 1e-3 * std::cos(a));
    for (const glm::dvec2 q : {d, -d, -d + side}) p.push_back(glm::vec3(q.x, q.y, q.x + h));
    const auto first = std::uint32_t(3 * i);
    t.push_back({first, first + 1, first + 2});
  }
  return fan_mesh(std::move(p), std::move(t));
}

TEST(HostileFans, OverlappingSliversStopAtTheBudgetAndSaySo) {
  const Mesh mesh = crossing_slivers(2000);
  const IntersectionSearch s = search(mesh);
  EXPECT_TRUE(s.stats.budget_exhausted);
  EXPECT_TRUE(s.lines.empty());
  EXPECT_EQ(s.stats.work_budget, IntersectionOptions{}.min_work);
  EXPECT_LE(s.stats.work, s.stats.work_budget + 8192);  // stops within one flush of the limit
  EXPECT_NE(intersection_budget_warning(s.stats).find("--lines"), std::string::npos);
  // When the budget runs out, the pairs looked at do not depend on the threads.
  const IntersectionSearch again = search(mesh);
  EXPECT_EQ(again.stats.work, s.stats.work);
  EXPECT_EQ(again.stats.box_pairs, s.stats.box_pairs);

  // With room enough, the same search completes, still with nothing found.
  IntersectionOptions roomy;
  roomy.min_work = std::size_t(1) << 30;
  const IntersectionSearch full = search(mesh, roomy);
  EXPECT_FALSE(full.stats.budget_exhausted);
  EXPECT_TRUE(full.lines.empty());
  EXPECT_GT(full.stats.box_pairs, 1'000'000u);  // nearly all 2M pairs overlap
}

// Clean meshes stay far below the budget: it is 256 units per face, they use about 30 to 50.
TEST(HostileFans, CleanMeshesUseAFractionOfTheBudget) {
  for (const Mesh& mesh : {make_blob(200'000, 3), make_torus(1.0, 0.4, 200, 100)}) {
    const IntersectionSearch s = search(mesh);
    EXPECT_FALSE(s.stats.budget_exhausted);
    EXPECT_LT(double(s.stats.work) / double(s.stats.faces), 64.0);
  }
  // A bar through a torus (in the xz plane): real lines, and still within budget.
  Mesh scene = make_torus(1.0, 0.4, 64, 32);
  append_mesh(scene, make_box({-2.0, -0.1, -0.1}, {2.0, 0.1, 0.1}));  // a bar through the tube twice
  const IntersectionSearch s = search(scene);
  EXPECT_FALSE(s.stats.budget_exhausted);
  EXPECT_FALSE(s.lines.empty());
}

}  // namespace
}  // namespace lw
