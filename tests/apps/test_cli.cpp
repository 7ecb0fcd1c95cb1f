// The `linework` command as a user meets it: help, defaults, outputs, and clear errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include <cstdlib>

#include "geometry/export.h"
#include "geometry/primitives.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::run_linework;
using lw::testing::scratch_dir;
using lw::testing::write_file;

fs::path write_box(const fs::path& dir) {
  const fs::path path = dir / "box.obj";
  write_obj(path, make_box({-1, -1, -1}, {1, 1, 1}));
  return path;
}

bool folder_has_only(const fs::path& dir, std::vector<std::string> names) {
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(dir)) found.push_back(entry.path().filename().string());
  std::sort(found.begin(), found.end());
  std::sort(names.begin(), names.end());
  return found == names;
}

TEST(Cli, HelpAnswersForEverySubcommand) {
  const auto top = run_linework({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  for (const char* sub : {"render", "generate", "montage"}) EXPECT_NE(top.output.find(sub), std::string::npos) << sub;
  const auto render = run_linework({"render", "--help"});
  EXPECT_EQ(render.exit_code, 0);
  for (const char* option : {"--size", "--style", "--view", "--eye", "--lines", "--hidden", "--page", "--dpi", "--plotter"})
    EXPECT_NE(render.output.find(option), std::string::npos) << option;
}

// Misspelt commands, options and values are answered with the nearest name, exit 2, and no
// output; CLI11 alone took `--stlye gooch` for an unknown flag and "gooch" for a missing mesh.
TEST(Cli, MisspeltNamesGetTheNearestOne) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_box(dir);
  const fs::path out = dir / "out.png";
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const std::vector<Case> cases{
      {{"rendr", mesh.string()}, "did you mean 'render'?"},
      {{"render", mesh.string(), "-o", out.string(), "--stlye", "gooch"}, "unknown option --stlye for 'render'; did you mean '--style'?"},
      {{"render", mesh.string(), "-o", out.string(), "--smaples=4"}, "did you mean '--samples'?"},
      {{"render", mesh.string(), "-o", out.string(), "--style", "gooc"}, "toon, gooch, hatch, pixel, flat, diffuse or none); did you mean 'gooch'?"},
      {{"render", mesh.string(), "-o", out.string(), "--lines", "contour,bordr"}, "did you mean 'border'?"},
      {{"render", mesh.string(), "-o", out.string(), "--view", "fornt"}, "did you mean 'front'?"},
      {{"generate", "torsu", "-o", (dir / "t.obj").string()}, "did you mean 'torus'?"},
      {{"render", mesh.string(), "-o", out.string(), "--watercolour"}, "unknown option --watercolour for 'render' (see"},
  };
  for (const Case& c : cases) {
    const auto run = run_linework(c.args);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << run.output;
    EXPECT_FALSE(fs::exists(out));
  }
  // A known option written with "=" is still known.
  const auto ok = run_linework({"render", mesh.string(), "-o", out.string(), "--size=64x48", "--samples", "1", "--quiet"});
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

TEST(Cli, RenderWritesAnImageOfTheRequestedSizeAndDpi) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_box(dir);
  const fs::path out = dir / "box.png";
  const auto result = run_linework({"render", mesh.string(), "-o", out.string(), "--size", "320x200", "--dpi", "200",
                                    "--samples", "1", "--quiet"});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const lw::testing::Rgba8 image = lw::testing::read_rgba8(out);
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image.width, 320);
  EXPECT_EQ(image.height, 200);
  EXPECT_NEAR(image.dpi, 200.0, 0.01);  // pHYs stores pixels per metre: 7874 -> 199.9996
  // The box is drawn: the centre pixel is not the white background.
  const unsigned char* centre = image.at(160, 100);
  EXPECT_LT(int(centre[0]) + centre[1] + centre[2], 3 * 250);
  EXPECT_TRUE(folder_has_only(dir, {"box.obj", "box.png"}));
}

TEST(Cli, WidthAloneKeepsTheDefaultAspect) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_box(dir);
  const fs::path out = dir / "w.png";
  ASSERT_EQ(run_linework({"render", mesh.string(), "-o", out.string(), "--width", "400", "--samples", "1"}).exit_code, 0);
  const lw::testing::Rgba8 image = lw::testing::read_rgba8(out);
  EXPECT_EQ(image.width, 400);
  EXPECT_EQ(image.height, 300);
}

struct BadInput {
  const char* name;
  const char* file;      // written into the scratch folder, or "" for none
  const char* contents;
  const char* expected;  // part of the message
};

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, OneLineMessageExitTwoAndNoOutputFile) {
  const BadInput& bad = GetParam();
  const fs::path dir = scratch_dir();
  const fs::path mesh = dir / bad.file;
  if (*bad.contents) write_file(mesh, bad.contents);
  const fs::path out = dir / "out.png";
  const auto result = run_linework({"render", mesh.string(), "-o", out.string(), "--size", "64x64", "--quiet"});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(bad.expected), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

INSTANTIATE_TEST_SUITE_P(
    Errors, CliBadInput,
    ::testing::Values(BadInput{"missing", "nothere.obj", "", "nothere.obj"},
                      BadInput{"unknown_format", "mesh.xyz", "hello\n", "mesh.xyz"},
                      BadInput{"empty", "empty.obj", "# nothing here\n", "empty.obj"},
                      BadInput{"nan", "nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n", "nan.obj"},
                      BadInput{"index_out_of_range", "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "range.obj"}),
    [](const ::testing::TestParamInfo<BadInput>& param_info) { return std::string(param_info.param.name); });

TEST(Cli, UnwritableOutputFolderIsRefusedBeforeWork) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_box(dir);
  const auto result = run_linework({"render", mesh.string(), "-o", (dir / "no" / "such" / "out.png").string()});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find("does not exist"), std::string::npos) << result.output;
}

TEST(Cli, UnknownOutputFormatIsRefused) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_box(dir);
  const auto result = run_linework({"render", mesh.string(), "-o", (dir / "out.bmpx").string()});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find("unknown output format"), std::string::npos) << result.output;
}

TEST(Cli, BadOptionValuesNameTheOption) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_box(dir);
  const fs::path out = dir / "o.png";
  const auto size = run_linework({"render", mesh.string(), "-o", out.string(), "--size", "12by5"});
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_NE(size.output.find("--size"), std::string::npos) << size.output;
  const auto eye = run_linework({"render", mesh.string(), "-o", out.string(), "--eye", "1,2"});
  EXPECT_EQ(eye.exit_code, 2);
  EXPECT_NE(eye.output.find("--eye"), std::string::npos) << eye.output;
  const auto lines = run_linework({"render", mesh.string(), "-o", out.string(), "--lines", "contour,wiggles"});
  EXPECT_EQ(lines.exit_code, 2);
  EXPECT_NE(lines.output.find("wiggles"), std::string::npos) << lines.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, SeveralOutputsInOneRun) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_box(dir);
  const auto result = run_linework({"render", mesh.string(), "--size", "200x150", "--samples", "1", "-o",
                                    (dir / "a.png").string(), "-o", (dir / "a.svg").string(), "-o",
                                    (dir / "a.pdf").string(), "-o", (dir / "a.tif").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* name : {"a.png", "a.svg", "a.pdf", "a.tif"}) EXPECT_GT(fs::file_size(dir / name), 100u) << name;
  EXPECT_NE(lw::testing::read_file(dir / "a.svg").find("<path"), std::string::npos);
  EXPECT_EQ(lw::testing::read_file(dir / "a.pdf").rfind("%PDF", 0), 0u);
}

TEST(Cli, ExactCameraPutsTheTargetAtTheImageCentre) {
  // A small box at the target, seen from an exact eye: its pixels surround the image centre.
  const fs::path dir = scratch_dir();
  const fs::path mesh = dir / "small.obj";
  Mesh two = make_box({2.9, -0.1, -0.1}, {3.1, 0.1, 0.1});
  append_mesh(two, make_box({-3, -3, -3}, {-2.5, -2.5, -2.5}));
  write_obj(mesh, two);
  const fs::path out = dir / "c.png";
  ASSERT_EQ(run_linework({"render", mesh.string(), "-o", out.string(), "--size", "101x101", "--samples", "1",
                          "--eye", "3,0,5", "--target", "3,0,0", "--up", "0,1,0", "--fov", "10", "--style", "flat",
                          "--lines", "none"})
                .exit_code,
            0);
  const lw::testing::Rgba8 image = lw::testing::read_rgba8(out);
  ASSERT_EQ(image.width, 101);
  auto covered = [&](int x, int y) { return image.at(x, y)[0] < 250; };
  // Half-width of the box on screen: 0.1 / (5 * tan(5 deg)) * 50.5 px = 11.5 px.
  EXPECT_TRUE(covered(50, 50));
  EXPECT_TRUE(covered(50 + 10, 50));
  EXPECT_TRUE(covered(50 - 10, 50));
  EXPECT_FALSE(covered(50 + 14, 50));
  EXPECT_FALSE(covered(50, 50 - 14));
}


// The OpenImageIO plugin is loaded only for formats other than PNG: without it, PNG and SVG
// still work, and a TIFF is refused with a message that names the file and the plugin.
TEST(Cli, MissingImagePluginOnlyAffectsFormatsThatNeedIt) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_box(dir);
  ::setenv("LINEWORK_OIIO_PLUGIN", (dir / "no-such-plugin.so").c_str(), 1);
  const auto png = run_linework({"render", mesh.string(), "-o", (dir / "ok.png").string(), "-o",
                                 (dir / "ok.svg").string(), "--size", "64x48", "--quiet"});
  const auto tiff = run_linework({"render", mesh.string(), "-o", (dir / "page.tif").string(), "--size", "64x48",
                                  "--quiet"});
  ::unsetenv("LINEWORK_OIIO_PLUGIN");
  EXPECT_EQ(png.exit_code, 0) << png.output;
  EXPECT_EQ(tiff.exit_code, 2) << tiff.output;
  EXPECT_NE(tiff.output.find("page.tif"), std::string::npos) << tiff.output;
  EXPECT_NE(tiff.output.find("no-such-plugin.so"), std::string::npos) << tiff.output;
  EXPECT_TRUE(folder_has_only(dir, {"box.obj", "ok.png", "ok.svg"}));
}


// Large inputs and large images run with the huge-page heap (apps/huge_pages.h), small runs do
// not pay for the second exec. A box padded with comments past 8 MiB is a large input.
TEST(Cli, LargeInputsRunWithHugePages) {
  const fs::path dir = scratch_dir();
  const fs::path small = write_box(dir);
  std::string padded = lw::testing::read_file(small);
  const std::string comment = "# " + std::string(1000, 'x') + "\n";
  while (padded.size() < (9u << 20)) padded += comment;
  lw::testing::write_file(dir / "padded.obj", padded);
  const std::vector<std::string> common = {"--style", "none", "--size", "64x48", "--quiet", "--timings"};
  auto run = [&](const fs::path& mesh, const std::string& out) {
    std::vector<std::string> args = {"render", mesh.string(), "-o", (dir / out).string()};
    args.insert(args.end(), common.begin(), common.end());
    return run_linework(args);
  };
  const auto large = run(dir / "padded.obj", "large.svg");
  const auto plain = run(small, "small.svg");
  EXPECT_EQ(large.exit_code, 0) << large.output;
  EXPECT_NE(large.output.find("huge pages   on"), std::string::npos) << large.output;
  EXPECT_NE(plain.output.find("huge pages   off"), std::string::npos) << plain.output;
  // A large image (4 M pixels or more) is a large run too, whatever the mesh.
  const auto big_image = run_linework({"render", small.string(), "-o", (dir / "big.svg").string(), "--style", "none",
                                       "--size", "2048x2048", "--quiet", "--timings"});
  EXPECT_EQ(big_image.exit_code, 0) << big_image.output;
  EXPECT_NE(big_image.output.find("huge pages   on"), std::string::npos) << big_image.output;
  // And a large run keeps freed memory for reuse (the heap's thresholds), a small one does not.
  const fs::path timings = dir / "timings.json";
  for (const auto& [mesh, keeps] : {std::pair{dir / "padded.obj", true}, std::pair{small, false}}) {
    const auto r = run_linework({"render", mesh.string(), "-o", (dir / "t.svg").string(), "--style", "none", "--size",
                                 "64x48", "--quiet", "--timings-json", timings.string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(nlohmann::json::parse(lw::testing::read_file(timings))["heap_keeps_freed_memory"].get<bool>(), keeps)
        << mesh;
  }
  // The drawings are the same: the padding is only comments.
  EXPECT_EQ(lw::testing::svg_drawing(lw::testing::read_file(dir / "large.svg")),
            lw::testing::svg_drawing(lw::testing::read_file(dir / "small.svg")));
}

// `linework bench` on a small blob: both formats, every stage from the render processes' own
// --timings-json, the triangle count, the samples it was asked for, and stages that fit inside
// the whole command's time.
TEST(Cli, BenchReportsEveryStageOfTheWholeCommand) {
  const fs::path dir = scratch_dir();
  const fs::path json_path = dir / "bench.json";
  const auto run = run_linework({"bench", "--sizes", "2000", "--runs", "2", "--size", "64x64", "--samples", "2",
                                 "--work-dir", (dir / "meshes").string(), "--json", json_path.string(),
                                 "--pixel-sweep", "32", "96"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json results = nlohmann::json::parse(lw::testing::read_file(json_path));
  ASSERT_EQ(results.size(), 6u);  // OBJ, PLY, the curvature and line set cases, then the two sweep sizes
  for (const nlohmann::json& r : results) {
    if (r.contains("kind") && r["kind"] == "line_sets") {
      EXPECT_GT(r["lines_cpu_seconds"]["median"].get<double>(), 0.0) << r.dump();
      EXPECT_GT(r["lines_with_object_set_cpu_seconds"]["median"].get<double>(), 0.0) << r.dump();
      continue;
    }
    if (r.contains("kind") && r["kind"] == "curvature") {
      // Curvature is its own stage (milliseconds here: --timings may print 0.000).
      EXPECT_GE(r["curvature_seconds"]["median"].get<double>(), 0.0) << r.dump();
      EXPECT_LE(r["curvature_seconds"]["min"].get<double>(), r["curvature_seconds"]["max"].get<double>());
      EXPECT_TRUE(r.contains("lines_seconds") && r.contains("lines_with_suggestive_seconds")) << r.dump();
      EXPECT_GT(r["lines_with_suggestive_cpu_seconds"]["median"].get<double>(), 0.0) << r.dump();
      EXPECT_GT(r["lines_with_apparent_ridges_cpu_seconds"]["median"].get<double>(), 0.0) << r.dump();
      EXPECT_GE(r["curvature_cpu_seconds"]["median"].get<double>(), 0.0) << r.dump();
      continue;
    }
    if (r.contains("kind")) {
      EXPECT_EQ(r["kind"], "pixel_sweep");
      EXPECT_GT(r["toon_png_seconds"]["median"].get<double>(), 0.0);
      continue;
    }
    EXPECT_GT(r["triangles"].get<double>(), 1900.0) << r.dump();
    EXPECT_EQ(r["samples_per_pixel"].get<int>(), 2) << r.dump();  // what the bench was told, not 4
    double stages = 0;
    for (const char* stage : {"import", "topology+bvh", "lines", "shade", "write"}) {
      ASSERT_TRUE(r["stages_seconds"].contains(stage)) << stage << " " << r.dump();
      stages += r["stages_seconds"][stage]["median"].get<double>();
    }
    EXPECT_LE(stages, r["toon_png_seconds"]["max"].get<double>() + 1e-3) << r.dump();
    EXPECT_GT(r["visibility_rays_per_second"].get<double>(), 0.0) << r.dump();
    EXPECT_GT(r["primary_rays_per_second"].get<double>(), 0.0) << r.dump();
    EXPECT_LE(r["lines_svg_seconds"]["min"].get<double>(), r["lines_svg_seconds"]["median"].get<double>());
    EXPECT_GT(r["lines_stage_auto_cpu_seconds"]["median"].get<double>(), 0.0) << r.dump();
    EXPECT_GT(r["lines_stage_mesh_cpu_seconds"]["median"].get<double>(), 0.0) << r.dump();
  }
}

// --timings reports the intersection search when intersection lines are drawn: two boxes
// passing through each other cross along 8 segments of their faces (each a pair of faces).
TEST(Cli, TimingsReportTheIntersectionSearch) {
  const fs::path dir = scratch_dir();
  Mesh boxes = make_box({-1, -1, -1}, {1, 1, 1});
  append_mesh(boxes, make_box({0.3, 0.2, 0.1}, {2.3, 2.2, 2.1}));
  write_obj(dir / "boxes.obj", boxes);
  const fs::path json_path = dir / "timings.json";
  const auto run = [&](const std::string& lines) {
    return run_linework({"render", (dir / "boxes.obj").string(), "-o", (dir / "boxes.svg").string(), "--style", "none",
                         "--size", "200x150", "--quiet", "--timings", "--timings-json", json_path.string(), "--lines",
                         lines});
  };
  const auto drawn = run("contour,intersection");
  ASSERT_EQ(drawn.exit_code, 0) << drawn.output;
  const nlohmann::json timings = nlohmann::json::parse(lw::testing::read_file(json_path));
  ASSERT_TRUE(timings.contains("intersections")) << timings.dump();
  const nlohmann::json& x = timings["intersections"];
  EXPECT_GE(x["crossing_pairs"].get<long>(), 6) << x.dump();  // at least one face pair per crossing segment
  EXPECT_EQ(x["work_budget"].get<long>(), 4194304) << x.dump();  // the budget's floor
  EXPECT_FALSE(x["budget_exhausted"].get<bool>()) << x.dump();
  // The line for people says the same.
  const std::size_t at = drawn.output.find("intersect    ");
  ASSERT_NE(at, std::string::npos) << drawn.output;
  EXPECT_EQ(std::strtol(drawn.output.c_str() + at + 13, nullptr, 10), x["crossing_pairs"].get<long>()) << drawn.output;
  EXPECT_NE(drawn.output.find(" of 4194304 units ("), std::string::npos) << drawn.output;
  EXPECT_EQ(drawn.output.find("exhausted"), std::string::npos) << drawn.output;
  const auto without = run("contour");
  ASSERT_EQ(without.exit_code, 0) << without.output;
  EXPECT_EQ(without.output.find("intersect    "), std::string::npos) << without.output;
  EXPECT_FALSE(nlohmann::json::parse(lw::testing::read_file(json_path)).contains("intersections"));
}

// --timings and --timings-json report the primary rays really cast, not width x height x
// samples: in a view with nothing in it (the camera looks away from the box), 32 x 24 pixels
// at 4 samples, one tile, every pixel's first sample is a ray and only the 108 pixels on the
// image's edge (which lack neighbours, so are never taken for open background) trace their
// 3 other samples: 768 + 324 = 1092 rays of 3072 samples.
TEST(Cli, TimingsReportTheRaysReallyCast) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_box(dir), json_path = dir / "timings.json";
  const auto run = run_linework({"render", mesh.string(), "-o", (dir / "empty.png").string(), "--eye", "0,0,5",
                                 "--target", "0,0,10", "--size", "32x24", "--samples", "4", "--lines", "none",
                                 "--quiet", "--timings", "--timings-json", json_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json timings = nlohmann::json::parse(lw::testing::read_file(json_path));
  EXPECT_EQ(timings["rays"]["primary"].get<long>(), 1092) << timings.dump();
  EXPECT_EQ(timings["rays"]["reused_hits"].get<long>(), 0) << timings.dump();
  EXPECT_EQ(timings["rays"]["samples"].get<long>(), 3072) << timings.dump();
  EXPECT_EQ(timings["samples_per_pixel"].get<int>(), 4) << timings.dump();
  EXPECT_NE(run.output.find(" 1092 primary "), std::string::npos) << run.output;
  double stages = 0;
  for (const nlohmann::json& stage : timings["stages"]) stages += stage["seconds"].get<double>();
  EXPECT_NEAR(stages, timings["total_seconds"].get<double>(), 1e-9) << timings.dump();
  // Each stage's CPU time too (all threads: it may exceed the wall time, never go negative);
  // shading 3072 samples takes some.
  for (const nlohmann::json& stage : timings["stages"]) {
    const double cpu = stage.at("cpu_seconds").get<double>();
    EXPECT_TRUE(std::isfinite(cpu) && cpu >= 0.0) << timings.dump();
    if (stage["name"] == "shade") {
      EXPECT_GT(cpu, 0.0) << timings.dump();
    }
  }
  EXPECT_NE(run.output.find("(cpu "), std::string::npos) << run.output;

  // A folder that does not exist is refused before the work, naming the file.
  const auto bad = run_linework({"render", mesh.string(), "-o", (dir / "bad.png").string(), "--quiet",
                                 "--timings-json", (dir / "no-such-folder" / "t.json").string()});
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("t.json: --timings-json"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

// On a terminal a long render says how far it is: the banded path (print sizes) reports the
// share of rows shaded after each band, rising to 100%. `script` (util-linux) gives the run a
// pseudo-terminal for stderr.
TEST(Cli, ProgressOnATerminalCountsTheBandsUpTo100) {
  if (!fs::exists("/usr/bin/script")) GTEST_SKIP() << "script (util-linux) not installed";
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_box(dir);
  const fs::path log = dir / "terminal.txt";
  const std::string command = "/usr/bin/script -qec \"'" + lw::testing::linework_binary().string() + "' render '" +
                              mesh.string() + "' --style toon --size 400x300 --band-rows 50 -o '" +
                              (dir / "p.png").string() + "'\" '" + log.string() + "' > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string text = lw::testing::read_file(log);
  std::vector<int> shown;
  for (std::size_t at = text.find("shade+write "); at != std::string::npos; at = text.find("shade+write ", at + 1)) {
    const std::size_t percent = text.find('%', at);
    if (percent == std::string::npos || percent - at > 16) continue;
    shown.push_back(std::atoi(text.substr(at + 12, percent - at - 12).c_str()));
  }
  ASSERT_EQ(shown.size(), 6u) << text;  // 300 rows in bands of 50
  EXPECT_TRUE(std::is_sorted(shown.begin(), shown.end())) << text;
  EXPECT_EQ(shown.front(), 17) << text;
  EXPECT_EQ(shown.back(), 100) << text;
}

}  // namespace
}  // namespace lw
