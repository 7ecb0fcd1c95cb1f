// Smooth contours on the view mesh (lines/view_mesh.h): known answers from the analytic
// sphere and torus, whose contours and visibility are computed in closed form in the test
// support (tests/support/analytic_torus.h), not by the library.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "analytic_torus.h"
#include "geometry/normals.h"
#include "geometry/primitives.h"
#include "geometry/ray_scene.h"
#include "lines/chain.h"
#include "lines/extract.h"
#include "lines/view_mesh.h"
#include "lines/visibility.h"
#include "stroke_fixtures.h"

namespace lw {
namespace {

using testing::ContourSample;

// Every corner's normal from the exact surface normal at its vertex.
template <typename NormalOf>
Mesh with_exact_normals(Mesh m, NormalOf normal_of) {
  m.corner_normals.clear();
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) m.corner_normals.push_back(glm::vec3(normal_of(glm::dvec3(m.positions[t[k]]))));
  return m;
}

glm::dvec3 torus_normal(const glm::dvec3& p, double R) {
  const glm::dvec3 ring = R * glm::normalize(glm::dvec3(p.x, 0.0, p.z));
  return glm::normalize(p - ring);
}

Camera perspective(const glm::dvec3& eye, double fov = 40.0) {
  Camera intrinsics;
  intrinsics.fov_y_degrees = fov;
  intrinsics.width = 1024;
  intrinsics.height = 768;
  Camera camera = look_at(eye, {0, 0, 0}, {0, 1, 0}, intrinsics);
  camera.near_plane = 0.1;
  camera.far_plane = 100.0;
  return camera;
}

// The contour lines of a mesh as the pipeline draws them: on the view mesh for smooth modes,
// every level of hidden lines kept, exact chains.
struct Drawn {
  std::vector<Polyline> chains;
  VisibilityStats stats;
  std::optional<ViewMeshStats> view;
};

Drawn draw_contours(const Mesh& mesh, const Camera& camera, ContourMode mode) {
  const Topology topology = build_topology(mesh);
  ExtractOptions extract;
  extract.types = LineTypeSet{}.add(LineType::contour).add(LineType::border).add(LineType::nonmanifold);
  extract.contours = mode;
  const std::vector<glm::vec3> normals = contour_normals(mesh, topology, extract);
  std::optional<ViewMesh> view;
  if (mode != ContourMode::mesh) view = refine_for_view(mesh, topology, camera, normals);
  extract.corner_normals = normals;
  const RayScene input_scene(mesh);
  const RayScene scene = view ? view_rays(input_scene, *view) : RayScene(mesh);
  const std::vector<FeatureEdge> features = view ? extract_view_features(mesh, topology, *view, camera, extract)
                                                 : extract_feature_lines(mesh, topology, camera, extract);
  const ViewSurface surface = view ? view_surface(mesh, topology, *view) : ViewSurface(mesh, topology);
  VisibilityOptions visibility;
  visibility.max_qi = 1000;
  std::vector<std::uint8_t> smooth;
  if (view) smooth = smooth_contour_flags(surface, features);
  visibility.smooth_features = smooth;
  const VisibilityResult result = resolve_visibility(surface, scene, camera, features, features, visibility);
  Drawn drawn;
  drawn.chains = chain_pieces(camera, features, result.pieces);
  drawn.stats = result.stats;
  if (view) drawn.view = view->stats;
  return drawn;
}

// Distances from points every half pixel along the chains to a reference, sorted.
template <typename DistanceTo>
std::vector<double> distances_along(const std::vector<Polyline>& chains, DistanceTo distance_to) {
  std::vector<double> out;
  for (const Polyline& c : chains) {
    const std::size_t n = c.points.size();
    for (std::size_t i = 0; i + 1 < n + (c.closed ? 1 : 0); ++i) {
      const glm::dvec2 a(c.points[i]), b(c.points[(i + 1) % n]);
      const int steps = std::max(1, int(std::ceil(2.0 * glm::length(b - a))));
      for (int s = 0; s < steps; ++s) out.push_back(distance_to(a + (b - a) * (double(s) / steps)));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  return sorted[std::min(sorted.size() - 1, std::size_t(p * double(sorted.size())))];
}

double length_px(const std::vector<Polyline>& chains, bool visible) {
  double sum = 0;
  for (const Polyline& c : chains) {
    if (c.visible() != visible) continue;
    const std::size_t n = c.points.size();
    for (std::size_t i = 0; i + 1 < n + (c.closed ? 1 : 0); ++i)
      sum += glm::length(glm::dvec2(c.points[(i + 1) % n]) - glm::dvec2(c.points[i]));
  }
  return sum;
}

TEST(SmoothContours, IcosphereIsOneVisibleCircle) {
  const Mesh sphere = with_exact_normals(make_icosphere({0, 0, 0}, 1.0, 3), [](const glm::dvec3& p) { return glm::normalize(p); });
  ASSERT_EQ(sphere.triangle_count(), 1280u);
  for (const glm::dvec3 direction : {glm::dvec3(0.3, 0.5, 1.0), glm::dvec3(-1.0, 0.2, 0.1), glm::dvec3(0.0, 1.0, 0.01)}) {
    const Camera camera = perspective(4.0 * glm::normalize(direction));
    const Drawn drawn = draw_contours(sphere, camera, ContourMode::automatic);
    ASSERT_TRUE(drawn.view.has_value());
    // From distance 4 the contour is the circle of angular radius asin(1/4), centred.
    const double radius = std::tan(std::asin(0.25)) / std::tan(std::numbers::pi / 9.0) * 384.0;
    ASSERT_EQ(drawn.chains.size(), 1u);
    EXPECT_TRUE(drawn.chains[0].visible());
    EXPECT_TRUE(drawn.chains[0].closed);
    EXPECT_EQ(drawn.stats.hidden_px, 0.0);
    EXPECT_NEAR(length_px(drawn.chains, true), 2.0 * std::numbers::pi * radius, 0.015 * 2.0 * std::numbers::pi * radius);
    const glm::dvec2 centre(512.0, 384.0);
    const auto d = distances_along(drawn.chains, [&](glm::dvec2 q) { return std::abs(glm::length(q - centre) - radius); });
    EXPECT_LT(percentile(d, 0.99), 0.5);
    std::printf("icosphere: %.1f px visible (analytic %.1f), P99 %.3f px, max %.3f px, %zu of %zu faces inconsistent\n",
                length_px(drawn.chains, true), 2.0 * std::numbers::pi * radius, percentile(d, 0.99), d.back(),
                drawn.view->inconsistent_faces, drawn.view->faces);
  }
}

struct TorusView {
  glm::dvec3 eye;
};

void expect_torus_answers(const glm::dvec3& eye) {
  const testing::Torus analytic{1.0, 0.4};
  const Mesh torus = with_exact_normals(make_torus(1.0, 0.4, 48, 24), [](const glm::dvec3& p) { return torus_normal(p, 1.0); });
  const Camera camera = perspective(eye);
  const auto loops = testing::torus_contour(analytic, camera, 4096);
  ASSERT_EQ(loops.size(), 2u);
  for (const auto& loop : loops)  // the whole contour in the frame, so all of it is drawn
    for (const ContourSample& s : loop)
      ASSERT_TRUE(s.image.x > 0 && s.image.x < 1024 && s.image.y > 0 && s.image.y < 768);
  const testing::ContourLengths expected = testing::contour_lengths(loops);
  const Drawn drawn = draw_contours(torus, camera, ContourMode::automatic);
  const double visible = length_px(drawn.chains, true), hidden = length_px(drawn.chains, false);
  const auto d = distances_along(drawn.chains, [&](glm::dvec2 q) { return testing::distance_to_loops(q, loops); });
  std::printf("torus from (%.3f, %.3f, %.3f): visible %.1f px (analytic %.1f), hidden %.1f px (analytic %.1f), "
              "P99 %.3f px, max %.3f px, %zu of %zu faces inconsistent\n",
              eye.x, eye.y, eye.z, visible, expected.visible_px, hidden, expected.hidden_px, percentile(d, 0.99),
              d.empty() ? 0.0 : d.back(), drawn.view ? drawn.view->inconsistent_faces : 0, drawn.view ? drawn.view->faces : 0);
  EXPECT_NEAR(visible, expected.visible_px, 0.02 * expected.visible_px);
  // Hidden parts run from cusps, whose ends the chords place to within a pixel or two: 2% of
  // the whole contour (the issue's view has 31 px hidden of 2811 px).
  EXPECT_NEAR(hidden, expected.hidden_px, 0.02 * (expected.visible_px + expected.hidden_px));
  EXPECT_LT(percentile(d, 0.99), 1.0);
}

TEST(SmoothContours, TorusOfTheIssue) { expect_torus_answers({1.638, 2.294, 2.837}); }

TEST(SmoothContours, TorusFromSeveralViews) {
  // Distance 4.5 keeps the torus in the frame; from above the hole, from the side (its two
  // cusps and long hidden arcs), from behind, and almost straight down (two circles).
  for (const glm::dvec3 eye : {glm::dvec3(0.0, 3.5, 1.5), glm::dvec3(-2.5, 1.2, 2.0), glm::dvec3(3.0, 0.8, -0.5),
                               glm::dvec3(0.2, 4.0, 0.1)})
    expect_torus_answers(4.5 * glm::normalize(eye));
}

}  // namespace
}  // namespace lw
