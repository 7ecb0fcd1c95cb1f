// Determinism: the same input gives byte-identical SVG and PNG, run after run and with 1 or 2
// threads (--threads). The scene has every kind of line work that involves parallel
// reductions: contours and creases, an intersection curve (two objects through each other),
// hidden lines with QI levels, and toon shading with supersampling.
#include <gtest/gtest.h>

#include "geometry/export.h"
#include "geometry/primitives.h"
#include "test_bad_input_run.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::read_file;
using lw::testing::run_linework_limited;
using lw::testing::RunResult;
using lw::testing::scratch_dir;

fs::path write_scene(const fs::path& dir) {
  Mesh scene = make_torus(1.0, 0.35, 48, 24);
  append_mesh(scene, make_box({-0.4, -0.8, 0.6}, {0.4, 0.8, 1.4}));  // pierces the torus tube
  append_mesh(scene, make_icosphere({0.0, 0.0, 0.0}, 0.5, 3));
  const fs::path path = dir / "scene.obj";
  write_obj(path, scene);
  return path;
}

struct Outputs {
  std::string png, svg;
};

Outputs render(const fs::path& mesh, const fs::path& dir, const std::string& tag, const std::vector<std::string>& extra) {
  const fs::path png = dir / (tag + ".png"), svg = dir / (tag + ".svg");
  std::vector<std::string> args{"render", mesh.string(), "-o", png.string(), "-o", svg.string(), "--size", "240x180",
                                "--samples", "4", "--hidden", "--azimuth", "30", "--elevation", "25", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult run = run_linework_limited(args);
  EXPECT_EQ(run.exit_code, 0) << run.describe();
  return {read_file(png), read_file(svg)};
}

TEST(Determinism, SameBytesRunAfterRunAndForAnyThreadCount) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_scene(dir);
  const Outputs first = render(mesh, dir, "default-a", {});
  ASSERT_GT(first.png.size(), 1000u);
  ASSERT_NE(first.svg.find("intersection"), std::string::npos) << "the scene should have an intersection line";
  ASSERT_NE(first.svg.find("hidden"), std::string::npos) << "the scene should have hidden lines";
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
      {"default-b", {}}, {"threads-1", {"--threads", "1"}}, {"threads-2", {"--threads", "2"}}, {"threads-1-again", {"--threads", "1"}}};
  for (const auto& [tag, extra] : runs) {
    const Outputs again = render(mesh, dir, tag, extra);
    EXPECT_TRUE(again.png == first.png) << tag << ".png differs from default-a.png";
    // The drawing; the metadata names the command, which differs.
    EXPECT_TRUE(lw::testing::svg_drawing(again.svg) == lw::testing::svg_drawing(first.svg))
        << tag << ".svg differs from default-a.svg";
  }
}

TEST(Determinism, ThreadsOptionIsChecked) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_scene(dir);
  const RunResult run = run_linework_limited({"render", mesh.string(), "-o", (dir / "x.png").string(), "--threads", "0"});
  EXPECT_EQ(run.exit_code, 2) << run.describe();
  EXPECT_NE(run.output.find("--threads"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

}  // namespace
}  // namespace lw
