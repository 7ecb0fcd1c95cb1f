#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "geometry/primitives.h"
#include "lines/chain.h"
#include "lines/visibility.h"
#include "test_visibility_support.h"

namespace lw {
namespace {

using testing::exact_all_levels;
using testing::test_features;

struct Scene {
  Mesh mesh;
  Topology topology;
  RayScene rays;
  explicit Scene(Mesh m) : mesh(std::move(m)), topology(build_topology(mesh)), rays(mesh) {}
};

// Ortho camera looking along `view` at `target` from far away.
Camera ortho_looking(const glm::dvec3& view, const glm::dvec3& target, double height, int w, int h) {
  Camera c = look_at(target - 20.0 * glm::normalize(view), target, {0, 1, 0}, testing::ortho_intrinsics(height, w, h));
  c.near_plane = 0.01;
  c.far_plane = 100;
  return c;
}

double world_length_where(std::span<const FeatureEdge> features, std::span<const EdgePiece> pieces,
                          auto&& predicate) {
  double sum = 0;
  for (const EdgePiece& p : pieces)
    if (predicate(p)) sum += testing::world_length(features[p.feature], p);
  return sum;
}

// A unit cube A in front of a larger box B, orthographic view along d = (-e1, -e2, -1).
// By hand: a point (x, y, z) of B is hidden by A where its ray toward the eye,
// (x + e1 s, y + e2 s, z + s), passes through A = [-.5,.5] x [.5,1.5] x [0,1], i.e. for
// s in [-z, 1 - z]. Only B's two top edges (y = 1, z = -2 and z = -4) pass behind A; on each
// the y condition holds for the whole s range, so x in [-0.5 - e1 (1 - z), 0.5 + e1 z]:
// hidden length 1 + e1 on each, with QI 2 (in and out of A). Faces -x, -y, -z of both boxes
// face away, so the edges between two of them are hidden by their own box (QI 1):
// B: 2 + 3 + 4 = 9, A: 1 + 1 + 1 = 3.
TEST(Visibility, UnitCubeHidesAnalyticLengthOfBackBoxEdges) {
  const double e1 = 0.1, e2 = 0.05;
  Mesh mesh = make_box({-2, -2, -4}, {2, 1, -2});  // B
  const std::size_t b_faces = mesh.triangle_count();
  append_mesh(mesh, make_box({-0.5, 0.5, 0}, {0.5, 1.5, 1}));  // A
  const Scene s(std::move(mesh));
  const Camera camera = ortho_looking({-e1, -e2, -1}, {0, 0, -1.5}, 8.0, 800, 800);
  const auto f = test_features(s.mesh, s.topology, camera);
  ASSERT_EQ(f.creases.size(), 24u);
  for (const bool cleanup : {false, true}) {
    VisibilityOptions options = exact_all_levels();
    options.cleanup = cleanup;
    const VisibilityResult r = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.creases, f.occluders, options);
    auto on_b = [&](const EdgePiece& p) { return f.creases[p.feature].faces[0] < b_faces; };
    const double behind_a = world_length_where(f.creases, r.pieces, [&](const EdgePiece& p) { return on_b(p) && p.qi == 2; });
    const double b_self = world_length_where(f.creases, r.pieces, [&](const EdgePiece& p) { return on_b(p) && p.qi == 1; });
    const double a_self = world_length_where(f.creases, r.pieces, [&](const EdgePiece& p) { return !on_b(p) && p.qi == 1; });
    const double deeper = world_length_where(f.creases, r.pieces, [&](const EdgePiece& p) { return p.qi > 2 || (!on_b(p) && p.qi > 1); });
    const double total = world_length_where(f.creases, r.pieces, [](const EdgePiece&) { return true; });
    EXPECT_NEAR(behind_a, 2 * (1 + e1), 1e-4 * 2 * (1 + e1)) << "cleanup " << cleanup;
    EXPECT_NEAR(b_self, 9.0, 9e-4);
    EXPECT_NEAR(a_self, 3.0, 3e-4);
    EXPECT_EQ(deeper, 0.0);
    EXPECT_NEAR(total, 12 * (4 + 3 + 2) / 3.0 + 12.0, 1e-9);  // everything is in view
    EXPECT_EQ(r.stats.disagreements, 0u);
  }
}

// The border of a plane behind a sphere is hidden where the sphere's shadow along the view
// falls on it: the sphere's projected diameter. The exact expectation is the tessellated
// sphere's own shadow, computed from its triangles; the diameter is checked loosely.
TEST(Visibility, SphereHidesPlaneBorderOverItsProjectedDiameter) {
  const double r = 0.5;
  const glm::dvec3 centre{0.0, 2.0, 1.0};
  Mesh mesh = make_plane(0, 0, 0, 4, 8);  // border square at x, y = +-2, z = 0
  const std::size_t plane_faces = mesh.triangle_count();
  append_mesh(mesh, make_icosphere(centre, r, 4));
  const Scene s(std::move(mesh));
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.03, 0.02, -1));
  const Camera camera = ortho_looking(d, {0, 0, 0}, 6.0, 600, 600);
  const auto f = test_features(s.mesh, s.topology, camera);

  // Shadow of the sphere along d on z = 0, cut by the line y = 2: union of triangle cuts.
  double lo = 1e300, hi = -1e300;
  for (std::uint32_t t = std::uint32_t(plane_faces); t < s.mesh.triangle_count(); ++t) {
    std::array<glm::dvec2, 3> q;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 v = s.mesh.corner(t, k);
      const glm::dvec3 on_plane = v - (v.z / d.z) * d;
      q[std::size_t(k)] = {on_plane.x, on_plane.y};
    }
    for (int k = 0; k < 3; ++k) {
      const glm::dvec2 a = q[std::size_t(k)], b = q[std::size_t((k + 1) % 3)];
      if ((a.y - 2.0) * (b.y - 2.0) > 0 || a.y == b.y) continue;
      const double x = a.x + (2.0 - a.y) / (b.y - a.y) * (b.x - a.x);
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
  }
  ASSERT_LT(lo, hi);
  EXPECT_NEAR(hi - lo, 2 * r, 0.01 * 2 * r);

  const VisibilityResult res = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.borders, f.occluders,
                                                  exact_all_levels());
  const double hidden = world_length_where(f.borders, res.pieces, [](const EdgePiece& p) { return p.qi > 0; });
  const double qi2 = world_length_where(f.borders, res.pieces, [](const EdgePiece& p) { return p.qi == 2; });
  EXPECT_NEAR(hidden, hi - lo, 1e-6);
  EXPECT_NEAR(qi2, hi - lo, 1e-6);
  // Hidden pieces lie on the top border, inside [lo, hi].
  for (const EdgePiece& p : res.pieces)
    if (p.qi > 0) {
      const FeatureEdge& e = f.borders[p.feature];
      EXPECT_EQ(e.a.y, 2.0);
      const double x0 = testing::point_at(e, p.t0).x, x1 = testing::point_at(e, p.t1).x;
      EXPECT_GE(std::min(x0, x1), lo - 1e-9);
      EXPECT_LE(std::max(x0, x1), hi + 1e-9);
    }
}

// A convex mesh's mesh contour is its silhouette: all of it is visible, nothing self-occludes.
TEST(Visibility, ContourOfConvexMeshIsVisibleEverywhere) {
  const std::vector<std::pair<std::string, Mesh>> meshes = {
      {"icosphere", make_icosphere({0.1, 0.2, 0.3}, 1.0, 3)},
      {"uv_sphere", make_uv_sphere({0, 0, 0}, 2.0, 40, 80)},
      {"box", make_box({-1, -2, -0.5}, {1, 1, 0.5})},
      {"cylinder", make_cylinder(0.7, -1, 1, 64, false)},
  };
  const std::vector<ViewAngles> views = {{30, 20}, {-70, 45}, {200, -10}, {10, 80}};
  for (const auto& [name, mesh] : meshes) {
    const Scene s(mesh);
    for (const Camera& intrinsics : {testing::perspective_intrinsics(), testing::ortho_intrinsics(2, 640, 480)})
      for (const ViewAngles& view : views) {
        const Camera camera = frame_bounds(mesh_bounds(s.mesh), view, intrinsics);
        const auto f = test_features(s.mesh, s.topology, camera);
        ASSERT_FALSE(f.contours.empty());
        const VisibilityResult r =
            resolve_visibility(s.mesh, s.topology, s.rays, camera, f.contours, f.occluders, exact_all_levels());
        double total = 0;
        for (const FeatureEdge& e : f.contours) total += testing::image_length(camera, e, 0, 1);
        for (const EdgePiece& p : r.pieces) EXPECT_EQ(p.qi, 0) << name << " feature " << p.feature;
        EXPECT_EQ(r.stats.features_in_view, f.contours.size()) << name;
        EXPECT_NEAR(r.stats.visible_px_exact, total, 1e-9 * total) << name;
        EXPECT_EQ(r.stats.hidden_px_exact, 0.0) << name;
      }
  }
}

// The fast path (one ray per piece) against 200 rays per edge, in exact mode.
TEST(Visibility, AgreesWithDenseSamplingReference) {
  Mesh boxes = make_box({-1, -1, -1}, {1, 1, 1});
  append_mesh(boxes, make_box({-0.3, -0.2, 1.2}, {0.6, 0.5, 2.0}));
  Mesh sphere_plane = make_plane(0, 0, -1.2, 4, 6);
  append_mesh(sphere_plane, make_uv_sphere({0.3, 0.2, 0}, 1.0, 24, 48));
  Mesh spheres = make_icosphere({0, 0, 0}, 1.0, 3);
  append_mesh(spheres, make_icosphere({0.9, -0.2, 0.1}, 0.6, 3));  // intersecting: pierce points
  const std::vector<std::pair<std::string, Mesh>> meshes = {
      {"spheres", spheres},
      {"sphere_plane", sphere_plane},
      {"torus", make_torus(1.0, 0.35, 64, 24)},
      {"boxes", boxes},
      {"blob", make_blob(20000, 3)},
  };
  for (const auto& [name, mesh] : meshes) {
    const Scene s(mesh);
    for (const ViewAngles& view : {ViewAngles{30, 25}, ViewAngles{-120, 50}}) {
      const Camera camera = frame_bounds(mesh_bounds(s.mesh), view, testing::perspective_intrinsics());
      const auto f = test_features(s.mesh, s.topology, camera);
      VisibilityOptions exact;
      exact.cleanup = false;
      const VisibilityResult r = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.all, f.occluders, exact);
      const double reference = testing::reference_visible_px(s.mesh, s.topology, s.rays, camera, f.all);
      ASSERT_GT(reference, 0) << name;
      EXPECT_NEAR(r.stats.visible_px_exact, reference, 0.005 * reference) << name << " view " << view.azimuth_degrees;
      EXPECT_NEAR(testing::pieces_px(camera, f.all, r.pieces), r.stats.visible_px_exact, 1e-9 * reference);
      // Cleanup changes only sub-pixel amounts per event.
      const VisibilityResult rc = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.all, f.occluders);
      EXPECT_NEAR(rc.stats.visible_px, reference, 0.005 * reference) << name;
      EXPECT_EQ(rc.stats.visible_px_exact, r.stats.visible_px_exact);
      EXPECT_LE(std::abs(rc.stats.visible_px - rc.stats.visible_px_exact),
                0.5 * double(rc.stats.gaps_bridged + rc.stats.specks_hidden + rc.stats.specks_dropped) + 1e-9);
      if (name == "torus") {
        EXPECT_GT(r.stats.hidden_px_exact, 0.03 * reference);  // it does hide itself
      }
      if (name == "spheres") {
        EXPECT_GT(r.stats.pierce_splits, 0u);
      }
    }
  }
}

struct Drawing {
  std::vector<EdgePiece> pieces;
  std::vector<std::array<double, 4>> ends;  // image x, y of both ends, per piece
};

Drawing draw(const Mesh& mesh, const Camera& camera, const VisibilityOptions& options = {}) {
  const Scene s(mesh);
  const auto f = test_features(s.mesh, s.topology, camera);
  Drawing d;
  d.pieces = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.all, f.occluders, options).pieces;
  for (const EdgePiece& p : d.pieces) {
    const ImagePoint a = project(camera, testing::point_at(f.all[p.feature], p.t0));
    const ImagePoint b = project(camera, testing::point_at(f.all[p.feature], p.t1));
    d.ends.push_back({a.x, a.y, b.x, b.y});
  }
  return d;
}

Mesh scaled(Mesh mesh, double k) {
  for (glm::vec3& p : mesh.positions) p = glm::vec3(glm::dvec3(p) * k);
  return mesh;
}

Camera scaled(Camera c, double k) {
  c.world_from_camera[3] = glm::dvec4(glm::dvec3(c.world_from_camera[3]) * k, 1.0);
  c.ortho_height *= k;
  c.near_plane *= k;
  c.far_plane *= k;
  return c;
}

void expect_same_drawing(const Drawing& a, const Drawing& b, double tol_px, const std::string& what) {
  ASSERT_EQ(a.pieces.size(), b.pieces.size()) << what;
  for (std::size_t i = 0; i < a.pieces.size(); ++i) {
    EXPECT_EQ(a.pieces[i].feature, b.pieces[i].feature) << what;
    EXPECT_EQ(a.pieces[i].qi, b.pieces[i].qi) << what;
    for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(a.ends[i][k], b.ends[i][k], tol_px) << what << " piece " << i;
  }
}

// Scaling the scene and camera together leaves the drawing alone. The box scene's coordinates
// are exact in float at all three scales (1000 * dyadic numbers, times 1e-3 or 1e3), so any
// difference would be the algorithm's; the curved meshes are scaled by 2^-10 and 2^10, exact
// in float too.
TEST(Visibility, ScalingTheSceneGivesTheSameDrawing) {
  Mesh boxes = make_box({-2000, -2000, -4000}, {2000, 1000, -2000});
  append_mesh(boxes, make_box({-500, 500, 0}, {500, 1500, 1000}));
  append_mesh(boxes, make_plane(250, -500, 500, 1500, 3));
  const Camera box_camera = look_at({3000, 4000, 12000}, {0, 0, -1000}, {0, 1, 0}, [] {
    Camera c = testing::perspective_intrinsics();
    c.near_plane = 10, c.far_plane = 100000;
    return c;
  }());
  const Drawing base = draw(boxes, box_camera);
  ASSERT_GT(base.pieces.size(), 20u);
  for (const double k : {1e-3, 1e3}) expect_same_drawing(base, draw(scaled(boxes, k), scaled(box_camera, k)), 1e-6, "boxes");

  Mesh curved = make_torus(1.0, 0.35, 48, 20);
  append_mesh(curved, make_icosphere({0.4, 0.3, 0.5}, 0.45, 3));
  for (const Camera& intrinsics : {testing::perspective_intrinsics(), testing::ortho_intrinsics(3, 800, 600)}) {
    const Camera camera = frame_bounds(mesh_bounds(curved), {35, 30}, intrinsics);
    for (const bool cleanup : {true, false}) {
      VisibilityOptions options;
      options.cleanup = cleanup;
      options.max_qi = 5;
      const Drawing ref = draw(curved, camera, options);
      ASSERT_GT(ref.pieces.size(), 50u);
      for (const double k : {1.0 / 1024, 1024.0})
        expect_same_drawing(ref, draw(scaled(curved, k), scaled(camera, k), options), 1e-6, "torus+sphere");
    }
  }
}

// Parts outside the image are cut at its edge: a plane straddling the right image edge.
TEST(Visibility, ClipsToTheImageRectangle) {
  const Scene s(make_plane(2, 0, 0, 2, 4));  // x in [1, 3], y in [-1, 1]
  Camera camera = ortho_looking({0, 0, -1}, {0, 0, 0}, 4.0, 400, 400);  // x, y in [-2, 2], 100 px/unit
  const auto f = test_features(s.mesh, s.topology, camera);
  const VisibilityResult r = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.borders, f.occluders);
  // Left border (2 units) and the halves of top and bottom inside the image (1 unit each).
  EXPECT_NEAR(r.stats.visible_px, 400.0, 1e-6);
  EXPECT_NEAR(testing::pieces_px(camera, f.borders, r.pieces), 400.0, 1e-6);
  for (const EdgePiece& p : r.pieces)
    for (const double t : {p.t0, p.t1}) {
      const ImagePoint q = project(camera, testing::point_at(f.borders[p.feature], t));
      EXPECT_GE(q.x, -1e-9);
      EXPECT_LE(q.x, 400 + 1e-9);
    }
}

// Lines running behind the eye are cut at the near plane, never projected from behind it.
TEST(Visibility, ClipsAtTheNearPlane) {
  const Scene s(make_plane(0, 0, 0, 20, 10));  // a floor under the camera, reaching behind it
  Camera intrinsics = testing::perspective_intrinsics(640, 480, 60);
  intrinsics.near_plane = 0.5;
  intrinsics.far_plane = 100;
  const Camera camera = look_at({0.3, 0.2, 0.5}, {0.3, 10, 0.2}, {0, 0, 1}, intrinsics);
  const auto f = test_features(s.mesh, s.topology, camera);
  // The creases are none; draw the plane's interior edges as if they were lines.
  std::vector<FeatureEdge> lines;
  for (std::uint32_t e = 0; e < s.topology.edges.size(); ++e)
    lines.push_back(testing::edge_feature(s.mesh, s.topology, e, LineType::material));
  const VisibilityResult r = resolve_visibility(s.mesh, s.topology, s.rays, camera, lines, f.occluders);
  ASSERT_FALSE(r.pieces.empty());
  for (const EdgePiece& p : r.pieces)
    for (const double t : {p.t0, p.t1}) {
      const ImagePoint q = project(camera, testing::point_at(lines[p.feature], t));
      EXPECT_GE(q.depth, 0.5 * (1 - 1e-9));
      EXPECT_GE(q.x, -1e-6);
      EXPECT_LE(q.x, 640 + 1e-6);
      EXPECT_GE(q.y, -1e-6);
      EXPECT_LE(q.y, 480 + 1e-6);
    }
}

// QI selection: visible only by default, [min_qi, max_qi] otherwise.
TEST(Visibility, SelectsQiLevels) {
  Mesh mesh = make_box({-2, -2, -4}, {2, 1, -2});
  append_mesh(mesh, make_box({-0.5, 0.5, 0}, {0.5, 1.5, 1}));
  const Scene s(std::move(mesh));
  const Camera camera = ortho_looking({-0.1, -0.05, -1}, {0, 0, -1.5}, 8.0, 800, 800);
  const auto f = test_features(s.mesh, s.topology, camera);
  auto qis = [&](int lo, int hi) {
    VisibilityOptions o;
    o.min_qi = lo, o.max_qi = hi;
    std::vector<int> out;
    for (const EdgePiece& p : resolve_visibility(s.mesh, s.topology, s.rays, camera, f.creases, f.occluders, o).pieces)
      out.push_back(p.qi);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  };
  EXPECT_EQ(qis(0, 0), std::vector<int>({0}));
  EXPECT_EQ(qis(0, 1000), std::vector<int>({0, 1, 2}));
  EXPECT_EQ(qis(1, 1000), std::vector<int>({1, 2}));
  EXPECT_EQ(qis(2, 2), std::vector<int>({2}));
  VisibilityOptions bad;
  bad.min_qi = 2, bad.max_qi = 1;
  EXPECT_THROW(resolve_visibility(s.mesh, s.topology, s.rays, camera, f.creases, f.occluders, bad), InputError);
}

// A finely tessellated sphere with per-vertex radial noise of a third of an edge: its mesh
// contour zigzags and folds over itself, as scanned meshes do.
Mesh noisy_sphere(int rings, int segments, double noise_per_edge) {
  Mesh m = make_uv_sphere({0, 0, 0}, 1.0, rings, segments);
  const double edge = 3.14159265358979323846 / rings;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    std::uint64_t h = (i + 1) * 0x9e3779b97f4a7c15ULL;
    h ^= h >> 31, h *= 0xbf58476d1ce4e5b9ULL, h ^= h >> 29;
    const double u = double(h % 100000) / 100000.0 - 0.5;
    m.positions[i] = glm::vec3(glm::dvec3(m.positions[i]) * (1.0 + noise_per_edge * edge * u));
  }
  return m;
}

// Cleanup on a finely tessellated noisy mesh: the exact drawing flickers in sub-pixel bits,
// the cleaned one has fewer pieces, and the lengths differ by less than the events removed.
TEST(Visibility, CleanupRemovesSubPixelFlickerOnFineMeshes) {
  const Scene s(noisy_sphere(120, 240, 0.35));
  const Camera camera = frame_bounds(mesh_bounds(s.mesh), {20, 15}, testing::perspective_intrinsics(1024, 1024));
  const auto f = test_features(s.mesh, s.topology, camera);
  VisibilityOptions exact = exact_all_levels();
  VisibilityOptions clean;
  clean.max_qi = 1000;
  const VisibilityResult a = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.contours, f.occluders, exact);
  const VisibilityResult b = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.contours, f.occluders, clean);
  const std::size_t events = b.stats.gaps_bridged + b.stats.specks_hidden + b.stats.specks_dropped;
  EXPECT_GT(events, 10u);
  EXPECT_LT(b.pieces.size(), a.pieces.size());
  EXPECT_LE(std::abs(b.stats.visible_px - b.stats.visible_px_exact), 0.5 * double(events));
  EXPECT_EQ(b.stats.visible_px_exact, a.stats.visible_px_exact);
  // No visible run shorter than min_visible_px survives between hidden pieces of one edge.
  for (std::size_t i = 1; i + 1 < b.pieces.size(); ++i) {
    const EdgePiece &p = b.pieces[i - 1], &q = b.pieces[i], &n = b.pieces[i + 1];
    if (q.qi == 0 && p.feature == q.feature && n.feature == q.feature && p.qi > 0 && n.qi > 0) {
      EXPECT_GE(piece_length_px(camera, f.contours[q.feature], q), 0.5);
    }
  }
  std::printf("noisy sphere contours: %zu pieces exact, %zu cleaned; visible %.1f px exact, %.1f px cleaned; "
              "%zu gaps bridged, %zu specks hidden, %zu dropped\n",
              a.pieces.size(), b.pieces.size(), a.stats.visible_px_exact, b.stats.visible_px, b.stats.gaps_bridged,
              b.stats.specks_hidden, b.stats.specks_dropped);
}

}  // namespace
}  // namespace lw
