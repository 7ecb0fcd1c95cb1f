// Suggestive contours leave out runs shorter than a length in the image (the specks of noisy
// meshes): exactly the runs of the unfiltered drawing whose image length is below it, as this
// test finds them on its own (segments meeting end to end at the same point, lengths measured
// with the camera), and nothing else.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "geometry/camera.h"
#include "geometry/curvature.h"
#include "geometry/primitives.h"
#include "geometry/topology.h"
#include "lines/extract.h"

namespace lw {
namespace {

using Ends = std::array<double, 6>;

Ends ends_of(const FeatureEdge& fe) { return {fe.a.x, fe.a.y, fe.a.z, fe.b.x, fe.b.y, fe.b.z}; }

// Image length of each segment's run, by a union-find over shared end points.
std::vector<double> run_lengths(const std::vector<FeatureEdge>& lines, const Camera& camera) {
  std::vector<std::size_t> parent(lines.size());
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  const auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i];
    return i;
  };
  std::map<std::array<double, 3>, std::size_t> first_at;
  for (std::size_t i = 0; i < lines.size(); ++i)
    for (const glm::dvec3& p : {lines[i].a, lines[i].b}) {
      const auto [it, inserted] = first_at.insert({{p.x, p.y, p.z}, i});
      if (!inserted) parent[root(i)] = root(it->second);
    }
  const Projector projector(camera);
  std::vector<double> run(lines.size(), 0.0);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const ImagePoint a = projector.project(lines[i].a), b = projector.project(lines[i].b);
    run[root(i)] += std::hypot(a.x - b.x, a.y - b.y);
  }
  std::vector<double> out(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) out[i] = run[root(i)];
  return out;
}

TEST(SuggestiveRuns, ShortRunsAndOnlyThoseAreLeftOut) {
  const Mesh blob = make_blob(60000, 3);  // bumps plus per-vertex noise: many specks
  const Topology topology = build_topology(blob);
  const Curvature curvature = compute_curvature(blob, topology);
  Camera intrinsics;
  intrinsics.width = 1200;
  intrinsics.height = 900;
  const Camera camera = frame_points(blob.positions, ViewAngles{30, 20}, intrinsics);
  ExtractOptions o;
  o.types = LineTypeSet{}.add(LineType::suggestive);
  o.suggestive_min_length_px = 0.0;
  const std::vector<FeatureEdge> all = extract_feature_lines(blob, topology, camera, o, &curvature);
  const std::vector<double> runs = run_lengths(all, camera);
  for (const double min_px : {5.0, 10.0, 40.0}) {
    o.suggestive_min_length_px = min_px;
    const std::vector<FeatureEdge> kept = extract_feature_lines(blob, topology, camera, o, &curvature);
    std::vector<Ends> expected, got;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (runs[i] >= min_px) expected.push_back(ends_of(all[i]));
    for (const FeatureEdge& fe : kept) got.push_back(ends_of(fe));
    EXPECT_EQ(got, expected) << "min " << min_px << " px";
    // The blob has both: specks that go, and long suggestive contours that stay.
    EXPECT_LT(kept.size(), all.size()) << "min " << min_px << " px";
    EXPECT_GT(kept.size(), 0u) << "min " << min_px << " px";
  }
}

TEST(SuggestiveRuns, ALengthBeyondTheImageLeavesNothing) {
  const Mesh torus = make_torus(1.0, 0.35, 96, 48);
  const Topology topology = build_topology(torus);
  Camera intrinsics;
  intrinsics.width = 400;
  intrinsics.height = 300;
  const Camera camera = look_at({1.5, 3.0, 5.0}, {0, 0, 0}, {0, 1, 0}, intrinsics);
  ExtractOptions o;
  o.types = LineTypeSet{}.add(LineType::suggestive);
  EXPECT_FALSE(extract_feature_lines(torus, topology, camera, o).empty());
  // No run in a 400 x 300 image comes near a million pixels.
  o.suggestive_min_length_px = 1e6;
  EXPECT_TRUE(extract_feature_lines(torus, topology, camera, o).empty());
}

}  // namespace
}  // namespace lw
