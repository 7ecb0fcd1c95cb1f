#include <gtest/gtest.h>

#include <cmath>

#include "geometry/primitives.h"
#include "geometry/topology.h"

namespace lw {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Invariants stated in topology.h, checked on any mesh.
void expect_topology_invariants(const Mesh& mesh, const Topology& topo) {
  ASSERT_EQ(topo.edge_face_offsets.size(), topo.edges.size() + 1);
  for (std::size_t e = 0; e < topo.edges.size(); ++e) {
    const TopoEdge& edge = topo.edges[e];
    EXPECT_LT(edge.v0, edge.v1);
    if (e > 0) {
      const TopoEdge& prev = topo.edges[e - 1];
      EXPECT_TRUE(prev.v0 < edge.v0 || (prev.v0 == edge.v0 && prev.v1 < edge.v1));
    }
    EXPECT_EQ(edge.face_count, topo.faces_of(std::uint32_t(e)).size());
    EXPECT_GE(edge.face_count, 1u);
    EXPECT_EQ(edge.face0, topo.faces_of(std::uint32_t(e))[0]);
    EXPECT_EQ(edge.is_border(), edge.face1 == kNoFace);
  }
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = mesh.triangles[f][k], b = mesh.triangles[f][(k + 1) % 3];
      if (a == b) continue;
      const TopoEdge& edge = topo.edges[topo.face_edges[f][std::size_t(k)]];
      EXPECT_EQ(std::min(a, b), edge.v0);
      EXPECT_EQ(std::max(a, b), edge.v1);
    }
}

TEST(Topology, ClosedBoxHasEighteenManifoldEdgesAndTwelveRightAngles) {
  const Mesh box = make_box({0, 0, 0}, {1, 1, 1});
  const Topology topo = build_topology(box);
  expect_topology_invariants(box, topo);
  EXPECT_EQ(topo.edges.size(), 18u);  // 12 cube edges + 6 face diagonals
  EXPECT_EQ(topo.border_edge_count(), 0u);
  EXPECT_EQ(topo.nonmanifold_edge_count(), 0u);
  int right_angles = 0, flat = 0;
  for (const TopoEdge& e : topo.edges) {
    EXPECT_TRUE(e.consistent);
    EXPECT_TRUE(e.convex);
    if (std::abs(e.dihedral - kPi / 2) < 1e-9) ++right_angles;
    if (std::abs(e.dihedral) < 1e-9) ++flat;
  }
  EXPECT_EQ(right_angles, 12);
  EXPECT_EQ(flat, 6);
}

TEST(Topology, OpenCylinderHasTwoBorderRingsOfSegmentEdges) {
  const Mesh tube = make_cylinder(1.0, 0.0, 2.0, 24, /*open=*/true);
  const Topology topo = build_topology(tube);
  expect_topology_invariants(tube, topo);
  EXPECT_EQ(topo.border_edge_count(), 48u);
}

TEST(Topology, NonManifoldFanKeepsEveryFace) {
  // Three triangles share edge (0,1): a book with three pages.
  Mesh m = make_box({0, 0, 0}, {1, 1, 1});
  m.positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  m.object_ids.assign(3, 0);
  m.material_ids.assign(3, 0);
  const Topology topo = build_topology(m);
  expect_topology_invariants(m, topo);
  EXPECT_EQ(topo.nonmanifold_edge_count(), 1u);
  EXPECT_EQ(topo.border_edge_count(), 6u);
  std::size_t faces_seen = 0;
  for (std::uint32_t e = 0; e < topo.edges.size(); ++e) faces_seen += topo.faces_of(e).size();
  EXPECT_EQ(faces_seen, 9u);  // every corner edge of every face is accounted for
}

TEST(Topology, FlippedFaceIsInconsistentButKeepsItsDihedral) {
  Mesh box = make_box({0, 0, 0}, {1, 1, 1});
  std::swap(box.triangles[0][1], box.triangles[0][2]);
  const Topology topo = build_topology(box);
  int inconsistent = 0, right_angles = 0;
  for (const TopoEdge& e : topo.edges) {
    if (!e.consistent) ++inconsistent;
    if (std::abs(e.dihedral - kPi / 2) < 1e-9) ++right_angles;
  }
  EXPECT_EQ(inconsistent, 3);  // the three edges of the flipped triangle
  EXPECT_EQ(right_angles, 12);
}

TEST(Topology, ConcaveEdgeIsAValley) {
  // Two quads folded into a V opening upward: the fold is concave seen from +Y.
  Mesh m = make_box({0, 0, 0}, {1, 1, 1});
  m.positions = {{-1, 1, 0}, {0, 0, 0}, {0, 0, 1}, {-1, 1, 1}, {1, 1, 0}, {1, 1, 1}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {1, 2, 5}, {1, 5, 4}};
  m.object_ids.assign(4, 0);
  m.material_ids.assign(4, 0);
  const Topology topo = build_topology(m);
  int valleys = 0;
  for (const TopoEdge& e : topo.edges)
    if (e.is_manifold() && e.dihedral > 0.1) {
      EXPECT_FALSE(e.convex);
      EXPECT_NEAR(e.dihedral, kPi / 2, 1e-9);
      ++valleys;
    }
  EXPECT_EQ(valleys, 1);
}

TEST(Primitives, ClosedPrimitivesAreWatertightAndOutward) {
  const std::vector<Mesh> meshes = {make_box({0, 0, 0}, {1, 2, 3}), make_uv_sphere({0, 0, 0}, 1, 12, 24),
                                    make_icosphere({0, 0, 0}, 1, 2), make_cylinder(1, 0, 1, 16, false),
                                    make_torus(1, 0.3, 24, 12), make_blob(5000)};
  for (const Mesh& m : meshes) {
    const Topology topo = build_topology(m);
    expect_topology_invariants(m, topo);
    EXPECT_EQ(topo.border_edge_count(), 0u) << m.source;
    EXPECT_EQ(topo.nonmanifold_edge_count(), 0u) << m.source;
    // Outward: the signed volume (divergence theorem) is positive.
    double volume = 0;
    for (std::uint32_t f = 0; f < m.triangles.size(); ++f)
      volume += glm::dot(m.corner(f, 0), glm::cross(m.corner(f, 1), m.corner(f, 2))) / 6.0;
    EXPECT_GT(volume, 0.0) << m.source;
    for (const TopoEdge& e : topo.edges) EXPECT_TRUE(e.consistent) << m.source;
  }
}

TEST(Primitives, BlobHasAboutTheRequestedTriangleCount) {
  const Mesh blob = make_blob(100000);
  EXPECT_NEAR(double(blob.triangle_count()), 100000.0, 2000.0);
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

TEST(Primitives, HexNutIsClosedGenusOneWithSharpCorners) {
  const Mesh nut = make_hex_nut(1.0, 0.5, 0.6, 4);
  const Topology topo = build_topology(nut);
  EXPECT_EQ(topo.border_edge_count(), 0u);
  EXPECT_EQ(topo.nonmanifold_edge_count(), 0u);
  // Euler characteristic V - E + F = 0 for a torus-like solid.
  EXPECT_EQ(long(nut.vertex_count()) - long(topo.edges.size()) + long(nut.triangle_count()), 0);
  double volume = 0;
  for (std::uint32_t f = 0; f < nut.triangles.size(); ++f)
    volume += glm::dot(nut.corner(f, 0), glm::cross(nut.corner(f, 1), nut.corner(f, 2))) / 6.0;
  // Hexagon area (3 sqrt 3 / 2) R^2 minus the hole's 24-gon, times the height.
  const double hexagon = 1.5 * std::sqrt(3.0);
  const double hole = 0.5 * 24 * 0.25 * std::sin(2 * 3.14159265358979323846 / 24);
  EXPECT_NEAR(volume, (hexagon - hole) * 0.6, 1e-5);
  int sharp = 0;
  for (const TopoEdge& e : topo.edges)
    if (e.dihedral > 0.5) ++sharp;
  EXPECT_EQ(sharp, 6 + 2 * 24 + 2 * 24);  // hexagon corners, outer and hole rims top and bottom
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

// duplicate_triangles against the definition, pair by pair: a face is marked when an earlier
// face has its three vertices in any order. Few vertices make many copies, and buckets (faces
// by smallest vertex) both small and larger than the pairwise limit.
TEST(DuplicateTriangles, MarksEveryLaterCopyInAnyOrder) {
  for (const int vertex_count : {4, 7, 40}) {
    Mesh mesh;
    for (int v = 0; v < vertex_count; ++v) mesh.positions.emplace_back(float(v), float(v * v % 7), float(v % 3));
    std::uint32_t state = 12345u + std::uint32_t(vertex_count);
    const auto next = [&] {
      state = state * 1664525u + 1013904223u;
      return (state >> 8) % std::uint32_t(vertex_count);
    };
    for (int f = 0; f < 600; ++f) {
      glm::uvec3 t{next(), next(), next()};
      mesh.triangles.push_back(t);
    }
    const std::vector<std::uint8_t> marked = duplicate_triangles(mesh);
    ASSERT_EQ(marked.size(), mesh.triangles.size());
    const auto same_set = [&](std::size_t f, std::size_t g) {
      std::array<std::uint32_t, 3> a{mesh.triangles[f][0], mesh.triangles[f][1], mesh.triangles[f][2]};
      std::array<std::uint32_t, 3> b{mesh.triangles[g][0], mesh.triangles[g][1], mesh.triangles[g][2]};
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      return a == b;
    };
    std::size_t copies = 0;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      bool earlier = false;
      for (std::size_t g = 0; g < f && !earlier; ++g) earlier = same_set(f, g);
      EXPECT_EQ(marked[f] != 0, earlier) << "face " << f << " of " << vertex_count << " vertices";
      copies += earlier;
    }
    EXPECT_GT(copies, 0u) << vertex_count << " vertices";
  }
}

}  // namespace
}  // namespace lw
