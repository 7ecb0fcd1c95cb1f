// Issue 17 through the command: pixel art with lines on its block grid and a palette, the
// Gooch and light options (and their scene keys, which the command line beats), and pages that
// turn to the drawing.
#include <gtest/gtest.h>

#include <array>
#include <set>

#include "apps/scene.h"
#include "geometry/error.h"
#include "geometry/export.h"
#include "geometry/primitives.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::read_rgba8;
using lw::testing::run_linework;
using lw::testing::scratch_dir;

fs::path torus_and_sphere(const fs::path& dir) {
  const fs::path mesh = dir / "scene.obj";
  Mesh scene = make_torus(1.0, 0.35, 48, 24);
  append_mesh(scene, make_uv_sphere({2.2, 0.3, 0}, 0.7, 24, 48));
  write_obj(mesh, scene);
  return mesh;
}

TEST(PixelArtCli, EverySixPixelBlockIsUniformWithEightColoursPlusPaper) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = torus_and_sphere(dir);
  const fs::path out = dir / "pixel.png";
  const auto result = run_linework({"render", mesh.string(), "--style", "pixel", "--pixel-size", "6", "--palette", "8",
                                    "--size", "312x240", "--samples", "2", "-q", "-o", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const lw::testing::Rgba8 image = read_rgba8(out);
  ASSERT_TRUE(image.ok());
  std::set<std::array<int, 3>> colours;
  int ink = 0, drawn = 0;
  for (int by = 0; by < image.height / 6; ++by)
    for (int bx = 0; bx < image.width / 6; ++bx) {
      const unsigned char* c = image.at(bx * 6, by * 6);
      for (int y = by * 6; y < by * 6 + 6; ++y)
        for (int x = bx * 6; x < bx * 6 + 6; ++x)
          for (int k = 0; k < 4; ++k) ASSERT_EQ(image.at(x, y)[k], c[k]) << "block " << bx << "," << by << " pixel " << x << "," << y;
      if (c[0] == 255 && c[1] == 255 && c[2] == 255) continue;  // paper
      colours.insert({c[0], c[1], c[2]});
      ++drawn;
      ink += c[0] == 0 && c[1] == 0 && c[2] == 0 ? 1 : 0;
    }
  EXPECT_LE(colours.size(), 8u);
  EXPECT_GE(colours.size(), 4u);
  // The outline is black blocks (the palette kept the lines' colour), not the nearest shade.
  EXPECT_GT(ink, 60);
  EXPECT_LT(ink, drawn / 2);
}

TEST(PixelArtCli, PaletteFileColoursTheBlocksAndABadOneStopsBeforeAnyOutput) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = torus_and_sphere(dir);
  lw::testing::write_file(dir / "four.hex", "; four colours\n1a1c2c\n5d275d\nb13e53\nef7d57\n");
  const fs::path out = dir / "pixel.png";
  auto result = run_linework({"render", mesh.string(), "--style", "pixel", "--palette", (dir / "four.hex").string(),
                              "--size", "160x120", "--samples", "1", "-q", "-o", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const lw::testing::Rgba8 image = read_rgba8(out);
  ASSERT_TRUE(image.ok());
  const std::set<std::array<int, 3>> allowed{{0x1a, 0x1c, 0x2c}, {0x5d, 0x27, 0x5d}, {0xb1, 0x3e, 0x53}, {0xef, 0x7d, 0x57},
                                             {255, 255, 255}};
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const unsigned char* c = image.at(x, y);
      ASSERT_TRUE(allowed.count({c[0], c[1], c[2]})) << x << "," << y << ": " << int(c[0]) << " " << int(c[1]) << " " << int(c[2]);
    }
  lw::testing::write_file(dir / "bad.gpl", "GIMP Palette\n255 0 0\n12 300 0\n");
  const fs::path bad_out = dir / "bad.png";
  result = run_linework({"render", mesh.string(), "--style", "pixel", "--palette", (dir / "bad.gpl").string(), "-q",
                         "-o", bad_out.string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("bad.gpl:3:"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(bad_out));
  result = run_linework({"render", mesh.string(), "--palette", "0", "-q", "-o", bad_out.string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--palette 0"), std::string::npos) << result.output;
}

TEST(StyleOptions, GoochAndLightOptionsReachTheSettings) {
  const RenderSettings s = parse_render_options({"--gooch-cool", "0.3", "--gooch-warm", "0.5,0.2,0", "--gooch-alpha",
                                                 "0.1", "--gooch-beta", "0.4", "--light", "1,2,2", "--ambient", "0.35",
                                                 "--pixel-size", "5", "--palette", "12"});
  EXPECT_EQ(s.shade.gooch.cool, glm::vec3(0.0f, 0.0f, 0.3f));
  EXPECT_EQ(s.shade.gooch.warm, glm::vec3(0.5f, 0.2f, 0.0f));
  EXPECT_FLOAT_EQ(s.shade.gooch.alpha, 0.1f);
  EXPECT_FLOAT_EQ(s.shade.gooch.beta, 0.4f);
  EXPECT_EQ(s.shade.light_dir, glm::vec3(1, 2, 2));
  EXPECT_FLOAT_EQ(s.shade.ambient, 0.35f);
  EXPECT_EQ(s.shade.pixelate.block_px, 5);
  EXPECT_EQ(s.shade.pixelate.palette_colors, 12);
  const RenderSettings warm = parse_render_options({"--gooch-warm", "0.5"});
  EXPECT_EQ(warm.shade.gooch.warm, glm::vec3(0.5f, 0.5f, 0.0f));
  const auto refused = [](const std::vector<std::string>& arguments) {
    try {
      parse_render_options(arguments);
    } catch (const InputError&) {
      return true;
    }
    return false;
  };
  EXPECT_TRUE(refused({"--gooch-cool", "blue"}));
  EXPECT_TRUE(refused({"--light", "0,0,0"}));
  EXPECT_TRUE(refused({"--ambient", "1.5"}));
}

TEST(StyleOptions, SceneLightAndGoochKeysAreBeatenByTheCommandLine) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = torus_and_sphere(dir);
  const std::string text = "{\"meshes\": [\"scene.obj\"], \"light\": {\"direction\": [0, 1, 0], \"ambient\": 0.4},"
                           " \"gooch-beta\": 0.3, \"outputs\": [{\"file\": \"a.png\"}]}";
  const Scene scene = parse_scene(text, dir / "scene.json");
  std::vector<RenderJob> jobs = plan_batch(scene, {});
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].settings.shade.light_dir, glm::vec3(0, 1, 0));
  EXPECT_FLOAT_EQ(jobs[0].settings.shade.ambient, 0.4f);
  EXPECT_FLOAT_EQ(jobs[0].settings.shade.gooch.beta, 0.3f);
  BatchOptions command_line;
  command_line.command_line = {{"light", {"1,0,0"}, ""}, {"ambient", {"0.1"}, ""}};
  jobs = plan_batch(scene, command_line);
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].settings.shade.light_dir, glm::vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(jobs[0].settings.shade.ambient, 0.1f);
  // "light": [x, y, z] is the option itself.
  const Scene plain = parse_scene("{\"meshes\": [\"scene.obj\"], \"light\": [0, 0, 1], \"outputs\": [{\"file\": \"b.png\"}]}",
                                  dir / "scene.json");
  EXPECT_EQ(plan_batch(plain, {}).at(0).settings.shade.light_dir, glm::vec3(0, 0, 1));
}

TEST(PageOrientation, NamedPageTurnsToTheDrawingUnlessAnOrientationIsGiven) {
  const fs::path dir = scratch_dir();
  const fs::path wide = dir / "wide.obj", tall = dir / "tall.obj";
  write_obj(wide, make_box({-3, -0.5, -0.5}, {3, 0.5, 0.5}));
  write_obj(tall, make_box({-0.5, -3, -0.5}, {0.5, 3, 0.5}));
  const auto size_of = [&](const fs::path& mesh, std::vector<std::string> extra) {
    const fs::path out = dir / (mesh.stem().string() + std::to_string(extra.size()) + ".png");
    std::vector<std::string> args{"render", mesh.string(), "--page", "A6", "--dpi", "40", "--view", "front",
                                  "--style", "none", "-q", "-o", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto result = run_linework(args);
    EXPECT_EQ(result.exit_code, 0) << result.output;
    const lw::testing::Rgba8 image = read_rgba8(out);
    return std::array<int, 2>{image.width, image.height};
  };
  const auto w = size_of(wide, {});
  EXPECT_GT(w[0], w[1]) << "a wide drawing turns the page to landscape";
  const auto t = size_of(tall, {});
  EXPECT_LT(t[0], t[1]) << "a tall drawing keeps it portrait";
  const auto p = size_of(wide, {"--orientation", "portrait"});
  EXPECT_LT(p[0], p[1]) << "--orientation is obeyed";
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

TEST(PlotterCli, SaysWhatThePlotterSvgLeavesOut) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = torus_and_sphere(dir);
  auto result = run_linework({"render", mesh.string(), "--plotter", "--taper", "8", "--curves", "0.5", "--svg-shading",
                              "--size", "200x150", "-o", (dir / "plot.svg").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* option : {"--taper", "--curves", "--svg-shading"})
    EXPECT_NE(result.output.find(std::string("leaves out ") + option), std::string::npos) << option << "\n" << result.output;
  result = run_linework({"render", mesh.string(), "--plotter", "--size", "200x150", "-o", (dir / "plain.svg").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(result.output.find("leaves out"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(PlotterCli, HiddenLinesAsWholeDashedPaths) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = torus_and_sphere(dir);
  const auto plot = [&](const std::string& dashes) {
    const fs::path out = dir / (dashes + ".svg");
    const auto result = run_linework({"render", mesh.string(), "--hidden", "--plotter", "--plotter-dashes", dashes,
                                      "--size", "400x300", "-q", "-o", out.string()});
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return lw::testing::read_file(out);
  };
  const std::string paths = plot("paths"), pattern = plot("pattern");
  EXPECT_EQ(count_of(paths, "stroke-dasharray"), 0u);
  EXPECT_GE(count_of(pattern, "stroke-dasharray"), 1u);
  EXPECT_NE(pattern.find("dashed"), std::string::npos) << "the dashed lines' layer is named";
  // Every dash its own path against one path per hidden line: the pattern file has far fewer.
  EXPECT_LT(count_of(pattern, "<path"), count_of(paths, "<path") * 3 / 4)
      << count_of(pattern, "<path") << " vs " << count_of(paths, "<path");
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

TEST(StyleOptions, ScenePaletteFileIsFoundBesideTheScene) {
  const fs::path dir = scratch_dir();
  torus_and_sphere(dir);
  lw::testing::write_file(dir / "two.hex", "000000\nffffff\n");
  const Scene scene = parse_scene("{\"meshes\": [\"scene.obj\"], \"palette\": \"two.hex\", \"outputs\": [{\"file\": \"a.png\"}]}",
                                  dir / "scene.json");
  const std::vector<RenderJob> jobs = plan_batch(scene, {});
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].settings.shade.pixelate.palette.size(), 2u);
  const Scene counted = parse_scene("{\"meshes\": [\"scene.obj\"], \"palette\": 6, \"outputs\": [{\"file\": \"b.png\"}]}",
                                    dir / "scene.json");
  EXPECT_EQ(plan_batch(counted, {}).at(0).settings.shade.pixelate.palette_colors, 6);
}

}  // namespace
}  // namespace lw

namespace lw {
namespace {

TEST(TaperCli, SvgHoldsOneOutlineLoopPerStroke) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = torus_and_sphere(dir);
  const fs::path out = dir / "taper.svg";
  const auto result = run_linework({"render", mesh.string(), "--style", "none", "--taper", "12", "--depth-width", "0.5",
                                    "--size", "400x300", "-q", "-o", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string svg = lw::testing::read_file(out);
  std::size_t outlines = 0;
  for (std::size_t at = svg.find("<path fill="); at != std::string::npos; at = svg.find("<path fill=", at + 1)) {
    const std::size_t d = svg.find(" d=\"", at), end = svg.find('"', d + 4);
    const std::string path = svg.substr(d + 4, end - d - 4);
    const std::size_t loops = count_of(path, "M");
    EXPECT_GE(loops, 1u);
    EXPECT_LE(loops, 2u) << "one loop per open stroke, two for a closed one";
    EXPECT_EQ(count_of(path, "A"), 0u) << "no disc per point";
    ++outlines;
  }
  EXPECT_GE(outlines, 3u);  // the torus and sphere outlines at least
}

}  // namespace
}  // namespace lw
