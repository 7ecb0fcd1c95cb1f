// Long chains: contours of fine meshes come out as long strokes after tidying (tidy_chains),
// while the exact pieces and lengths stay as visibility found them.
// With LINEWORK_TEST_SVG=FOLDER set, the mesh cases write their chains there as SVG to look at.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "geometry/error.h"
#include "geometry/primitives.h"
#include "lines/chain.h"
#include "lines/visibility.h"
#include "test_visibility_support.h"

namespace lw {
namespace {

using testing::test_features;

constexpr double kJoin = 2.0;  // the render command's default --join

double total_length(const std::vector<Polyline>& chains) {
  double sum = 0;
  for (const Polyline& c : chains) sum += polyline_length_2d(c);
  return sum;
}

double longest(const std::vector<Polyline>& chains) {
  double best = 0;
  for (const Polyline& c : chains) best = std::max(best, polyline_length_2d(c));
  return best;
}

// ---- tidy_chains on hand-made strands (d = 2 px) ----

Polyline strand(glm::dvec2 from, glm::dvec2 to, int segments, int qi = 0) {
  Polyline line;
  line.qi = qi;
  for (int k = 0; k <= segments; ++k) {
    const glm::dvec2 p = from + (to - from) * (double(k) / segments);
    line.points.push_back({p.x, p.y, 5.0});
  }
  return line;
}

TEST(TidyChains, FoldedEndsAreCutBackAndJoined) {
  // A fold: A runs to x = 100, B starts back at x = 95, a pixel beside it. B (longer) is kept
  // whole; A's last 5 px lie along B's head and go; A's new end (95, 0) joins B's start (95, 1).
  const std::vector<Polyline> in = {strand({0, 0}, {100, 0}, 20), strand({95, 1}, {200, 1}, 21)};
  TidyReport report;
  const std::vector<Polyline> out = tidy_chains(in, kJoin, &report);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].closed);
  EXPECT_NEAR(polyline_length_2d(out[0]), 95.0 + 1.0 + 105.0, 1e-5);
  EXPECT_EQ(out[0].points.front(), glm::dvec3(0, 0, 5));  // A first, forward: input order
  EXPECT_EQ(out[0].points.back(), glm::dvec3(200, 1, 5));
  EXPECT_EQ(report.trimmed_ends, 1u);
  EXPECT_NEAR(report.trimmed_px, 5.0, 1e-5);
  EXPECT_EQ(report.joins, 1u);
  EXPECT_NEAR(report.joined_px, 1.0, 1e-5);
  EXPECT_EQ(report.dropped_chains, 0u);
  // Distance 0: untouched.
  const std::vector<Polyline> same = tidy_chains(in, 0.0);
  ASSERT_EQ(same.size(), 2u);
  EXPECT_EQ(same[0].points, in[0].points);
  EXPECT_EQ(same[1].points, in[1].points);
  EXPECT_THROW(tidy_chains(in, -1.0), InputError);
}

TEST(TidyChains, StrandsLyingAlongKeptOnesAreDropped) {
  const Polyline a = strand({0, 0}, {100, 0}, 10);
  const Polyline spur = strand({40, 0.5}, {60, 1.5}, 4);
  TidyReport report;
  std::vector<Polyline> out = tidy_chains({spur, a}, kJoin, &report);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].points, a.points);
  EXPECT_EQ(report.dropped_chains, 1u);
  EXPECT_NEAR(report.dropped_px, std::hypot(20.0, 1.0), 1e-9);
  // Beyond the distance: kept.
  EXPECT_EQ(tidy_chains({strand({40, 2.5}, {60, 2.5}, 4), a}, kJoin).size(), 2u);
  // A hidden strand along a visible one is drawn already; a visible one along a hidden one is not.
  EXPECT_EQ(tidy_chains({strand({40, 0.5}, {60, 0.5}, 4, 1), a}, kJoin).size(), 1u);
  Polyline hidden_a = a;
  hidden_a.qi = 1;
  out = tidy_chains({strand({40, 0.5}, {60, 0.5}, 4, 0), hidden_a}, kJoin);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].points, hidden_a.points);  // not cut by the shorter visible one either
  // A tiny closed loop lying along a strand goes too.
  Polyline loop;
  for (const glm::dvec2 p : {glm::dvec2(50, 0), glm::dvec2(51, 0.8), glm::dvec2(52, 0)}) loop.points.push_back({p.x, p.y, 5});
  loop.closed = true;
  EXPECT_EQ(tidy_chains({a, loop}, kJoin).size(), 1u);
}

TEST(TidyChains, ContinuationsCrossingsAndRealGapsAreKept) {
  const Polyline a = strand({0, 0}, {100, 0}, 10);
  // A hidden line going on behind the visible one's end, and a line ending on it square.
  const Polyline behind = strand({100, 0}, {150, 0}, 5, 1);
  const Polyline square = strand({50, 50}, {50, 0.5}, 5);
  const std::vector<Polyline> out = tidy_chains({a, behind, square}, kJoin);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].points, a.points);
  EXPECT_EQ(out[1].points, behind.points);
  EXPECT_EQ(out[2].points, square.points);
  // A 3 px gap straight on is bridged (up to twice the distance); the same gap round a corner,
  // or a 5 px one, is not.
  EXPECT_EQ(tidy_chains({a, strand({103, 0}, {200, 0}, 10)}, kJoin).size(), 1u);
  EXPECT_EQ(tidy_chains({a, strand({103, 0}, {103, 100}, 10)}, kJoin).size(), 2u);
  EXPECT_EQ(tidy_chains({a, strand({105, 0}, {200, 0}, 10)}, kJoin).size(), 2u);
  // Nearest is not best: from A's end, B (1.5 px, straight on) wins over C (1 px, square).
  const std::vector<Polyline> three =
      tidy_chains({a, strand({100, 1}, {100, 60}, 6), strand({101.5, 0}, {160, 0}, 6)}, kJoin);
  ASSERT_EQ(three.size(), 2u);
  EXPECT_NEAR(polyline_length_2d(three[0]), 160.0, 1e-9);
}

TEST(TidyChains, CircleOfOverlappingArcsClosesIntoOneLoop) {
  // Six arcs of a 100 px circle, each running 3 degrees past the next one's start, alternately
  // 0.8 px inside and outside: a fine contour's folds, drawn as one closed loop of length 2 pi r.
  std::vector<Polyline> arcs;
  for (int k = 0; k < 6; ++k) {
    Polyline arc;
    const double r = 100.0 + (k % 2 ? 0.8 : -0.8);
    for (int i = 0; i <= 63; ++i) {
      const double a = (60.0 * k + (63.0 * i) / 63.0) * std::numbers::pi / 180.0;
      arc.points.push_back({500 + r * std::cos(a), 500 + r * std::sin(a), 5});
    }
    arcs.push_back(arc);
  }
  TidyReport report;
  const std::vector<Polyline> out = tidy_chains(arcs, kJoin, &report);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].closed);
  // The outer arcs (longer, kept first) whole, the inner ones cut back 3 degrees at both ends,
  // and six 1.6 px steps between them.
  const double degree = std::numbers::pi / 180.0;
  EXPECT_NEAR(polyline_length_2d(out[0]), 3 * 63 * degree * 100.8 + 3 * 57 * degree * 99.2 + 6 * 1.6, 0.3);
  EXPECT_EQ(report.trimmed_ends, 6u);
  EXPECT_EQ(report.joins, 6u);
}

TEST(TidyChains, ThousandsOfStrandsThroughOnePointStayFast) {
  // 20,000 spokes from one point (a fan of feature edges around one vertex): all pairs at the
  // junction would be 2e8 candidates. The fan is paired across by angle, each chain straight
  // through the centre.
  const int spokes = 20'000;
  std::vector<FeatureEdge> features;
  for (int k = 0; k < spokes; ++k) {
    const double a = 2 * std::numbers::pi * k / spokes;
    FeatureEdge f;
    f.a = {0, 0, 0};
    f.b = {std::cos(a), std::sin(a), 0};
    f.type = LineType::ridge;
    features.push_back(f);
  }
  std::vector<EdgePiece> pieces;
  for (int k = 0; k < spokes; ++k) pieces.push_back({std::uint32_t(k), 0.0, 1.0, 0});
  Camera camera = look_at({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, testing::ortho_intrinsics(4.0, 400, 400));
  camera.near_plane = 0.01, camera.far_plane = 100;
  auto start = std::chrono::steady_clock::now();
  const std::vector<Polyline> chains = chain_pieces(camera, features, pieces);
  const double chain_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(chains.size(), std::size_t(spokes / 2));
  for (const Polyline& c : chains) {
    ASSERT_EQ(c.points.size(), 3u);
    EXPECT_NEAR(glm::length(glm::dvec2(c.points[0]) - glm::dvec2(c.points[2])), 200.0, 1e-6);  // a diameter
  }
  // Tidying: the 10,000 diameters all lie along each other, except at the centre, where too
  // many meet to test (left as it is, so no chain is wholly covered).
  start = std::chrono::steady_clock::now();
  TidyReport report;
  const std::vector<Polyline> tidy = tidy_chains(chains, kJoin, &report);
  const double tidy_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%d spokes: %zu chains in %.3f s; tidied in %.3f s: %zu chains, %zu ends trimmed\n", spokes,
              chains.size(), chain_seconds, tidy_seconds, tidy.size(), report.trimmed_ends);
  EXPECT_EQ(tidy.size(), chains.size());
  // How fast is for the benchmarks (the times are printed); ctest's timeout catches a hang.
}

TEST(ChainStatistics, CountsLengthsMedianAndLongShare) {
  Polyline square = strand({0, 0}, {100, 0}, 1);
  square.points.push_back({100, 100, 5});
  square.points.push_back({0, 100, 5});
  square.closed = true;  // 400 px with its closing segment
  std::vector<Polyline> chains = {square, strand({0, 0}, {10, 0}, 2), strand({0, 0}, {30, 0}, 3),
                                  strand({0, 0}, {60, 0}, 1, 2)};
  chains.push_back(strand({0, 0}, {5, 0}, 1));
  chains.back().type = LineType::ridge;
  const std::vector<ChainStats> stats = chain_statistics(chains);
  ASSERT_EQ(stats.size(), 3u);  // contour visible, contour hidden, ridge visible
  EXPECT_EQ(stats[0].type, LineType::contour);
  EXPECT_TRUE(stats[0].visible);
  EXPECT_EQ(stats[0].chains, 3u);
  EXPECT_EQ(stats[0].closed, 1u);
  EXPECT_DOUBLE_EQ(stats[0].total_px, 440.0);
  EXPECT_DOUBLE_EQ(stats[0].median_px, 30.0);
  EXPECT_DOUBLE_EQ(stats[0].longest_px, 400.0);
  EXPECT_DOUBLE_EQ(stats[0].long_share, 400.0 / 440.0);
  EXPECT_FALSE(stats[1].visible);
  EXPECT_EQ(stats[1].chains, 1u);
  EXPECT_DOUBLE_EQ(stats[1].long_share, 1.0);
  EXPECT_EQ(stats[2].type, LineType::ridge);
  EXPECT_DOUBLE_EQ(stats[2].median_px, 5.0);
  EXPECT_DOUBLE_EQ(stats[2].long_share, 0.0);
  EXPECT_NE(describe(stats).find("contour hidden"), std::string::npos);
}

// ---- fine meshes through visibility and chaining ----

struct Scene {
  Mesh mesh;
  Topology topology;
  RayScene rays;
  explicit Scene(Mesh m) : mesh(std::move(m)), topology(build_topology(mesh)), rays(mesh) {}
};

struct Drawn {
  VisibilityResult visibility;
  std::vector<Polyline> exact, tidy;
  TidyReport report;
};

void write_svg_to_look_at(const std::string& name, const std::vector<Polyline>& chains, const Camera& camera) {
  const char* folder = std::getenv("LINEWORK_TEST_SVG");
  if (!folder) return;
  FILE* out = std::fopen((std::string(folder) + "/" + name + ".svg").c_str(), "w");
  if (!out) return;
  std::fprintf(out, "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 %d %d\">\n", camera.width, camera.height);
  for (const Polyline& c : chains) {
    std::fprintf(out, "<path d=\"M");
    for (const glm::dvec3& p : c.points) std::fprintf(out, "%.3f %.3f ", p.x, p.y);
    std::fprintf(out, "%s\"/>\n", c.closed ? "Z" : "");
  }
  std::fprintf(out, "</svg>\n");
  std::fclose(out);
}

Drawn draw_contours(const Scene& s, const Camera& camera, const std::string& name) {
  const auto f = test_features(s.mesh, s.topology, camera);
  Drawn d;
  d.visibility = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.contours, f.occluders);
  d.exact = chain_pieces(camera, f.contours, d.visibility.pieces);
  d.tidy = chain_pieces(camera, f.contours, d.visibility.pieces, ChainOptions{kJoin}, &d.report);
  std::printf("%s: exact %zu chains, tidy %zu (%zu closed), longest %.1f of %.1f px; visible %.1f px; %zu ends "
              "trimmed (%.1f px), %zu dropped (%.1f px), %zu joins (%.1f px)\n",
              name.c_str(), d.exact.size(), d.tidy.size(),
              std::size_t(std::count_if(d.tidy.begin(), d.tidy.end(), [](const Polyline& c) { return c.closed; })),
              longest(d.tidy), total_length(d.tidy), d.visibility.stats.visible_px, d.report.trimmed_ends,
              d.report.trimmed_px, d.report.dropped_chains, d.report.dropped_px, d.report.joins, d.report.joined_px);
  write_svg_to_look_at(name + "-exact", d.exact, camera);
  write_svg_to_look_at(name + "-tidy", d.tidy, camera);
  // Tidying changes only the drawing: the exact chains hold every visible piece.
  EXPECT_NEAR(total_length(d.exact), d.visibility.stats.visible_px, 1e-6 * d.visibility.stats.visible_px) << name;
  return d;
}

Camera perspective_view(glm::dvec3 eye) {
  Camera camera = look_at(eye, {0, 0, 0}, {0, 1, 0}, testing::perspective_intrinsics(2048, 2048, 36.0));
  camera.near_plane = 0.1, camera.far_plane = 100;
  return camera;
}

// An icosphere whose vertices are moved along the sphere by up to `amount` of an edge length
// (a fixed pseudo-random pattern): still a sphere to within the tessellation, but irregular
// like a scan, so that its mesh contour zigzags and folds at pixel scale (a regular
// icosphere's contour projects to a clean circle).
Mesh irregular_icosphere(double radius, int level, double amount) {
  Mesh m = make_icosphere({0, 0, 0}, radius, level);
  const double edge = radius * 1.05 / double(1 << level);
  std::uint64_t state = 0;
  auto next = [&] {  // splitmix64, in [-1, 1)
    state += 0x9e3779b97f4a7c15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return double(z >> 11) / double(1ull << 52) - 1.0;
  };
  for (glm::vec3& p : m.positions) {
    const glm::dvec3 jitter(next(), next(), next());
    p = glm::vec3(radius * glm::normalize(glm::dvec3(p) + amount * edge * jitter));
  }
  return m;
}

TEST(LongChains, FineSphereSilhouetteIsOneClosedCircle) {
  const Scene s(irregular_icosphere(1.0, 7, 0.3));  // 327,680 triangles
  int view = 0;
  // Views where exact visibility keeps the whole silhouette: in some others (e.g. from
  // (0, 0, 4)) it hides a whole contour edge, several pixels, where a neighbouring face is seen
  // exactly edge-on, and no drawing cleanup should bridge that much.
  for (const glm::dvec3 eye : {glm::dvec3(-2, 1, 3), glm::dvec3(-1, -2, -3), glm::dvec3(0.5, -3.5, 0.5)}) {
    const Camera camera = perspective_view(eye);
    // The silhouette is the circle of the cone from the eye tangent to the sphere.
    const double focal_px = 1024.0 / std::tan(18.0 * std::numbers::pi / 180.0);
    const double radius_px = focal_px * std::tan(std::asin(1.0 / glm::length(eye)));
    const double circumference = 2.0 * std::numbers::pi * radius_px;
    const Drawn d = draw_contours(s, camera, "sphere-" + std::to_string(view++));
    EXPECT_GE(d.exact.size(), 3u);  // the folds break the exact chains (else this proves nothing)
    ASSERT_EQ(d.tidy.size(), 1u);
    const Polyline& c = d.tidy[0];
    EXPECT_TRUE(c.closed);
    EXPECT_NEAR(polyline_length_2d(c), circumference, 0.002 * circumference);
    double worst = 0;
    for (const glm::dvec3& p : c.points)
      worst = std::max(worst, std::abs(std::hypot(p.x - 1024.0, p.y - 1024.0) - radius_px));
    EXPECT_LT(worst, kJoin);
  }
}

TEST(LongChains, FineTorusInThreeQuarterViewGivesFewLongChains) {
  const Scene s(make_torus(1.0, 0.35, 600, 200));  // 240,000 triangles
  const Camera camera =
      frame_bounds(mesh_bounds(s.mesh), {30, 35}, testing::perspective_intrinsics(2048, 2048, 30.0));
  const Drawn d = draw_contours(s, camera, "torus");
  EXPECT_GT(d.exact.size(), 50u);
  EXPECT_LE(d.tidy.size(), 3u);
  for (const Polyline& c : d.tidy) EXPECT_GT(polyline_length_2d(c), 500.0);
  EXPECT_GE(std::count_if(d.tidy.begin(), d.tidy.end(), [](const Polyline& c) { return c.closed; }), 1);
}

TEST(LongChains, NoisyFineBlobSilhouetteIsMostlyOneChainOnAnyThreadCount) {
  const Scene s(make_blob(400'000, 3));
  const Camera camera =
      frame_bounds(mesh_bounds(s.mesh), {20, 25}, testing::perspective_intrinsics(2048, 2048, 30.0));
  const Drawn d = draw_contours(s, camera, "blob");
  EXPECT_GT(d.exact.size(), 100u);
  EXPECT_GT(longest(d.tidy), 0.8 * total_length(d.tidy));
  EXPECT_LE(d.tidy.size(), 4u);
  const auto silhouette = std::max_element(d.tidy.begin(), d.tidy.end(), [](const Polyline& a, const Polyline& b) {
    return polyline_length_2d(a) < polyline_length_2d(b);
  });
  ASSERT_NE(silhouette, d.tidy.end());
  EXPECT_TRUE(silhouette->closed);
  // The same chains on one thread.
  Drawn single;
  tbb::task_arena(1).execute([&] { single = draw_contours(s, camera, "blob-1-thread"); });
  ASSERT_EQ(single.tidy.size(), d.tidy.size());
  for (std::size_t i = 0; i < d.tidy.size(); ++i) {
    EXPECT_EQ(single.tidy[i].points, d.tidy[i].points);
    EXPECT_EQ(single.tidy[i].closed, d.tidy[i].closed);
  }
}

}  // namespace
}  // namespace lw
