// Messy meshes in-process: what import and topology make of degenerate, non-manifold,
// inconsistently wound, duplicated and extremely scaled input, and how they refuse files that
// claim more than they hold. The same inputs go through the command in
// tests/apps/test_bad_input.cpp; these are the fast, sanitizer-friendly half.
#include <gtest/gtest.h>

#include <chrono>

#include "geometry/error.h"
#include "geometry/import.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "test_robust_inputs.h"
#include "test_robust_invariants.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::scratch_dir;
using lw::testing::write_file;

Mesh load_text(const fs::path& path, const std::string& text, const ImportOptions& options = {}) {
  write_file(path, text);
  return load_mesh(path, options);
}

std::string refusal(const fs::path& path, const std::string& text, const ImportOptions& options = {}) {
  write_file(path, text);
  try {
    const Mesh mesh = load_mesh(path, options);
    return "loaded " + std::to_string(mesh.triangle_count()) + " triangles";
  } catch (const InputError& e) {
    return e.what();
  }
}

void expect_valid(const Mesh& mesh) {
  EXPECT_EQ(robust::mesh_violation(mesh), "");
  EXPECT_EQ(robust::topology_violation(mesh, build_topology(mesh)), "");
}

TEST(RobustImport, DegenerateTrianglesAreKeptAndAddNoSelfEdges) {
  const Mesh mesh = load_text(scratch_dir() / "degenerate.obj", robust::obj_text(robust::degenerate_only()));
  EXPECT_EQ(mesh.triangle_count(), 4u);  // kept: they are filtered where they matter
  expect_valid(mesh);
  const Topology topo = build_topology(mesh);
  for (std::uint32_t f = 0; f < mesh.triangle_count(); ++f) EXPECT_EQ(face_area(mesh, f), 0.0) << f;
  for (const glm::dvec3& n : topo.face_normals) EXPECT_EQ(n, glm::dvec3(0.0));
  for (const TopoEdge& e : topo.edges) EXPECT_EQ(e.dihedral, 0.0);
  EXPECT_EQ(build_topology(mesh).face_edges[3][0], kNoEdge);  // (1,1,1) has no edge at all
}

TEST(RobustImport, AllCornersAtOnePointWeldToOneVertex) {
  const Mesh mesh = load_text(scratch_dir() / "point.obj", "v 1 2 3\nv 1 2 3\nv 1 2 3\nf 1 2 3\nf 3 2 1\n");
  EXPECT_EQ(mesh.vertex_count(), 1u);
  EXPECT_EQ(mesh.triangle_count(), 2u);
  expect_valid(mesh);
  EXPECT_TRUE(build_topology(mesh).edges.empty());
  EXPECT_EQ(mesh_bounds(mesh).radius(), 0.0);
}

TEST(RobustImport, NonManifoldFanKeepsEveryFaceOnTheSpine) {
  const Mesh mesh = load_text(scratch_dir() / "book.obj", robust::obj_text(robust::nonmanifold_book(7)));
  expect_valid(mesh);
  const Topology topo = build_topology(mesh);
  ASSERT_EQ(topo.nonmanifold_edge_count(), 1u);
  const auto spine = std::find_if(topo.edges.begin(), topo.edges.end(), [](const TopoEdge& e) { return e.is_nonmanifold(); });
  EXPECT_EQ(spine->face_count, 7u);
  EXPECT_EQ(topo.border_edge_count(), 14u);  // two free edges per page
}

TEST(RobustImport, NonManifoldVertexIsTwoManifoldFans) {
  const Mesh mesh = load_text(scratch_dir() / "hourglass.obj", robust::obj_text(robust::hourglass(12)));
  expect_valid(mesh);
  const Topology topo = build_topology(mesh);
  EXPECT_EQ(topo.nonmanifold_edge_count(), 0u);
  EXPECT_EQ(topo.border_edge_count(), 24u);
  EXPECT_EQ(topo.edges.size(), 48u);
}

TEST(RobustImport, FlippedFacesAreFoundAndDoNotChangeTheBend) {
  const Mesh clean = make_torus(1, 0.4, 24, 12);
  const Mesh flipped = robust::with_flipped_faces(clean);
  const Topology a = build_topology(clean), b = build_topology(flipped);
  expect_valid(flipped);
  ASSERT_EQ(a.edges.size(), b.edges.size());
  std::size_t inconsistent = 0, expected = 0;
  for (std::size_t e = 0; e < a.edges.size(); ++e) {
    const TopoEdge &x = a.edges[e], &y = b.edges[e];
    ASSERT_TRUE(x.consistent);
    const bool face0_flipped = flipped.triangles[y.face0] != clean.triangles[y.face0];
    const bool face1_flipped = flipped.triangles[y.face1] != clean.triangles[y.face1];
    expected += face0_flipped != face1_flipped;
    inconsistent += !y.consistent;
    // The dihedral angle measures the surface, not the winding. (Ridge or valley does depend
    // on which side is out, which the file no longer says where face0 is flipped.)
    EXPECT_NEAR(x.dihedral, y.dihedral, 1e-9) << e;
    if (!face0_flipped && !face1_flipped) {
      EXPECT_EQ(x.convex, y.convex) << e;
    }
  }
  EXPECT_EQ(inconsistent, expected);
  EXPECT_GT(inconsistent, a.edges.size() / 4);
}

TEST(RobustImport, MillionsOfDuplicateVerticesWeldQuickly) {
  const auto start = std::chrono::steady_clock::now();
  const Mesh unused = load_text(scratch_dir() / "dupes.obj", robust::duplicate_vertices_obj(666'667));
  EXPECT_EQ(unused.vertex_count(), 3u);
  EXPECT_EQ(unused.triangle_count(), 1u);
  const Mesh stacked = load_text(scratch_dir() / "stacked.obj", robust::duplicate_triangles_obj(666'667));
  EXPECT_EQ(stacked.vertex_count(), 3u);
  EXPECT_EQ(stacked.triangle_count(), 666'667u);
  const Topology topo = build_topology(stacked);
  ASSERT_EQ(topo.edges.size(), 3u);
  for (const TopoEdge& e : topo.edges) EXPECT_EQ(e.face_count, 666'667u);
  EXPECT_EQ(robust::topology_violation(stacked, topo), "");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 30.0);  // about 1 s in Release on 2 cores
}

// Topology and ray queries are scale-free: 1e30 and 1e-30 boxes behave like the unit box.
class RobustScale : public ::testing::TestWithParam<double> {};

TEST_P(RobustScale, BoxTopologyMatchesUnitScale) {
  const double s = GetParam();
  const fs::path path = scratch_dir() / "box.obj";
  const Mesh unit = load_text(path, robust::obj_text(robust::unit_box()));
  const Mesh mesh = load_text(path, robust::obj_text(robust::scaled(robust::unit_box(), s)));
  expect_valid(mesh);
  const Topology a = build_topology(unit), b = build_topology(mesh);
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t e = 0; e < a.edges.size(); ++e) {
    EXPECT_NEAR(a.edges[e].dihedral, b.edges[e].dihedral, 1e-6) << e;
    EXPECT_EQ(a.edges[e].convex, b.edges[e].convex) << e;
  }
  for (std::uint32_t f = 0; f < mesh.triangle_count(); ++f)
    EXPECT_NEAR(glm::length(b.face_normals[f] - a.face_normals[f]), 0.0, 1e-6) << f;
}

// 0 when rays meet the box of half-size s where they should: the front face, then (ignoring
// it) the back face; occluded; two surfaces crossed.
int rays_hit_box(double s) {
  const RayScene scene(robust::scaled(robust::unit_box(), s));
  Ray ray;
  ray.origin = {0.1 * s, 0.2 * s, 5.0 * s};
  ray.direction = {0.0, 0.0, -1.0};
  const auto hit = scene.intersect(ray);
  if (!hit || std::abs(hit->t - 4.0 * s) > 1e-5 * s) return 1;
  const std::uint32_t front = hit->triangle;
  const auto behind = scene.intersect(ray, std::span<const std::uint32_t>(&front, 1));
  if (!behind || std::abs(behind->t - 6.0 * s) > 1e-5 * s) return 2;
  if (!scene.occluded(ray)) return 3;
  return scene.count_hits(ray, {}, 10) == 2 ? 0 : 4;
}

// In a child process: Embree asserts (aborts) on rays it considers invalid.
TEST_P(RobustScale, RaysHitTheBoxAtAnyScale) {
  const double s = GetParam();
  // Re-run the binary for the child: forking a process that has TBB threads can deadlock.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(std::exit(rays_hit_box(s)), ::testing::ExitedWithCode(0), "");
}

std::string scale_name(const ::testing::TestParamInfo<double>& param) {
  const char* names[] = {"unit", "1e30", "1e_30", "1e_12", "1e12"};
  return names[param.index];
}

INSTANTIATE_TEST_SUITE_P(Scales, RobustScale, ::testing::Values(1.0, 1e30, 1e-30, 1e-12, 1e12), scale_name);

// Headers and counts that claim far more than the file holds are refused before any
// allocation (the command-level test runs these under a memory limit).
TEST(RobustImport, HugeClaimsAreRefusedFromTheHeader) {
  const fs::path dir = scratch_dir();
  const std::string ply_faces = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 1000000000000\nproperty list uchar int vertex_indices\n"
                                "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_NE(refusal(dir / "faces.ply", ply_faces).find("1000000000000 faces"), std::string::npos);
  ImportOptions roomy;
  roomy.max_triangles = std::uint64_t(1) << 62;  // the limit is not what saves us here
  EXPECT_NE(refusal(dir / "faces.ply", ply_faces, roomy).find("more than the file holds"), std::string::npos);
  const std::string ply_vertices = robust::ply_binary_header(1'000'000'000'000, 1) + std::string(64, '\0');
  EXPECT_NE(refusal(dir / "vertices.ply", ply_vertices, roomy).find("truncated"), std::string::npos);
  EXPECT_NE(refusal(dir / "faces.off", "OFF\n3 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", roomy)
                .find("more than the file holds"),
            std::string::npos);
  EXPECT_NE(refusal(dir / "vertices.off", "OFF\n1000000000000 1 0\n0 0 0\n", roomy).find("vertices"), std::string::npos);
  std::string stl = robust::stl_binary(robust::one_triangle(), 4'000'000'000u);
  EXPECT_NE(refusal(dir / "count.stl", stl, roomy).find("truncated"), std::string::npos);
  stl = robust::stl_binary(robust::one_triangle(), 40'000'000u);
  EXPECT_NE(refusal(dir / "count.stl", stl).find("truncated"), std::string::npos);
}

}  // namespace
}  // namespace lw
