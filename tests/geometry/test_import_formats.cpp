// PLY, STL, OFF and glTF/GLB import: each format written by the test, loaded, and compared
// with the mesh it was written from.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <string>

#include "geometry/import.h"
#include "geometry/primitives.h"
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

// Same triangles at the same places, whatever the vertex numbering.
void expect_same_geometry(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.triangle_count(), b.triangle_count());
  for (std::uint32_t f = 0; f < a.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.corner(f, k), b.corner(f, k)) << "triangle " << f << " corner " << k;
}

void expect_identical(const Mesh& a, const Mesh& b) {
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.corner_normals, b.corner_normals);
  EXPECT_EQ(a.corner_uvs, b.corner_uvs);
  EXPECT_EQ(a.object_ids, b.object_ids);
  EXPECT_EQ(a.material_ids, b.material_ids);
}

// Appends binary values in either byte order.
class Bytes {
 public:
  explicit Bytes(bool big_endian) : big_(big_endian) {}
  template <typename T>
  void put(T value) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big_ != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
    data.append(reinterpret_cast<const char*>(b), sizeof(T));
  }
  std::string data;

 private:
  bool big_;
};

// ---- PLY ------------------------------------------------------------------------------

const int kCubeQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};

// Corners of [0,1]^3 in the usual order (0,0,0) (1,0,0) (1,1,0) (0,1,0) then z = 1.
glm::vec3 corner(int i) {
  static const float c[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  return {c[i][0], c[i][1], c[i][2]};
}

std::string ply_cube_ascii() {
  std::string s =
      "ply\nformat ascii 1.0\ncomment written by the test\nelement vertex 8\n"
      "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
      "property float nz\nproperty float s\nproperty float t\nelement face 6\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 p = corner(i), n = 2.0f * p - 1.0f;
    s += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + " " + std::to_string(n.x) +
         " " + std::to_string(n.y) + " " + std::to_string(n.z) + " " + std::to_string(p.x) + " " +
         std::to_string(p.y) + "\n";
  }
  for (const auto& q : kCubeQuads)
    s += std::string("4 ") + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
         std::to_string(q[3]) + "\n";
  return s;
}

// Little endian: float coordinates, a vertex list property to skip, uchar/int indices and an
// extra element after the faces.
std::string ply_cube_le() {
  Bytes b(false);
  const std::string header =
      "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 8\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nproperty list uchar float junk\r\nproperty float nx\r\nproperty float ny\r\n"
      "property float nz\r\nproperty float u\r\nproperty float v\r\nproperty uchar red\r\nelement face 6\r\n"
      "property list uchar int vertex_indices\r\nelement edge 2\r\nproperty int vertex1\r\n"
      "property int vertex2\r\nend_header\r\n";
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 p = corner(i), n = 2.0f * p - 1.0f;
    b.put(p.x), b.put(p.y), b.put(p.z);
    b.put(std::uint8_t(2)), b.put(7.0f), b.put(8.0f);
    b.put(n.x), b.put(n.y), b.put(n.z), b.put(p.x), b.put(p.y), b.put(std::uint8_t(200));
  }
  for (const auto& q : kCubeQuads) {
    b.put(std::uint8_t(4));
    for (int k = 0; k < 4; ++k) b.put(std::int32_t(q[k]));
  }
  for (int e = 0; e < 2; ++e) b.put(std::int32_t(e)), b.put(std::int32_t(e + 1));
  return header + b.data;
}

// Big endian: double coordinates, ushort/uint vertex_index lists, texture_u/texture_v.
std::string ply_cube_be() {
  Bytes b(true);
  const std::string header =
      "ply\nformat binary_big_endian 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
      "property double z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty float texture_u\n"
      "property float texture_v\nelement face 6\nproperty list ushort uint vertex_index\nend_header\n";
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 p = corner(i), n = 2.0f * p - 1.0f;
    b.put(double(p.x)), b.put(double(p.y)), b.put(double(p.z));
    b.put(n.x), b.put(n.y), b.put(n.z), b.put(p.x), b.put(p.y);
  }
  for (const auto& q : kCubeQuads) {
    b.put(std::uint16_t(4));
    for (int k = 0; k < 4; ++k) b.put(std::uint32_t(q[k]));
  }
  return header + b.data;
}

TEST(ImportPly, AsciiLittleAndBigEndianGiveIdenticalMeshes) {
  const auto dir = scratch_dir();
  write_file(dir / "ascii.ply", ply_cube_ascii());
  write_file(dir / "le.ply", ply_cube_le());
  write_file(dir / "be.PLY", ply_cube_be());  // extension case does not matter
  const Mesh ascii = load_mesh(dir / "ascii.ply");
  ASSERT_EQ(ascii.vertex_count(), 8u);
  ASSERT_EQ(ascii.triangle_count(), 12u);
  EXPECT_NEAR(signed_volume(ascii), 1.0, 1e-6);
  EXPECT_EQ(build_topology(ascii).border_edge_count(), 0u);
  ASSERT_TRUE(ascii.has_normals());
  ASSERT_TRUE(ascii.has_uvs());
  for (std::uint32_t f = 0; f < 12; ++f)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = ascii.positions[ascii.triangles[f][k]];
      EXPECT_NEAR(glm::distance(ascii.corner_normals[3 * f + k], glm::normalize(2.0f * p - 1.0f)), 0.0f, 1e-6f);
      EXPECT_EQ(ascii.corner_uvs[3 * f + k], glm::vec2(p.x, p.y));
    }
  {
    SCOPED_TRACE("little endian");
    expect_identical(ascii, load_mesh(dir / "le.ply"));
  }
  {
    SCOPED_TRACE("big endian");
    expect_identical(ascii, load_mesh(dir / "be.PLY"));
  }
}

TEST(ImportPly, PerFaceTexcoordsBecomeCornerUvs) {
  const auto dir = scratch_dir();
  write_file(dir / "tex.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\n"
             "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 6 0.1 0.2 0.3 0.4 0.5 0.6\n");
  const Mesh mesh = load_mesh(dir / "tex.ply");
  ASSERT_TRUE(mesh.has_uvs());
  EXPECT_EQ(mesh.corner_uvs, (std::vector<glm::vec2>{{0.1f, 0.2f}, {0.3f, 0.4f}, {0.5f, 0.6f}}));
  EXPECT_FALSE(mesh.has_normals());
}

// ---- STL ------------------------------------------------------------------------------

std::string stl_binary(const Mesh& mesh, const std::string& header_text) {
  Bytes b(false);
  std::string header = header_text;
  header.resize(80, ' ');
  b.data = header;
  b.put(std::uint32_t(mesh.triangle_count()));
  for (std::uint32_t f = 0; f < mesh.triangle_count(); ++f) {
    const glm::vec3 n(face_normal(mesh, f));
    b.put(n.x), b.put(n.y), b.put(n.z);
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = mesh.positions[mesh.triangles[f][k]];
      b.put(p.x), b.put(p.y), b.put(p.z);
    }
    b.put(std::uint16_t(0));
  }
  return b.data;
}

std::string stl_ascii_solid(const Mesh& mesh, const std::string& name) {
  std::string s = "solid " + name + "\n";
  for (std::uint32_t f = 0; f < mesh.triangle_count(); ++f) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = mesh.positions[mesh.triangles[f][k]];
      s += std::string("      vertex ") + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid " + name + "\n";
}

TEST(ImportStl, BinaryAndAsciiWeldTheFacetCopies) {
  const auto dir = scratch_dir();
  const Mesh box = make_box({0, 0, 0}, {1, 2, 3});
  write_file(dir / "box_bin.stl", stl_binary(box, "solid binary files may start like this"));
  write_file(dir / "box_ascii.stl", stl_ascii_solid(box, "box"));
  for (const char* name : {"box_bin.stl", "box_ascii.stl"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = load_mesh(dir / name);
    EXPECT_EQ(mesh.vertex_count(), 8u);
    EXPECT_EQ(mesh.triangle_count(), 12u);
    EXPECT_NEAR(signed_volume(mesh), 6.0, 1e-5);
    EXPECT_EQ(build_topology(mesh).border_edge_count(), 0u);
    EXPECT_FALSE(mesh.has_normals());
    expect_same_geometry(mesh, box);
  }
  EXPECT_EQ(load_mesh(dir / "box_ascii.stl").object_names, std::vector<std::string>{"box"});
  EXPECT_EQ(load_mesh(dir / "box_bin.stl").object_names, std::vector<std::string>{"box_bin"});
}

TEST(ImportStl, AsciiSolidsBecomeObjects) {
  const auto dir = scratch_dir();
  const Mesh a = make_box({0, 0, 0}, {1, 1, 1}), b = make_box({2, 0, 0}, {3, 1, 1});
  write_file(dir / "two.stl", stl_ascii_solid(a, "left") + stl_ascii_solid(b, "right"));
  const Mesh mesh = load_mesh(dir / "two.stl");
  EXPECT_EQ(mesh.vertex_count(), 16u);
  EXPECT_EQ(mesh.object_names, (std::vector<std::string>{"left", "right"}));
  ASSERT_EQ(mesh.triangle_count(), 24u);
  EXPECT_EQ(mesh.object_ids[11], 0u);
  EXPECT_EQ(mesh.object_ids[12], 1u);
}

// ---- OFF ------------------------------------------------------------------------------

TEST(ImportOff, PlainColouredAndNormalVariants) {
  const auto dir = scratch_dir();
  std::string plain = "OFF\n# a cube\n\n8 6 12\n";
  std::string coloured = "COFF 8 6 0\n";
  std::string with_normals = "NOFF\n8 6 0\n";
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 p = corner(i), n = 2.0f * p - 1.0f;
    const std::string xyz = std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z);
    plain += xyz + "   # vertex " + std::to_string(i) + "\n";
    coloured += xyz + " 255 0 0" + (i % 2 ? " 255" : "") + "\n";  // alpha is optional
    with_normals += xyz + " " + std::to_string(n.x) + " " + std::to_string(n.y) + " " + std::to_string(n.z) + "\n";
  }
  for (const auto& q : kCubeQuads) {
    const std::string face = std::string("4 ") + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " +
                             std::to_string(q[2]) + " " + std::to_string(q[3]);
    plain += face + "\n";
    coloured += face + " 0.5 0.5 0.5 1\n";
    with_normals += face + "\n";
  }
  write_file(dir / "plain.off", plain);
  write_file(dir / "coloured.off", coloured);
  write_file(dir / "normals.off", with_normals);
  const Mesh reference = load_mesh(dir / "plain.off");
  ASSERT_EQ(reference.vertex_count(), 8u);
  ASSERT_EQ(reference.triangle_count(), 12u);
  EXPECT_NEAR(signed_volume(reference), 1.0, 1e-6);
  EXPECT_FALSE(reference.has_normals());
  expect_same_geometry(load_mesh(dir / "coloured.off"), reference);
  const Mesh normals = load_mesh(dir / "normals.off");
  expect_same_geometry(normals, reference);
  ASSERT_TRUE(normals.has_normals());
  const glm::vec3 p = normals.positions[normals.triangles[0][0]];
  EXPECT_NEAR(glm::distance(normals.corner_normals[0], glm::normalize(2.0f * p - 1.0f)), 0.0f, 1e-6f);
}

TEST(ImportOff, MatchesTheSameCubeFromPly) {
  const auto dir = scratch_dir();
  std::string off = "OFF\n8 6 0\n";
  for (int i = 0; i < 8; ++i)
    off += std::to_string(corner(i).x) + " " + std::to_string(corner(i).y) + " " + std::to_string(corner(i).z) + "\n";
  for (const auto& q : kCubeQuads)
    off += std::string("4 ") + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
           std::to_string(q[3]) + "\n";
  write_file(dir / "cube.off", off);
  write_file(dir / "cube.ply", ply_cube_ascii());
  const Mesh a = load_mesh(dir / "cube.off"), b = load_mesh(dir / "cube.ply");
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
}

// ---- glTF -----------------------------------------------------------------------------

std::string base64(const std::string& data) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    const auto n = std::uint32_t(std::uint8_t(data[i])) << 16 | std::uint32_t(std::uint8_t(data[i + 1])) << 8 |
                   std::uint8_t(data[i + 2]);
    for (int k = 3; k >= 0; --k) out += kAlphabet[(n >> (6 * k)) & 63];
  }
  if (i < data.size()) {
    std::uint32_t n = std::uint32_t(std::uint8_t(data[i])) << 16;
    if (i + 1 < data.size()) n |= std::uint32_t(std::uint8_t(data[i + 1])) << 8;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < data.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// A unit square in z = 0 (two triangles), under a child node (translation 10,0,0, scale 2) of
// a root node (translation 0,5,0), with a base colour: world x in [10,12], y in [5,7].
std::string square_buffer() {
  Bytes b(false);
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& v : p) b.put(v[0]), b.put(v[1]), b.put(v[2]);
  for (int i : {0, 1, 2, 0, 2, 3}) b.put(std::uint16_t(i));
  const float uv[4][2] = {{0.0f, 0.125f}, {1.0f, 0.25f}, {1.0f, 0.5f}, {0.0f, 0.75f}};
  for (const auto& t : uv) b.put(t[0]), b.put(t[1]);
  return b.data;  // 48 + 12 + 32 bytes
}

std::string square_gltf_json(const std::string& buffer_uri) {
  const std::string uri = buffer_uri.empty() ? "" : ",\"uri\":\"" + buffer_uri + "\"";
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
  "nodes":[{"name":"root","translation":[0,5,0],"children":[1]},
           {"name":"quad_node","mesh":0,"translation":[10,0,0],"scale":[2,2,2]}],
  "meshes":[{"name":"quad","primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":2},"indices":1,"material":0}]}],
  "materials":[{"name":"paint","pbrMetallicRoughness":{"baseColorFactor":[0.2,0.4,0.6,1.0]}}],
  "buffers":[{"byteLength":92)" + uri + R"(}],
  "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48,"target":34962},
                 {"buffer":0,"byteOffset":48,"byteLength":12,"target":34963},
                 {"buffer":0,"byteOffset":60,"byteLength":32,"target":34962}],
  "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
               {"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"},
               {"bufferView":2,"componentType":5126,"count":4,"type":"VEC2"}]})";
}

std::string square_glb() {
  std::string json = square_gltf_json("");
  while (json.size() % 4) json += ' ';
  const std::string bin = square_buffer();
  Bytes b(false);
  b.data = "glTF";
  b.put(std::uint32_t(2));
  b.put(std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  b.put(std::uint32_t(json.size()));
  b.data += "JSON" + json;
  b.put(std::uint32_t(bin.size()));
  b.data += std::string("BIN\0", 4) + bin;
  return b.data;
}

void expect_square(const Mesh& mesh) {
  ASSERT_EQ(mesh.vertex_count(), 4u);
  ASSERT_EQ(mesh.triangle_count(), 2u);
  const Bounds3 bounds = mesh_bounds(mesh);
  EXPECT_EQ(bounds.lo, glm::dvec3(10, 5, 0));
  EXPECT_EQ(bounds.hi, glm::dvec3(12, 7, 0));
  for (std::uint32_t f = 0; f < 2; ++f) EXPECT_NEAR(face_normal(mesh, f).z, 1.0, 1e-9);
  EXPECT_EQ(mesh.object_names, std::vector<std::string>{"quad_node"});
  // glTF puts the uv origin top-left; corner uvs use OBJ's bottom-left origin: v -> 1 - v.
  ASSERT_TRUE(mesh.has_uvs());
  EXPECT_FALSE(mesh.has_normals());
  for (std::uint32_t c = 0; c < 6; ++c) {
    const glm::vec3 p = mesh.positions[mesh.triangles[c / 3][c % 3]];
    const int i = p.x == 10 ? (p.y == 5 ? 0 : 3) : (p.y == 5 ? 1 : 2);
    const float file_v[4] = {0.125f, 0.25f, 0.5f, 0.75f};
    EXPECT_EQ(mesh.corner_uvs[c], glm::vec2(i == 1 || i == 2 ? 1.0f : 0.0f, 1.0f - file_v[i])) << "corner " << c;
  }
  const Material& m = mesh.materials.at(mesh.material_ids[0]);
  EXPECT_EQ(m.name, "paint");
  EXPECT_TRUE(m.has_diffuse);
  EXPECT_NEAR(glm::distance(m.diffuse, glm::vec3(0.2f, 0.4f, 0.6f)), 0.0f, 1e-6f);
}

TEST(ImportGltf, EmbeddedBufferNodeTransformsAndBaseColour) {
  const auto dir = scratch_dir();
  write_file(dir / "square.gltf",
             square_gltf_json("data:application/octet-stream;base64," + base64(square_buffer())));
  expect_square(load_mesh(dir / "square.gltf"));
}

TEST(ImportGltf, BinaryGlb) {
  const auto dir = scratch_dir();
  write_file(dir / "square.glb", square_glb());
  expect_square(load_mesh(dir / "square.glb"));
}

}  // namespace
}  // namespace lw
