#include <gtest/gtest.h>

#include <algorithm>
#include <map>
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

struct Scene {
  Mesh mesh;
  Topology topology;
  RayScene rays;
  explicit Scene(Mesh m) : mesh(std::move(m)), topology(build_topology(mesh)), rays(mesh) {}
};

Camera top_down_ortho(double height = 4.0, int size = 400) {
  Camera c = look_at({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, testing::ortho_intrinsics(height, size, size));
  c.near_plane = 0.01;
  c.far_plane = 100;
  return c;
}

FeatureEdge segment(glm::dvec3 a, glm::dvec3 b, LineType type = LineType::border) {
  FeatureEdge f;
  f.a = a, f.b = b, f.type = type;
  return f;
}

std::vector<EdgePiece> whole_pieces(std::size_t n, int qi = 0) {
  std::vector<EdgePiece> pieces;
  for (std::size_t i = 0; i < n; ++i) pieces.push_back({std::uint32_t(i), 0.0, 1.0, qi});
  return pieces;
}

TEST(Chain, CubeFromACornerHasOneClosedHexagonalContour) {
  const Scene s(make_box({-1, -1, -1}, {1, 1, 1}));
  for (const Camera& intrinsics : {testing::perspective_intrinsics(), testing::ortho_intrinsics(5, 800, 600)}) {
    Camera camera = look_at({4, 4, 4}, {0, 0, 0}, {0, 1, 0}, intrinsics);
    camera.near_plane = 0.1, camera.far_plane = 100;
    const auto f = test_features(s.mesh, s.topology, camera);
    ASSERT_EQ(f.contours.size(), 6u);
    const VisibilityResult r = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.contours, f.occluders);
    const std::vector<Polyline> chains = chain_pieces(camera, f.contours, r.pieces);
    ASSERT_EQ(chains.size(), 1u);
    EXPECT_TRUE(chains[0].closed);
    EXPECT_EQ(chains[0].points.size(), 6u);
    EXPECT_EQ(chains[0].type, LineType::contour);
    EXPECT_TRUE(chains[0].visible());
    EXPECT_NEAR(polyline_length_2d(chains[0]), r.stats.visible_px, 1e-9 * r.stats.visible_px);
    for (const glm::dvec3& p : chains[0].points) {
      EXPECT_GT(p.x, 0);
      EXPECT_LT(p.x, camera.width);
      EXPECT_GT(p.z, 0);  // depth
    }

    // Hidden ridges: the three edges at the far corner (QI 1) make two chains (a junction of
    // three pairs two ends); the nine visible ones are the hexagon plus the three spokes.
    VisibilityOptions all;
    all.max_qi = 10;
    const VisibilityResult rr = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.creases, f.occluders, all);
    const std::vector<Polyline> ridge_chains = chain_pieces(camera, f.creases, rr.pieces);
    std::size_t hidden = 0, visible_segments = 0;
    for (const Polyline& c : ridge_chains) {
      if (!c.visible()) {
        ++hidden;
        EXPECT_EQ(c.qi, 1);
      } else {
        visible_segments += c.closed ? c.points.size() : c.points.size() - 1;
      }
    }
    EXPECT_EQ(hidden, 2u);
    EXPECT_EQ(visible_segments, 9u);
  }
}

TEST(Chain, JunctionsContinueStraight) {
  const Camera camera = top_down_ortho();
  // A plus: arms +x, +y, -x, -y from the origin.
  const std::vector<FeatureEdge> plus = {segment({0, 0, 0}, {1, 0, 0}), segment({0, 0, 0}, {0, 1, 0}),
                                         segment({0, 0, 0}, {-1, 0, 0}), segment({0, 0, 0}, {0, -1, 0})};
  const std::vector<Polyline> chains = chain_pieces(camera, plus, whole_pieces(4));
  ASSERT_EQ(chains.size(), 2u);
  for (const Polyline& c : chains) {
    ASSERT_EQ(c.points.size(), 3u);
    EXPECT_FALSE(c.closed);
    // Straight through the centre: first, centre and last point on one line.
    const glm::dvec2 a(c.points[0]), m(c.points[1]), b(c.points[2]);
    EXPECT_NEAR((m - a).x * (b - a).y - (m - a).y * (b - a).x, 0.0, 1e-9);
    EXPECT_NEAR(m.x, 200, 1e-9);
    EXPECT_NEAR(m.y, 200, 1e-9);
  }
  // Order and direction: the first chain holds feature 0 run t0 -> t1, so it ends at +x
  // (image x = 300), coming from -x (feature 2, reversed).
  EXPECT_NEAR(chains[0].points.front().x, 100, 1e-9);
  EXPECT_NEAR(chains[0].points.back().x, 300, 1e-9);
  // Second chain: feature 1 (+y, image up) forward, after feature 3 reversed.
  EXPECT_NEAR(chains[1].points.front().y, 300, 1e-9);
  EXPECT_NEAR(chains[1].points.back().y, 100, 1e-9);

  // A T: the straight pair joins, the stem stays alone.
  const std::vector<FeatureEdge> tee = {segment({0, 0, 0}, {0, 1, 0}), segment({0, 0, 0}, {1, 0, 0}),
                                        segment({-1, 0, 0}, {0, 0, 0})};
  const std::vector<Polyline> t = chain_pieces(camera, tee, whole_pieces(3));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].points.size(), 2u);  // the stem, feature 0
  EXPECT_EQ(t[1].points.size(), 3u);
}

TEST(Chain, GroupsByTypeAndQi) {
  const Camera camera = top_down_ortho();
  const std::vector<FeatureEdge> f = {segment({0, 0, 0}, {1, 0, 0}), segment({1, 0, 0}, {1, 1, 0}),
                                      segment({1, 1, 0}, {0, 1, 0}, LineType::ridge)};
  EXPECT_EQ(chain_pieces(camera, f, whole_pieces(3)).size(), 2u);  // the ridge stays apart
  std::vector<EdgePiece> pieces = whole_pieces(3);
  pieces[1].qi = 1;
  EXPECT_EQ(chain_pieces(camera, f, pieces).size(), 3u);
  // Pieces of one feature meeting at a split join too.
  const std::vector<EdgePiece> split = {{0, 0.0, 0.25, 0}, {0, 0.25, 0.6, 0}, {0, 0.6, 1.0, 1}};
  const std::vector<Polyline> c = chain_pieces(camera, f, split);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].points.size(), 3u);
  EXPECT_EQ(c[1].qi, 1);
}

TEST(Chain, JoinsNearEndsOnlyWhenAsked) {
  const Camera camera = top_down_ortho();  // 100 px per unit
  // A square with a 0.2 px gap at one corner, and a segment 0.3 px beyond the square's end.
  const std::vector<FeatureEdge> f = {segment({0, 0, 0}, {1, 0, 0}), segment({1, 0, 0}, {1, 1, 0}),
                                      segment({1, 1, 0}, {0, 1, 0}), segment({0, 1, 0}, {0, 0.002, 0})};
  EXPECT_EQ(chain_pieces(camera, f, whole_pieces(4)).size(), 1u);
  EXPECT_FALSE(chain_pieces(camera, f, whole_pieces(4))[0].closed);
  ChainOptions join;
  join.join_distance_px = 0.5;
  const std::vector<Polyline> closed = chain_pieces(camera, f, whole_pieces(4), join);
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_TRUE(closed[0].closed);
  EXPECT_EQ(closed[0].points.size(), 5u);  // the gap is kept as a short closing segment

  const std::vector<FeatureEdge> g = {segment({0, 0, 0}, {1, 0, 0}), segment({2, 0, 0}, {1.003, 0, 0})};
  EXPECT_EQ(chain_pieces(camera, g, whole_pieces(2)).size(), 2u);
  const std::vector<Polyline> joined = chain_pieces(camera, g, whole_pieces(2), join);
  ASSERT_EQ(joined.size(), 1u);
  ASSERT_EQ(joined[0].points.size(), 4u);
  EXPECT_NEAR(joined[0].points[0].x, 200, 1e-9);  // feature 0 forward first
  EXPECT_NEAR(joined[0].points[3].x, 400, 1e-9);
  ChainOptions bad;
  bad.join_distance_px = -1;
  EXPECT_THROW(chain_pieces(camera, g, whole_pieces(2), bad), InputError);
}

using PointKey = std::array<double, 3>;
PointKey key(const glm::dvec3& p) { return {p.x, p.y, p.z}; }

// Every pair of consecutive chain points is one piece's two ends, and every piece is used once.
void expect_chains_are_joined_pieces(const Camera& camera, std::span<const FeatureEdge> features,
                                     std::span<const EdgePiece> pieces, std::span<const Polyline> chains,
                                     const std::string& what) {
  std::map<std::pair<PointKey, PointKey>, int> unused;
  for (const EdgePiece& p : pieces) {
    const ImagePoint a = project(camera, testing::point_at(features[p.feature], p.t0));
    const ImagePoint b = project(camera, testing::point_at(features[p.feature], p.t1));
    const PointKey ka{a.x, a.y, a.depth}, kb{b.x, b.y, b.depth};
    if (ka == kb) continue;  // seen end-on: no segment of its own
    ++unused[{std::min(ka, kb), std::max(ka, kb)}];
  }
  std::size_t segments = 0;
  for (const Polyline& c : chains) {
    const std::size_t n = c.points.size();
    ASSERT_GE(n, c.closed ? 3u : 2u) << what;
    for (std::size_t i = 0; i + (c.closed ? 0 : 1) < n; ++i) {
      const PointKey a = key(c.points[i]), b = key(c.points[(i + 1) % n]);
      auto it = unused.find({std::min(a, b), std::max(a, b)});
      ASSERT_TRUE(it != unused.end() && it->second > 0) << what << ": chain segment is not a piece";
      --it->second;
      ++segments;
    }
  }
  for (const auto& [k, count] : unused) EXPECT_EQ(count, 0) << what << ": piece not in any chain";
  (void)segments;
}

TEST(Chain, ChainsAreJoinedPiecesAndDeterministic) {
  Mesh torus_blob = make_torus(1.0, 0.35, 64, 24);
  append_mesh(torus_blob, make_blob(8000, 2));  // passes through the torus: pierce points
  const std::vector<std::pair<std::string, Mesh>> meshes = {{"torus", make_torus(1.0, 0.35, 64, 24)},
                                                           {"torus+blob", torus_blob}};
  for (const auto& [name, mesh] : meshes) {
    const Scene s(mesh);
    const Camera camera = frame_bounds(mesh_bounds(s.mesh), {25, 35}, testing::perspective_intrinsics());
    const auto f = test_features(s.mesh, s.topology, camera);
    VisibilityOptions options;
    options.max_qi = 3;
    auto run = [&] {
      const VisibilityResult r = resolve_visibility(s.mesh, s.topology, s.rays, camera, f.all, f.occluders, options);
      return std::make_pair(r.pieces, chain_pieces(camera, f.all, r.pieces));
    };
    const auto [pieces, chains] = run();
    expect_chains_are_joined_pieces(camera, f.all, pieces, chains, name);
    std::size_t closed = 0, visible = 0;
    for (const Polyline& c : chains) closed += c.closed, visible += c.visible();
    if (name == "torus") {
      EXPECT_GT(closed, 0u);  // the outer silhouette
    }
    EXPECT_LT(chains.size(), pieces.size() / 2) << name;  // chaining actually joins

    // Same result on one thread and on all, and again.
    std::pair<std::vector<EdgePiece>, std::vector<Polyline>> single;
    tbb::task_arena(1).execute([&] { single = run(); });
    for (const auto& other : {single, run()}) {
      ASSERT_EQ(other.first.size(), pieces.size());
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        EXPECT_EQ(other.first[i].feature, pieces[i].feature);
        EXPECT_EQ(other.first[i].t0, pieces[i].t0);
        EXPECT_EQ(other.first[i].t1, pieces[i].t1);
        EXPECT_EQ(other.first[i].qi, pieces[i].qi);
      }
      ASSERT_EQ(other.second.size(), chains.size());
      for (std::size_t i = 0; i < chains.size(); ++i) {
        EXPECT_EQ(other.second[i].points, chains[i].points);
        EXPECT_EQ(other.second[i].closed, chains[i].closed);
        EXPECT_EQ(other.second[i].type, chains[i].type);
        EXPECT_EQ(other.second[i].qi, chains[i].qi);
      }
    }
    std::printf("%s: %zu features, %zu pieces, %zu chains (%zu visible, %zu closed)\n", name.c_str(), f.all.size(),
                pieces.size(), chains.size(), visible, closed);
  }
}

}  // namespace
}  // namespace lw
