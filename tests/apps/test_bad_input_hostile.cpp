// Hostile values rather than hostile meshes: numbers that are not finite or not in range (on
// the command line and in scene files), degenerate cameras, glTF node graphs that explode,
// references to files that never end (devices, FIFOs), scene files built to exhaust memory.
// Each is refused with exit 2 and a message naming the option, key or file, or drawn; never a
// signal, a hang (the run's time limit) or an unbounded allocation (the memory limit).
#include <gtest/gtest.h>

#include <sys/stat.h>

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

RunLimits memory_limited() {
  RunLimits limits;
  limits.memory_bytes = std::uint64_t(2) << 30;
  return limits;
}

std::vector<std::string> small_render(const fs::path& mesh, const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"render", mesh.string(), "-o", out.string(), "--size", "100x80", "--samples", "1", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

void expect_refused(const RunResult& run, const std::string& needle, const fs::path& out) {
  ASSERT_FALSE(run.crashed()) << run.describe();
  ASSERT_FALSE(run.timed_out) << run.describe();
  EXPECT_EQ(run.exit_code, 2) << run.describe();
  EXPECT_NE(run.output.find(needle), std::string::npos) << "expected '" << needle << "' in: " << run.output;
  EXPECT_LE(run.output.size(), 600u) << run.output;
  EXPECT_FALSE(fs::exists(out));
}

// ---- numbers ----

struct NumberCase {
  std::string name;
  std::vector<std::string> args;
  std::string needle;  // the option (or key) the message must name
};
std::ostream& operator<<(std::ostream& os, const NumberCase& c) { return os << c.name; }

class HostileNumber : public ::testing::TestWithParam<NumberCase> {};

TEST_P(HostileNumber, RefusedNamingTheOption) {
  const NumberCase& c = GetParam();
  const fs::path dir = scratch_dir();
  write_file(dir / "box.obj", robust::obj_text(robust::unit_box()));
  const RunResult run = run_linework_limited(small_render(dir / "box.obj", dir / "out.png", c.args), memory_limited());
  expect_refused(run, c.needle, dir / "out.png");
  EXPECT_TRUE(leftover_temporaries(dir).empty());
}

std::vector<NumberCase> number_cases() {
  return {
      {"fov_nan", {"--fov", "nan"}, "--fov"},
      {"fov_inf", {"--fov", "inf"}, "--fov"},
      {"azimuth_nan", {"--azimuth", "nan"}, "--azimuth"},
      {"azimuth_inf", {"--azimuth", "-inf"}, "--azimuth"},
      {"elevation_nan", {"--elevation", "nan"}, "--elevation"},
      {"line_scale_nan", {"--line-scale", "nan"}, "--line-scale"},
      {"frame_margin_nan", {"--frame-margin", "nan"}, "--frame-margin"},
      {"dpi_nan", {"--dpi", "nan"}, "--dpi"},
      {"taper_nan", {"--taper", "nan"}, "--taper"},
      {"curves_inf", {"--curves", "inf"}, "--curves"},
      {"depth_width_nan", {"--depth-width", "nan"}, "--depth-width"},
      {"crease_angle_1e999", {"--crease-angle", "1e999"}, "--crease-angle"},
      {"ortho_1e30", {"--ortho", "1e30"}, "--ortho"},
      {"scale_nan", {"--scale", "nan"}, "--scale"},
      {"max_triangles_minus_one", {"--max-triangles", "-1"}, "--max-triangles"},
      {"eye_1e30", {"--eye", "1e30,0,0"}, "--eye"},
      {"eye_nan", {"--eye", "nan,0,0"}, "--eye"},
      {"target_inf", {"--eye", "0,0,5", "--target", "0,inf,0"}, "--target"},
      {"up_zero", {"--eye", "0,0,3", "--up", "0,0,0"}, "--up"},
      {"up_along_the_view", {"--eye", "0,5,0", "--target", "0,0,0", "--up", "0,1,0"}, "--up"},
      {"eye_at_target", {"--eye", "1,1,1", "--target", "1,1,1"}, "--target"},
      {"size_over_cairo_limit", {"--size", "32768x1"}, "--size"},
      {"width_over_cairo_limit", {"--width", "32768"}, "--width"},
      {"page_1e308_inches", {"--page", "1e308x1e308in"}, "page"},
  };
}

INSTANTIATE_TEST_SUITE_P(Options, HostileNumber, ::testing::ValuesIn(number_cases()),
                         [](const ::testing::TestParamInfo<NumberCase>& p) { return p.param.name; });

// The same values in a scene file: camera keys and scene-only numbers.
struct SceneCase {
  std::string name;
  std::string scene;  // JSON; "box.obj" is beside it
  std::string needle;
};
std::ostream& operator<<(std::ostream& os, const SceneCase& c) { return os << c.name; }

class HostileScene : public ::testing::TestWithParam<SceneCase> {};

TEST_P(HostileScene, RefusedNamingTheKeyWithinTheLimits) {
  const SceneCase& c = GetParam();
  const fs::path dir = scratch_dir();
  write_file(dir / "box.obj", robust::obj_text(robust::unit_box()));
  write_file(dir / "scene.json", c.scene);
  const RunResult run = run_linework_limited(
      {"render", "--scene", (dir / "scene.json").string(), "--size", "100x80", "--samples", "1", "--quiet"},
      memory_limited());
  expect_refused(run, c.needle, dir / "scene.png");
  EXPECT_TRUE(leftover_temporaries(dir).empty());
}

std::string many_cameras(std::size_t n, bool duplicate) {
  std::string s = R"({"meshes": ["box.obj"], "cameras": [)";
  for (std::size_t i = 0; i < n; ++i) {
    s += i ? R"(,{"name": "c)" : R"({"name": "c)";
    s += std::to_string(i);
    s += "\"}";
  }
  if (duplicate) s += R"(, {"name": "c7"})";
  return s + "]}";
}

std::vector<SceneCase> scene_cases() {
  return {
      {"camera_fov_nan", R"({"meshes": ["box.obj"], "cameras": [{"name": "a", "fov": "nan"}]})", "scene.json:1: key 'fov'"},
      {"camera_eye_1e30", R"({"meshes": ["box.obj"], "cameras": [{"name": "a", "eye": [1e30, 0, 0]}]})", "key 'eye'"},
      {"camera_up_zero", R"({"meshes": ["box.obj"], "cameras": [{"name": "a", "eye": [0, 0, 3], "up": [0, 0, 0]}]})",
       "--up"},
      {"top_level_azimuth_inf", R"({"meshes": ["box.obj"], "azimuth": "inf"})", "key 'azimuth'"},
      {"translate_1e999", R"({"meshes": [{"file": "box.obj", "translate": [1e999, 0, 0]}]})", "translate"},
      {"rotate_1e300", R"({"meshes": [{"file": "box.obj", "rotate": [0, 1e300, 0]}]})", "rotate"},
      {"dash_1e_minus_300", R"({"meshes": ["box.obj"], "lines": [{"types": "contour", "dash": [1e-300, 2]}]})", "dash"},
      {"nested_100000_deep", "{\"meshes\": " + std::string(100000, '[') + std::string(100000, ']') + "}", "nested deeper"},
      {"frame_width_999999999",
       R"({"meshes": ["box.obj"], "turntable": 2, "outputs": ["f{frame:0999999999d}.png"]})", "frame width"},
      // {frame:0d} is a plain number (no stoi error); the batch is then refused for g.png, which
      // both frames would write.
      {"frame_width_empty_is_plain",
       R"({"meshes": ["box.obj"], "turntable": 2, "outputs": ["f{frame:0d}.png", "g.png"]})", "would both write"},
      {"duplicate_among_200000_cameras", many_cameras(200000, true), "two cameras are named 'c7'"},
  };
}

INSTANTIATE_TEST_SUITE_P(Scenes, HostileScene, ::testing::ValuesIn(scene_cases()),
                         [](const ::testing::TestParamInfo<SceneCase>& p) { return p.param.name; });

TEST(HostileScene, OneSliceOfAHugeBatchPlansOnlyItsOwnJobs) {
  // 20 cameras x 100,000 turntable frames = 2 x 10^6 jobs; slice 0 of 200,000 holds jobs 0,
  // 200,000, ...: one per second camera. Planned in full, they would not fit the memory limit.
  const fs::path dir = scratch_dir();
  write_file(dir / "box.obj", robust::obj_text(robust::unit_box()));
  std::string scene = R"({"meshes": ["box.obj"], "turntable": 100000, "outputs": ["{camera}-{frame:06d}.png"], "cameras": [)";
  for (int i = 0; i < 20; ++i) {
    scene += i ? R"(,{"name": "c)" : R"({"name": "c)";
    scene += std::to_string(i);
    scene += "\"}";
  }
  write_file(dir / "scene.json", scene + "]}");
  RunLimits limits = memory_limited();
  limits.timeout_seconds = 120;
  const RunResult run = run_linework_limited({"render", "--scene", (dir / "scene.json").string(), "--jobs", "200000",
                                              "--job", "0", "--list-jobs"},
                                             limits);
  ASSERT_EQ(run.exit_code, 0) << run.describe();
  std::size_t lines = 0;
  for (char ch : run.output) lines += ch == '\n';
  EXPECT_EQ(lines, 10u) << run.output;
  EXPECT_NE(run.output.find("200000\tc2\t0\t"), std::string::npos) << run.output;  // camera 2, frame 0
  EXPECT_NE(run.output.find("c18-000000.png"), std::string::npos) << run.output;
}

// ---- glTF node graphs ----

std::string gltf_with_nodes(const std::string& nodes, const std::string& roots) {
  // One triangle (positions only), drawn by every node that has "mesh": 0.
  return R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,)"
         R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],"bufferViews":[{"buffer":0,"byteLength":36}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[)" +
         nodes + R"(],"scenes":[{"nodes":[)" + roots + R"(]}],"scene":0})";
}

std::string chain(std::size_t n) {
  std::string nodes;
  for (std::size_t i = 0; i < n; ++i)
    nodes += (i ? "," : "") + (i + 1 < n ? R"({"children":[)" + std::to_string(i + 1) + "]}" : std::string(R"({"mesh":0})"));
  return nodes;
}

std::string doubling(std::size_t n) {  // node i lists node i+1 twice: 2^(n-1) paths to the last
  std::string nodes;
  for (std::size_t i = 0; i < n; ++i)
    nodes += (i ? "," : "") + (i + 1 < n ? R"({"mesh":0,"children":[)" + std::to_string(i + 1) + "," +
                                               std::to_string(i + 1) + "]}"
                                         : std::string(R"({"mesh":0})"));
  return nodes;
}

struct GltfCase {
  std::string name, nodes, roots, needle;
  std::vector<std::string> extra;
};
std::ostream& operator<<(std::ostream& os, const GltfCase& c) { return os << c.name; }

class HostileGltf : public ::testing::TestWithParam<GltfCase> {};

TEST_P(HostileGltf, RefusedBeforeAssimpExpandsIt) {
  const GltfCase& c = GetParam();
  const fs::path dir = scratch_dir();
  write_file(dir / "graph.gltf", gltf_with_nodes(c.nodes, c.roots));
  const RunResult run = run_linework_limited(small_render(dir / "graph.gltf", dir / "out.png", c.extra), memory_limited());
  expect_refused(run, c.needle, dir / "out.png");
  EXPECT_NE(run.output.find("graph.gltf"), std::string::npos) << run.output;
}

std::vector<GltfCase> gltf_cases() {
  return {
      {"chain_100000_deep", chain(100000), "0", "deeper than", {}},
      {"chain_300_deep", chain(300), "0", "deeper than", {}},
      {"26_nodes_each_listing_the_next_twice", doubling(26), "0", "instanced", {}},
      {"15_doublings_over_max_triangles", doubling(15), "0", "instanced triangles", {"--max-triangles", "1000"}},
      {"cycle", R"({"mesh":0,"children":[1]},{"children":[2]},{"children":[1]})", "0", "cycle", {}},
      {"self_parent", R"({"mesh":0,"children":[0]})", "0", "cycle", {}},
      {"child_out_of_range", R"({"mesh":0,"children":[7]})", "0", "does not exist", {}},
  };
}

INSTANTIATE_TEST_SUITE_P(Graphs, HostileGltf, ::testing::ValuesIn(gltf_cases()),
                         [](const ::testing::TestParamInfo<GltfCase>& p) { return p.param.name; });

TEST(HostileGltf, SharedNodesWithinTheLimitsAreDrawnOncePerPath) {
  // 4 doublings: 1 + 2 + 4 + 8 instances of the triangle: 15 triangles.
  const fs::path dir = scratch_dir();
  write_file(dir / "graph.gltf", gltf_with_nodes(doubling(4), "0"));
  const RunResult run = run_linework_limited(small_render(dir / "graph.gltf", dir / "out.png", {"--max-triangles", "15"}));
  EXPECT_EQ(run.exit_code, 0) << run.describe();
  const RunResult over = run_linework_limited(small_render(dir / "graph.gltf", dir / "out2.png", {"--max-triangles", "14"}));
  EXPECT_EQ(over.exit_code, 2) << over.describe();
  EXPECT_NE(over.output.find("15"), std::string::npos) << over.output;
}

// ---- references to files that never end ----

// A folder with a FIFO, a link to it and a link to /dev/zero, for the reference under test.
void plant_endless_files(const fs::path& dir) {
  ::mkfifo((dir / "fifo.bin").c_str(), 0600);
  fs::create_symlink(dir / "fifo.bin", dir / "fifo_link.bin");
  fs::create_symlink("/dev/zero", dir / "zero_link.bin");
}

const std::vector<std::string> kEndless = {"/dev/zero", "/dev/urandom", "fifo.bin", "fifo_link.bin", "zero_link.bin"};

std::string in_dir(const fs::path& dir, const std::string& name) { return name[0] == '/' ? name : (dir / name).string(); }

class EndlessReference : public ::testing::TestWithParam<std::string> {};

TEST_P(EndlessReference, TextureIsWarnedAboutAndTheMaterialColourDrawn) {
  const fs::path dir = scratch_dir();
  plant_endless_files(dir);
  write_file(dir / "box.mtl", "newmtl red\nKd 0.8 0.1 0.1\nmap_Kd " + in_dir(dir, GetParam()) + "\n");
  write_file(dir / "box.obj", "mtllib box.mtl\nusemtl red\n" + robust::obj_text(robust::unit_box()));
  write_file(dir / "plain.mtl", "newmtl red\nKd 0.8 0.1 0.1\n");
  write_file(dir / "plain.obj", "mtllib plain.mtl\nusemtl red\n" + robust::obj_text(robust::unit_box()));
  const RunResult run = run_linework_limited(small_render(dir / "box.obj", dir / "out.png"));
  ASSERT_EQ(run.exit_code, 0) << run.describe();
  EXPECT_NE(run.output.find("warning"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(fs::path(in_dir(dir, GetParam())).filename().string()), std::string::npos) << run.output;
  const RunResult plain = run_linework_limited(small_render(dir / "plain.obj", dir / "plain.png"));
  ASSERT_EQ(plain.exit_code, 0) << plain.describe();
  EXPECT_EQ(lw::testing::compare_png_files(dir / "out.png", dir / "plain.png"), "");
}

TEST_P(EndlessReference, MaterialLibraryIsWarnedAbout) {
  const fs::path dir = scratch_dir();
  plant_endless_files(dir);
  write_file(dir / "box.obj", "mtllib " + in_dir(dir, GetParam()) + "\n" + robust::obj_text(robust::unit_box()));
  const RunResult run = run_linework_limited(small_render(dir / "box.obj", dir / "out.png"));
  ASSERT_EQ(run.exit_code, 0) << run.describe();
  EXPECT_NE(run.output.find("not a regular file"), std::string::npos) << run.output;
}

TEST_P(EndlessReference, GltfBufferIsRefused) {
  const fs::path dir = scratch_dir();
  plant_endless_files(dir);
  std::string gltf = gltf_with_nodes(R"({"mesh":0})", "0");
  const std::string data = R"(data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA)";
  gltf.replace(gltf.find(data), data.size(), in_dir(dir, GetParam()));
  write_file(dir / "buffer.gltf", gltf);
  const RunResult run = run_linework_limited(small_render(dir / "buffer.gltf", dir / "out.png"));
  expect_refused(run, "not a regular file", dir / "out.png");
}

TEST_P(EndlessReference, MontageInputAndTextureOptionAreRefused) {
  const fs::path dir = scratch_dir();
  plant_endless_files(dir);
  write_file(dir / "box.obj", robust::obj_text(robust::unit_box()));
  const std::string endless = in_dir(dir, GetParam());
  expect_refused(run_linework_limited({"montage", endless, "-o", (dir / "sheet.png").string()}), "not a regular file",
                 dir / "sheet.png");
  expect_refused(run_linework_limited(small_render(dir / "box.obj", dir / "out.png", {"--texture", endless})),
                 "not a regular file", dir / "out.png");
}

INSTANTIATE_TEST_SUITE_P(Files, EndlessReference, ::testing::ValuesIn(kEndless),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string name = fs::path(p.param).filename().string();
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

TEST(MissingTexture, WarnsNamingTheFileAndDrawsTheMaterialColour) {
  const fs::path dir = scratch_dir();
  write_file(dir / "box.mtl", "newmtl red\nKd 0.8 0.1 0.1\nmap_Kd gone.png\n");
  write_file(dir / "box.obj", "mtllib box.mtl\nusemtl red\n" + robust::obj_text(robust::unit_box()));
  write_file(dir / "plain.mtl", "newmtl red\nKd 0.8 0.1 0.1\n");
  write_file(dir / "plain.obj", "mtllib plain.mtl\nusemtl red\n" + robust::obj_text(robust::unit_box()));
  const RunResult run = run_linework_limited(small_render(dir / "box.obj", dir / "out.png"));
  ASSERT_EQ(run.exit_code, 0) << run.describe();
  EXPECT_NE(run.output.find("gone.png: file not found"), std::string::npos) << run.output;
  const RunResult plain = run_linework_limited(small_render(dir / "plain.obj", dir / "plain.png"));
  ASSERT_EQ(plain.exit_code, 0) << plain.describe();
  EXPECT_EQ(lw::testing::compare_png_files(dir / "out.png", dir / "plain.png"), "");
}

}  // namespace
}  // namespace lw
