// Bad input: every case must end in an InputError whose message starts with the file path and
// says what is wrong, never a crash, a hang or an unbounded allocation.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <random>
#include <string>

#include "geometry/error.h"
#include "geometry/import.h"
#include "tests/geometry/test_robust_inputs.h"
#include "tests/support/test_support.h"

namespace lw {
namespace {

using lw::testing::scratch_dir;
using lw::testing::write_file;

void expect_input_error(const std::filesystem::path& path, const std::string& needle, const ImportOptions& options = {}) {
  try {
    const Mesh mesh = load_mesh(path, options);
    ADD_FAILURE() << path << " loaded (" << mesh.triangle_count() << " triangles), expected an error with '"
                  << needle << "'";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(needle), std::string::npos) << "message: " << message << "\nexpected: " << needle;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  }
}

void expect_error_for(const std::filesystem::path& path, const std::string& content, const std::string& needle,
                      const ImportOptions& options = {}) {
  write_file(path, content);
  SCOPED_TRACE(path.filename().string());
  expect_input_error(path, needle, options);
}

using robust::put_le;

const std::string kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

TEST(ImportErrors, FileLevelProblems) {
  const auto dir = scratch_dir();
  expect_input_error(dir / "nope.obj", "file not found");
  write_file(dir / "mesh.xyz", kTriangleObj);
  expect_input_error(dir / "mesh.xyz", "unknown mesh format '.xyz' (supported: obj, ply, stl, off, gltf, glb)");
  write_file(dir / "noext", kTriangleObj);
  expect_input_error(dir / "noext", "unknown mesh format");
  std::filesystem::create_directories(dir / "folder.obj");
  expect_input_error(dir / "folder.obj", "not a regular file");
  for (const char* name : {"empty.obj", "empty.ply", "empty.stl", "empty.off", "empty.gltf", "empty.glb"})
    expect_error_for(dir / name, "", "empty file");
  ImportOptions bad_scale;
  bad_scale.scale = -1.0;
  write_file(dir / "ok.obj", kTriangleObj);
  expect_input_error(dir / "ok.obj", "scale", bad_scale);
}

TEST(ImportErrors, ObjContent) {
  const auto dir = scratch_dir();
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_error_for(dir / "novertices.obj", "# nothing\nvn 0 0 1\n", "no triangles");
  expect_error_for(dir / "points.obj", v3 + "p 1 2\nl 1 2\nf 1 2\n", "no triangles");
  expect_error_for(dir / "range.obj", v3 + "f 1 2 9\n", "face 1: vertex index 9 out of range (3 defined)");
  expect_error_for(dir / "zero.obj", v3 + "f 0 1 2\n", "line 4: face index 0");
  expect_error_for(dir / "negative.obj", v3 + "f -1 -2 -4\n", "relative vertex index reaches before the first vertex");
  expect_error_for(dir / "uv.obj", v3 + "vt 0 0\nf 1/1 2/5 3/1\n", "texture coordinate index 5 out of range");
  expect_error_for(dir / "normal.obj", v3 + "vn 0 0 1\nf 1//1 2//1 3//2\n", "normal index 2 out of range");
  expect_error_for(dir / "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1: non-finite vertex coordinate");
  expect_error_for(dir / "inf.obj", v3 + "v 0 -inf 0\nf 1 2 3\n", "line 4: non-finite vertex coordinate");
  expect_error_for(dir / "huge.obj", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite vertex coordinate");
  expect_error_for(dir / "beyond_float.obj", "v 1e39 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite");
  expect_error_for(dir / "word.obj", "v 1 2 banana\n", "line 1: bad vertex coordinate 'banana'");
  expect_error_for(dir / "short.obj", "v 1 2\n", "line 1: bad vertex coordinate");
  expect_error_for(dir / "face.obj", v3 + "f 1 2 x\n", "line 4: bad face index 'x'");
  expect_error_for(dir / "slashes.obj", v3 + "f 1/a 2 3\n", "bad face index");
  expect_error_for(dir / "binary.obj", v3 + std::string("f 1 2 3\0\x01", 9), "NUL");
  ImportOptions limit;
  limit.max_triangles = 1;
  expect_error_for(dir / "limit.obj", v3 + "v 1 1 0\nf 1 2 3 4\n", "claims 2 triangles, more than the limit of 1", limit);

  // Underflow is not an error: it is zero.
  write_file(dir / "tiny.obj", "v 1e-999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(load_mesh(dir / "tiny.obj").positions[0], glm::vec3(0.0f));
}

std::string ply_header(const std::string& format, std::uint64_t vertices, std::uint64_t faces) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string ply_binary_body(int vertices, int faces) {
  std::string s;
  for (int i = 0; i < vertices; ++i) put_le(s, float(i)), put_le(s, float(i * i)), put_le(s, 1.0f);
  for (int f = 0; f < faces; ++f) {
    put_le(s, std::uint8_t(3));
    for (int k = 0; k < 3; ++k) put_le(s, std::int32_t((f + k) % vertices));
  }
  return s;
}

TEST(ImportErrors, PlyContent) {
  const auto dir = scratch_dir();
  const std::string le = "binary_little_endian";
  // 500 faces promised, 120 and a half written.
  expect_error_for(dir / "mesh.ply", ply_header(le, 8, 500) + ply_binary_body(8, 120) + std::string("\x03\x01\0", 3),
                   "truncated binary data at face 120 of 500");
  expect_error_for(dir / "vertices.ply", ply_header(le, 8, 1) + ply_binary_body(5, 0),
                   "truncated binary data");
  // Claims that must be refused before anything is allocated.
  expect_error_for(dir / "trillion.ply", ply_header(le, 3, 1'000'000'000'000ull) + ply_binary_body(3, 1),
                   "claims 1000000000000 faces, more than the limit of 50000000 triangles (max_triangles)");
  expect_error_for(dir / "billion.ply", ply_header(le, 1'000'000'000ull, 1) + ply_binary_body(3, 1),
                   "the header claims 1000000000 vertex rows");
  expect_error_for(dir / "ascii_billion.ply", ply_header("ascii", 1'000'000'000ull, 1) + "0 0 0\n",
                   "more than the file holds");
  expect_error_for(dir / "index.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                   "face 0 refers to vertex 3");
  expect_error_for(dir / "negative.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n",
                   "refers to vertex -1");
  expect_error_for(dir / "nan.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
                   "non-finite coordinate at vertex 1");
  expect_error_for(dir / "word.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n",
                   "bad number 'zero' at vertex 1 of 3");
  expect_error_for(dir / "eof.ply", ply_header("ascii", 3, 2) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                   "unexpected end of file at face 1 of 2");
  expect_error_for(dir / "magic.ply", "plx\nformat ascii 1.0\nend_header\n", "not a PLY file");
  expect_error_for(dir / "format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown format");
  expect_error_for(dir / "noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "no end_header");
  expect_error_for(dir / "type.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\nend_header\n",
                   "unknown property type");
  expect_error_for(dir / "cloud.ply",
                   "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                   "end_header\n0 0 0\n",
                   "no faces");
  ImportOptions limit;
  limit.max_triangles = 2;
  expect_error_for(dir / "quads.ply", ply_header("ascii", 4, 2) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n4 0 1 2 3\n",
                   "claims 4 triangles, more than the limit of 2", limit);
}

std::string stl_binary(std::uint32_t claimed, std::uint32_t written, float value = 1.0f) {
  std::string s(80, ' ');
  put_le(s, claimed);
  for (std::uint32_t f = 0; f < written; ++f) {
    for (std::uint32_t i = 0; i < 12; ++i) put_le(s, i == 4 ? value : float(i % 3 == f % 3));
    put_le(s, std::uint16_t(0));
  }
  return s;
}

TEST(ImportErrors, StlContent) {
  const auto dir = scratch_dir();
  expect_error_for(dir / "cut.stl", stl_binary(12, 5) + "abc", "truncated binary data at triangle 5 of 12");
  expect_error_for(dir / "nan.stl", stl_binary(2, 2, std::nanf("")), "non-finite coordinate in triangle 0");
  expect_error_for(dir / "inf.stl", stl_binary(2, 2, HUGE_VALF), "non-finite");
  expect_error_for(dir / "zero.stl", stl_binary(0, 0), "no triangles");
  expect_error_for(dir / "short.stl", "abc", "not an STL file");
  expect_error_for(dir / "claim.stl", stl_binary(4'000'000'000u, 1), "more than the limit of 50000000 triangles");
  expect_error_for(dir / "ascii.stl", "solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0\n",
                   "line 5: bad vertex coordinate");
  expect_error_for(dir / "open.stl", "solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\n", "end of file inside a facet");
  expect_error_for(dir / "two.stl", "solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n",
                   "line 7: facet with 2 vertices");
  expect_error_for(dir / "words.stl", "solid x\nhello world\n", "line 2: unexpected 'hello'");
  expect_error_for(dir / "empty_solid.stl", "solid x\nendsolid x\n", "no triangles");
}

TEST(ImportErrors, OffContent) {
  const auto dir = scratch_dir();
  expect_error_for(dir / "noheader.off", "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "not an OFF file");
  expect_error_for(dir / "four.off", "4OFF\n3 1 0\n", "unsupported OFF variant");
  expect_error_for(dir / "eof.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "unexpected end of file reading vertex");
  expect_error_for(dir / "index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "line 6: face 0 refers to vertex 7");
  expect_error_for(dir / "nan.off", "OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n", "line 4: non-finite coordinate at vertex 1");
  expect_error_for(dir / "claims.off", "OFF\n2000000000 1 0\n0 0 0\n", "more than the file holds");
  expect_error_for(dir / "faces.off", "OFF\n3 900000000000 0\n0 0 0\n1 0 0\n0 1 0\n", "max_triangles");
  expect_error_for(dir / "word.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "line 4: bad number in vertex 'x'");
  expect_error_for(dir / "size.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", "bad face size");
}

TEST(ImportErrors, GltfContent) {
  const auto dir = scratch_dir();
  expect_error_for(dir / "broken.gltf", "{ this is not json", "cannot read glTF");
  expect_error_for(dir / "nomesh.gltf", R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[]}],"scene":0})", "");
  expect_error_for(dir / "junk.glb", "glTF\x02\0\0\0garbage", "cannot read glTF");
}

// Bytes from a fixed seed, written under every supported extension.
TEST(ImportErrors, RandomBytesUnderEveryExtension) {
  const auto dir = scratch_dir();
  std::mt19937 rng(7);
  for (int round = 0; round < 4; ++round) {
    std::string junk(std::size_t(50 + 400 * round), '\0');
    for (char& c : junk) c = char(rng());
    for (const char* ext : {".obj", ".ply", ".stl", ".off", ".gltf", ".glb"}) {
      const auto path = dir / ("junk" + std::to_string(round) + ext);
      write_file(path, junk);
      SCOPED_TRACE(path.filename().string());
      expect_input_error(path, "");
    }
  }
}

// Cuts and corrupts valid files: every outcome must be a valid mesh or an InputError.
void mutate_and_load(const std::filesystem::path& path, const std::string& valid, std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto check = [&](const std::string& content, const std::string& what) {
    write_file(path, content);
    try {
      const Mesh mesh = load_mesh(path);
      validate_mesh(mesh);
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path.string(), 0), 0u) << what << ": " << e.what();
    }
  };
  for (std::size_t cut = 0; cut < valid.size(); cut += 1 + valid.size() / 97) check(valid.substr(0, cut), std::string("cut ") + std::to_string(cut));
  for (int round = 0; round < 150; ++round) {
    std::string content = valid;
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % content.size();
      const char choices[] = {'0', '9', '-', ' ', '\n', '/', '.', 'e', 'x', '\0', '\xff', '#'};
      content[at] = rng() % 2 ? choices[rng() % sizeof(choices)] : char(rng());
    }
    check(content, std::string("round ") + std::to_string(round));
  }
}

TEST(ImportErrors, CutAndCorruptedFilesNeverCrash) {
  const auto dir = scratch_dir();
  ::testing::internal::CaptureStderr();  // the warnings of a thousand broken files
  std::string obj = "o a\n";
  for (int i = 0; i < 20; ++i)
    obj += std::string("v ") + std::to_string(i) + " " + std::to_string(i % 3) + " 0.5\nvt 0.1 0.2\nvn 0 0 1\n";
  for (int i = 1; i + 3 <= 20; ++i)
    obj += std::string("f ") + std::to_string(i) + "/1/1 " + std::to_string(i + 1) + "/2/2 -1//-1 " + std::to_string(i + 2) + "\n";
  mutate_and_load(dir / "m.obj", obj, 1);

  std::string ply = ply_header("binary_little_endian", 8, 6) + ply_binary_body(8, 6);
  mutate_and_load(dir / "m.ply", ply, 2);
  std::string ascii_ply = ply_header("ascii", 4, 2) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 1 2\n";
  mutate_and_load(dir / "a.ply", ascii_ply, 3);

  std::string stl = stl_binary(6, 6);
  mutate_and_load(dir / "m.stl", stl, 4);
  std::string ascii_stl = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                          "endloop\nendfacet\nendsolid s\n";
  mutate_and_load(dir / "a.stl", ascii_stl, 5);

  std::string off = "OFF\n# c\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 2 0\n4 0 1 2 3\n3 3 2 4\n3 0 1 4 1 0 0\n";
  mutate_and_load(dir / "m.off", off, 6);
  ::testing::internal::GetCapturedStderr();
}

}  // namespace
}  // namespace lw
