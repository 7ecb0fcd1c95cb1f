// Timing of visibility and chaining on a large smooth mesh. Disabled by default (it builds a
// 1M-triangle scene); run with --gtest_also_run_disabled_tests --gtest_filter='*Bench*'.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "geometry/primitives.h"
#include "lines/chain.h"
#include "lines/visibility.h"
#include "test_visibility_support.h"

namespace lw {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(VisibilityBench, DISABLED_Blob1M2048) {
  auto t0 = std::chrono::steady_clock::now();
  const Mesh mesh = make_blob(1'000'000);
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);
  const Camera camera = frame_bounds(mesh_bounds(mesh), {30, 20}, testing::perspective_intrinsics(2048, 2048));
  const auto f = testing::test_features(mesh, topology, camera);
  std::printf("setup %.3f s: %zu triangles, %zu contour, %zu border, %zu crease edges\n", seconds_since(t0),
              mesh.triangle_count(), f.contours.size(), f.borders.size(), f.creases.size());
  for (const bool cleanup : {true, false}) {
    for (int rep = 0; rep < 3; ++rep) {
      VisibilityOptions options;
      options.cleanup = cleanup;
      t0 = std::chrono::steady_clock::now();
      const VisibilityResult r = resolve_visibility(mesh, topology, scene, camera, f.all, f.occluders, options);
      const double tv = seconds_since(t0);
      t0 = std::chrono::steady_clock::now();
      const std::vector<Polyline> chains = chain_pieces(camera, f.all, r.pieces);
      const double tc = seconds_since(t0);
      double length = 0, longest = 0;
      std::size_t closed = 0;
      for (const Polyline& c : chains) {
        const double l = polyline_length_2d(c);
        length += l, longest = std::max(longest, l), closed += c.closed;
      }
      const VisibilityStats& s = r.stats;
      std::printf(
          "cleanup=%d: visibility %.3f s, chaining %.3f s | %zu features in view, %zu crossings, %zu pierces, "
          "%zu rays, %zu disagreements, %zu pieces | visible %.1f px exact, %.1f px cleaned (%zu bridged, %zu "
          "specks hidden, %zu dropped) | %zu chains (%zu closed), %.1f px, longest %.1f px\n",
          int(cleanup), tv, tc, s.features_in_view, s.crossing_splits, s.pierce_splits, s.rays, s.disagreements,
          r.pieces.size(), s.visible_px_exact, s.visible_px, s.gaps_bridged, s.specks_hidden, s.specks_dropped,
          chains.size(), closed, length, longest);
      EXPECT_NEAR(length, s.visible_px, 1e-6 * s.visible_px);
    }
  }
}

}  // namespace
}  // namespace lw
