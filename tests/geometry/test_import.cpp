// OBJ import, welding and import options. Every test writes its own files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/import.h"
#include "geometry/topology.h"
#include "tests/support/test_support.h"

namespace lw {
namespace {

using lw::testing::scratch_dir;
using lw::testing::write_file;

double signed_volume(const Mesh& mesh) {
  double v = 0.0;
  for (std::uint32_t f = 0; f < mesh.triangle_count(); ++f)
    v += glm::dot(mesh.corner(f, 0), glm::cross(mesh.corner(f, 1), mesh.corner(f, 2))) / 6.0;
  return v;
}

double total_area(const Mesh& mesh) {
  double a = 0.0;
  for (std::uint32_t f = 0; f < mesh.triangle_count(); ++f) a += face_area(mesh, f);
  return a;
}

// The unit cube [0,1]^3 with outward, counter-clockwise quads: 8 shared vertices.
const char* kCubeVertices =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";
const int kCubeQuads[6][4] = {{1, 4, 3, 2}, {5, 6, 7, 8}, {1, 2, 6, 5}, {4, 8, 7, 3}, {1, 5, 8, 4}, {2, 3, 7, 6}};
const float kCubeNormals[6][3] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {-1, 0, 0}, {1, 0, 0}};
const float kCorners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

std::string cube_obj_shared() {
  std::string s = std::string("# cube, shared vertices\n") + kCubeVertices;
  for (const auto& q : kCubeQuads)
    s += std::string("f ") + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
         std::to_string(q[3]) + "\n";
  return s;
}

// The same cube as exporters write it with hard normals: 4 vertices per face (24), each
// corner with its own uv and the face's normal.
std::string cube_obj_split() {
  std::string s = "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  for (const auto& n : kCubeNormals)
    s += std::string("vn ") + std::to_string(n[0]) + " " + std::to_string(n[1]) + " " + std::to_string(n[2]) + "\n";
  for (int f = 0; f < 6; ++f) {
    for (int k = 0; k < 4; ++k) {
      const float* c = kCorners[kCubeQuads[f][k] - 1];
      s += std::string("v ") + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + "\r\n";
    }
    const int base = 4 * f;
    s += "f";
    for (int k = 0; k < 4; ++k)
      s += std::string(" ") + std::to_string(base + k + 1) + "/" + std::to_string(k + 1) + "/" + std::to_string(f + 1);
    s += "\r\n";
  }
  return s;
}

TEST(ImportObj, CubeWithSharedOrSplitVerticesWeldsToEightVerticesAndTwelveTriangles) {
  const auto dir = scratch_dir();
  write_file(dir / "shared.obj", cube_obj_shared());
  write_file(dir / "split.obj", cube_obj_split());
  for (const char* name : {"shared.obj", "split.obj"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = load_mesh(dir / name);
    EXPECT_EQ(mesh.vertex_count(), 8u);
    EXPECT_EQ(mesh.triangle_count(), 12u);
    EXPECT_NEAR(signed_volume(mesh), 1.0, 1e-6);  // closed, outward after triangulation
    const Topology topo = build_topology(mesh);
    EXPECT_EQ(topo.border_edge_count(), 0u);
    EXPECT_EQ(topo.nonmanifold_edge_count(), 0u);
    EXPECT_EQ(mesh.object_names, std::vector<std::string>{name == std::string("shared.obj") ? "shared" : "split"});
    ASSERT_EQ(mesh.materials.size(), 1u);
    EXPECT_EQ(mesh.materials[0].name, "default");
    EXPECT_FALSE(mesh.materials[0].has_diffuse);
  }
  const Mesh shared = load_mesh(dir / "shared.obj");
  EXPECT_FALSE(shared.has_normals());
  EXPECT_FALSE(shared.has_uvs());
  // Already-indexed input keeps the file's vertex order.
  for (std::uint32_t v = 0; v < 8; ++v)
    EXPECT_EQ(shared.positions[v], glm::vec3(kCorners[v][0], kCorners[v][1], kCorners[v][2]));

  const Mesh split = load_mesh(dir / "split.obj");
  ASSERT_TRUE(split.has_normals());
  ASSERT_TRUE(split.has_uvs());
  ASSERT_EQ(split.corner_normals.size(), 36u);
  for (std::uint32_t f = 0; f < 12; ++f)
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(glm::distance(glm::dvec3(split.corner_normals[3 * f + k]), face_normal(split, f)), 0.0, 1e-6);
      const glm::vec2 uv = split.corner_uvs[3 * f + k];
      EXPECT_TRUE((uv.x == 0 || uv.x == 1) && (uv.y == 0 || uv.y == 1));
    }
  // Fan triangulation of quad (a b c d) gives (a b c) (a c d): the second corner of the first
  // triangle carries vt 2 = (1, 0).
  EXPECT_EQ(split.corner_uvs[1], glm::vec2(1, 0));
  EXPECT_EQ(split.corner_uvs[5], glm::vec2(0, 1));
}

TEST(ImportObj, GroupsBecomeObjectsWithTheirTriangles) {
  const auto dir = scratch_dir();
  write_file(dir / "groups.obj", std::string(kCubeVertices) +
                                     "o first\nf 1 2 3 4\nf 5 6 7\n"
                                     "g second\nf 1 5 8\n"
                                     "o empty\n"  // no faces: no object
                                     "g first\nf 2 3 7 6\n");
  const Mesh mesh = load_mesh(dir / "groups.obj");
  ASSERT_EQ(mesh.triangle_count(), 6u);
  EXPECT_EQ(mesh.object_names, (std::vector<std::string>{"first", "second"}));
  const std::vector<std::uint32_t> expected{0, 0, 0, 1, 0, 0};
  EXPECT_EQ(mesh.object_ids, expected);
  EXPECT_EQ(std::count(mesh.object_ids.begin(), mesh.object_ids.end(), 0u), 5);
  EXPECT_EQ(std::count(mesh.object_ids.begin(), mesh.object_ids.end(), 1u), 1);
}

TEST(ImportObj, FacesBeforeAnyGroupBelongToTheFileStem) {
  const auto dir = scratch_dir();
  write_file(dir / "part.obj", std::string(kCubeVertices) + "f 1 2 3\ng lid\nf 5 6 7\n");
  const Mesh mesh = load_mesh(dir / "part.obj");
  EXPECT_EQ(mesh.object_names, (std::vector<std::string>{"part", "lid"}));
  EXPECT_EQ(mesh.object_ids, (std::vector<std::uint32_t>{0, 1}));
}

TEST(ImportObj, MaterialsGiveColoursTexturePathsAndIds) {
  const auto dir = scratch_dir();
  write_file(dir / "mat" / "cube.mtl",
             "# two materials\nnewmtl red\nKa 0 0 0\nKd 1 0 0.25\n\n"
             "newmtl wood\n  Kd 0.5 0.5 0.5\n  map_Kd -s 1 1 1 -clamp on textures\\wood grain.png\n"
             "newmtl grey\nKd 0.3\n");
  write_file(dir / "cube.obj", "mtllib mat/cube.mtl\n" + std::string(kCubeVertices) +
                                   "usemtl wood\nf 1 2 3 4\nusemtl red\nf 5 6 7 8\nusemtl nosuch\nf 1 2 6\n");
  write_file(dir / "mat" / "textures" / "wood grain.png", "");  // a missing texture would be dropped, with a warning
  const Mesh mesh = load_mesh(dir / "cube.obj");
  ASSERT_EQ(mesh.triangle_count(), 5u);
  auto material_of = [&](std::uint32_t f) -> const Material& { return mesh.materials.at(mesh.material_ids[f]); };
  EXPECT_EQ(material_of(0).name, "wood");
  EXPECT_EQ(material_of(1).name, "wood");
  EXPECT_EQ(material_of(2).name, "red");
  EXPECT_EQ(material_of(4).name, "nosuch");
  EXPECT_FALSE(material_of(4).has_diffuse);
  EXPECT_TRUE(material_of(2).has_diffuse);
  EXPECT_EQ(material_of(2).diffuse, glm::vec3(1.0f, 0.0f, 0.25f));
  EXPECT_TRUE(material_of(2).diffuse_texture.empty());
  EXPECT_EQ(material_of(0).diffuse, glm::vec3(0.5f));
  EXPECT_EQ(material_of(0).diffuse_texture, (dir / "mat" / "textures" / "wood grain.png").lexically_normal());
  const auto grey = std::find_if(mesh.materials.begin(), mesh.materials.end(),
                                 [](const Material& m) { return m.name == "grey"; });
  ASSERT_NE(grey, mesh.materials.end());
  EXPECT_EQ(grey->diffuse, glm::vec3(0.3f));
}

TEST(ImportObj, MissingMaterialLibraryIsOnlyAWarning) {
  const auto dir = scratch_dir();
  write_file(dir / "lost.obj", "mtllib nowhere.mtl\n" + std::string(kCubeVertices) + "usemtl red\nf 1 2 3\n");
  ::testing::internal::CaptureStderr();
  const Mesh mesh = load_mesh(dir / "lost.obj");
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("nowhere.mtl"), std::string::npos) << err;
  ASSERT_EQ(mesh.triangle_count(), 1u);
  EXPECT_EQ(mesh.materials.at(mesh.material_ids[0]).name, "red");
  EXPECT_FALSE(mesh.materials.at(mesh.material_ids[0]).has_diffuse);
}

TEST(ImportObj, RelativeIndicesAndAttributeCombinations) {
  const auto dir = scratch_dir();
  write_file(dir / "rel.obj",
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
             "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 2\n"
             "f -4/-3/-1 -3/-2/-1 -2/-1/-1\n"  // v/vt/vn, relative
             "f 1//1 3//1 4//1\n"              // v//vn
             "v 5 5 5\nv 6 5 5\nv 5 6 5\n"
             "f -3 -2 -1\n");                  // relative to the vertices defined so far
  const Mesh mesh = load_mesh(dir / "rel.obj");
  ASSERT_EQ(mesh.triangle_count(), 3u);
  EXPECT_EQ(mesh.vertex_count(), 7u);
  EXPECT_EQ(mesh.positions[mesh.triangles[2][0]], glm::vec3(5, 5, 5));
  EXPECT_EQ(mesh.positions[mesh.triangles[0][1]], glm::vec3(1, 0, 0));
  ASSERT_TRUE(mesh.has_uvs());
  EXPECT_EQ(mesh.corner_uvs[2], glm::vec2(1, 1));
  EXPECT_EQ(mesh.corner_uvs[3], glm::vec2(0, 0));  // no vt: zero
  ASSERT_TRUE(mesh.has_normals());
  EXPECT_EQ(mesh.corner_normals[0], glm::vec3(0, 0, 1));  // normalised on import
  EXPECT_EQ(mesh.corner_normals[4], glm::vec3(0, 0, 1));
  // The third face has no vn: its corners get the face normal (+Z here too).
  EXPECT_NEAR(mesh.corner_normals[6].z, 1.0f, 1e-6f);
}

TEST(ImportObj, ConcavePolygonIsEarClippedWithoutFlippedTriangles) {
  const auto dir = scratch_dir();
  // An L shape of area 3 starting at a vertex whose fan would cross the notch.
  write_file(dir / "ell.obj", "v 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nv 2 0 0\nf 1 2 3 4 5 6\n");
  const Mesh mesh = load_mesh(dir / "ell.obj");
  ASSERT_EQ(mesh.triangle_count(), 4u);
  EXPECT_NEAR(total_area(mesh), 3.0, 1e-9);
  for (std::uint32_t f = 0; f < 4; ++f) EXPECT_NEAR(face_normal(mesh, f).z, 1.0, 1e-9) << "triangle " << f;
}

TEST(ImportObj, LargeFileParsedInChunksMatchesTheSmallCase) {
  // Several MB, so the parallel chunked parser splits it; the relative indices and the group
  // changes must survive chunk borders.
  const auto dir = scratch_dir();
  std::string s;
  const int quads = 120000;
  s.reserve(std::size_t(quads) * 90);
  for (int i = 0; i < quads; ++i) {
    if (i % 1000 == 0) s += std::string("g part") + std::to_string(i / 1000 % 3) + "\n";
    if (i % 500 == 0) s += std::string("usemtl m") + std::to_string(i / 500 % 2) + "\n";
    const std::string x = std::to_string(i);
    s += "v " + x + " 0 0\nv " + x + " 1 0\nv " + x + ".5 1 0\nv " + x + ".5 0 0\nf -4 -1 -2 -3\n";
  }
  write_file(dir / "big.obj", s);
  const Mesh mesh = load_mesh(dir / "big.obj");
  ASSERT_EQ(mesh.triangle_count(), std::size_t(2 * quads));
  EXPECT_EQ(mesh.vertex_count(), std::size_t(4 * quads));
  EXPECT_EQ(mesh.object_names, (std::vector<std::string>{"part0", "part1", "part2"}));
  for (std::uint32_t f = 0; f < mesh.triangle_count(); f += 997) {
    const int quad = int(f / 2);
    EXPECT_EQ(mesh.object_ids[f], std::uint32_t(quad / 1000 % 3));
    EXPECT_EQ(mesh.materials[mesh.material_ids[f]].name, std::string("m") + std::to_string(quad / 500 % 2));
    EXPECT_EQ(mesh.positions[mesh.triangles[f][0]].x, float(quad));
    EXPECT_NEAR(face_normal(mesh, f).z, 1.0, 1e-9);  // (x,0) (x+.5,0) (x+.5,1) (x,1): counter-clockwise
  }
  EXPECT_NEAR(total_area(mesh), 0.5 * quads, 1e-3 * quads);
}

TEST(ImportOptions, UpAxisZRotatesToYAndScaleMultiplies) {
  const auto dir = scratch_dir();
  write_file(dir / "zup.obj", "v 1 2 3\nv 2 2 3\nv 1 3 3\nvn 0 0 1\nf 1//1 2//1 3//1\n");
  ImportOptions options;
  options.up = UpAxis::z;
  options.scale = 2.0;
  const Mesh mesh = load_mesh(dir / "zup.obj", options);
  ASSERT_EQ(mesh.vertex_count(), 3u);
  EXPECT_EQ(mesh.positions[0], glm::vec3(2, 6, -4));  // (x, z, -y) * 2
  EXPECT_EQ(mesh.positions[1], glm::vec3(4, 6, -4));
  EXPECT_EQ(mesh.positions[2], glm::vec3(2, 6, -6));
  EXPECT_EQ(mesh.corner_normals[0], glm::vec3(0, 1, 0));
  // A rotation keeps the winding: the geometric normal still agrees with the file's normal.
  EXPECT_NEAR(glm::dot(face_normal(mesh, 0), glm::dvec3(mesh.corner_normals[0])), 1.0, 1e-6);
}

TEST(Weld, MergesEqualPositionsDropsUnusedAndKeepsDegenerateTriangles) {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {9, 9, 9}, {1, 0, 0}, {-0.0f, 1, 0}, {1, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {4, 6, 5}, {1, 4, 2}};  // the last one is degenerate once welded
  weld_by_position(mesh);
  ASSERT_EQ(mesh.vertex_count(), 4u);  // (9,9,9) unused, (1,0,0) and (-0,1,0) merged
  EXPECT_EQ(mesh.positions, (std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}));
  EXPECT_EQ(mesh.triangles, (std::vector<glm::uvec3>{{0, 1, 2}, {1, 3, 2}, {1, 1, 2}}));
}

TEST(Weld, IsIdempotent) {
  Mesh mesh;
  for (int i = 0; i < 1000; ++i) mesh.positions.push_back(glm::vec3(float(i % 37), float(i % 11), 0.0f));
  for (std::uint32_t i = 0; i + 2 < 1000; i += 3) mesh.triangles.push_back({i, i + 1, i + 2});
  weld_by_position(mesh);
  const Mesh once = mesh;
  weld_by_position(mesh);
  EXPECT_EQ(mesh.positions, once.positions);
  EXPECT_EQ(mesh.triangles, once.triangles);
  EXPECT_EQ(mesh.vertex_count(), 37u * 11u);  // i -> (i mod 37, i mod 11) covers all pairs
}

TEST(Import, SupportedFormatsListsEveryExtension) {
  EXPECT_EQ(supported_mesh_formats(), "obj, ply, stl, off, gltf, glb");
}

}  // namespace
}  // namespace lw
