// Files that claim enormous sizes, and images too large for memory, run under a memory limit:
// each must be refused fast, with a message, and never attempt the allocation. A control run
// proves the limit leaves room for a normal render, so the refusals are Linework's own.
#include <gtest/gtest.h>

#include "test_bad_input_run.h"
#include "test_support.h"
#include "../geometry/test_robust_inputs.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::leftover_temporaries;
using lw::testing::run_linework_limited;
using lw::testing::RunLimits;
using lw::testing::RunResult;
using lw::testing::scratch_dir;
using lw::testing::write_file;

// A normal small render needs about 1 GB of address space (thread stacks, libraries); a file
// of 10^12 faces would need terabytes.
RunLimits memory_limited() {
  RunLimits limits;
  limits.memory_bytes = std::uint64_t(2) << 30;
  limits.timeout_seconds = 30;
  return limits;
}

// `extra` replaces the small default image options.
std::vector<std::string> render_args(const fs::path& mesh, const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"render", mesh.string(), "-o", out.string(), "--quiet"};
  if (extra.empty()) extra = {"--size", "120x90", "--samples", "1"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(BadInputLimits, MemoryLimitLeavesRoomForANormalRender) {
  const fs::path dir = scratch_dir();
  write_file(dir / "box.obj", robust::obj_text(robust::unit_box()));
  const RunResult run = run_linework_limited(render_args(dir / "box.obj", dir / "box.png"), memory_limited());
  ASSERT_EQ(run.exit_code, 0) << run.describe();
  EXPECT_TRUE(fs::is_regular_file(dir / "box.png"));
}

struct HugeClaim {
  std::string name;
  std::string file;
  std::string contents;
  std::string needle;
  std::vector<std::string> extra_args;
};

std::ostream& operator<<(std::ostream& os, const HugeClaim& c) { return os << c.name; }

class BadInputHugeClaim : public ::testing::TestWithParam<HugeClaim> {};

TEST_P(BadInputHugeClaim, RefusedFastWithoutTheAllocation) {
  const HugeClaim& c = GetParam();
  const fs::path dir = scratch_dir();
  write_file(dir / c.file, c.contents);
  const fs::path out = dir / "out.png";
  const RunResult run = run_linework_limited(render_args(dir / c.file, out, c.extra_args), memory_limited());
  ASSERT_FALSE(run.crashed()) << run.describe();
  ASSERT_FALSE(run.timed_out) << run.describe();
  EXPECT_EQ(run.exit_code, 2) << run.describe();
  EXPECT_NE(run.output.find(c.needle), std::string::npos) << "expected '" << c.needle << "' in: " << run.output;
  EXPECT_LT(run.seconds, 15.0) << "not fast: " << run.describe();  // about 0.5 s; generous for a busy machine
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(leftover_temporaries(dir).empty());
}

std::string ply_ascii_header(const std::string& vertices, const std::string& faces) {
  return "ply\nformat ascii 1.0\nelement vertex " + vertices + "\nproperty float x\nproperty float y\nproperty float z\n" +
         "element face " + faces + "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::vector<HugeClaim> huge_claims() {
  using namespace robust;
  const std::string triangle_rows = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  std::string binary_rows;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put_le<float>(binary_rows, v);
  put_le<std::uint8_t>(binary_rows, 3);
  for (std::int32_t i : {0, 1, 2}) put_le<std::int32_t>(binary_rows, i);
  const std::string gltf_huge_accessor =
      R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,)"
      R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],"bufferViews":[{"buffer":0,"byteLength":36}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":1000000000,"type":"VEC3","min":[0,0,0],)"
      R"("max":[1,1,0]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}],)"
      R"("scenes":[{"nodes":[0]}],"scene":0})";
  return {
      {"ply_ascii_1e12_faces", "faces.ply", ply_ascii_header("3", "1000000000000") + triangle_rows, "1000000000000", {}},
      {"ply_binary_1e12_faces", "faces.ply",
       ply_binary_header(3, 1'000'000'000'000) + binary_rows, "1000000000000", {}},
      {"ply_1e12_faces_under_a_raised_limit", "faces.ply", ply_ascii_header("3", "1000000000000") + triangle_rows,
       "more than the file holds", {"--max-triangles", "18446744073709551615"}},
      {"ply_1e12_vertices", "vertices.ply", ply_binary_header(1'000'000'000'000, 1) + binary_rows, "truncated", {}},
      {"ply_list_of_4e9_indices", "list.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uint int vertex_indices\nend_header\n" +
           binary_rows.substr(0, 36) + std::string("\xff\xff\xff\xff", 4) + std::string(12, '\0'),
       "list.ply", {}},
      {"off_1e12_faces", "faces.off", "OFF\n3 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "1000000000000", {}},
      {"off_1e12_vertices", "vertices.off", "OFF\n1000000000000 1 0\n0 0 0\n", "vertices", {}},
      {"off_polygon_of_4e9_corners", "polygon.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n", "face size", {}},
      {"stl_4e9_triangles", "count.stl", stl_binary(one_triangle(), 4'000'000'000u), "4000000000", {}},
      {"stl_40e6_triangles_in_134_bytes", "count.stl", stl_binary(one_triangle(), 40'000'000u), "truncated", {}},
      {"gltf_1e9_vertex_accessor", "accessor.gltf", gltf_huge_accessor, "accessor.gltf", {}},
      {"image_32767_squared", "box.obj", obj_text(unit_box()), "--max-pixels", {"--size", "32767x32767"}},
      {"image_page_a1_at_900_dpi", "box.obj", obj_text(unit_box()), "--max-pixels", {"--page", "A1", "--dpi", "900"}},
      {"image_page_a0_at_3000_dpi", "box.obj", obj_text(unit_box()), "32767 per side", {"--page", "A0", "--dpi", "3000"}},
      {"image_samples_256_at_16k", "box.obj", obj_text(unit_box()), "--samples",
       {"--size", "12000x12000", "--samples", "256"}},
      {"image_under_a_lowered_limit", "box.obj", obj_text(unit_box()), "--max-pixels", {"--max-pixels", "1000"}},
  };
}

INSTANTIATE_TEST_SUITE_P(Claims, BadInputHugeClaim, ::testing::ValuesIn(huge_claims()),
                         [](const ::testing::TestParamInfo<HugeClaim>& param) { return param.param.name; });

}  // namespace
}  // namespace lw
