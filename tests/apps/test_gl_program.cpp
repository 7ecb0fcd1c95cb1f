// The OpenGL commands live in linework-gl: `linework` hands them over, and without linework-gl
// beside it refuses them clearly while everything else still works.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "geometry/export.h"
#include "geometry/primitives.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;

// Runs `program args` through the shell, stdout and stderr into output.
int run(const fs::path& program, const std::string& args, std::string& output) {
  std::string command = "'";
  command.append(program.string()).append("' ").append(args).append(" 2>&1");
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return -1;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(GlProgram, LineworkAloneRendersAndRefusesTheGlCommands) {
  const fs::path dir = lw::testing::scratch_dir();
  const fs::path alone = dir / "bin" / "linework";
  fs::create_directories(alone.parent_path());
  fs::copy_file(lw::testing::linework_binary(), alone);
  write_obj(dir / "box.obj", make_box({-1, -1, -1}, {1, 1, 1}));
  const std::string mesh = (dir / "box.obj").string();
  for (const std::string& args : {"preview " + mesh, "compare " + mesh, "render " + mesh + " --backend gl -o " + (dir / "gl.png").string(),
                                  "render " + mesh + " --backend=gl -o " + (dir / "gl.png").string()}) {
    std::string output;
    EXPECT_EQ(run(alone, args, output), 2) << args << ": " << output;
    EXPECT_NE(output.find("the OpenGL path is a program of its own, linework-gl, and there is none at " +
                          (alone.parent_path() / "linework-gl").string()),
              std::string::npos)
        << output;
  }
  EXPECT_FALSE(fs::exists(dir / "gl.png"));
  std::string output;
  std::string args = "render ";
  args.append(mesh).append(" --size 64x48 --samples 1 --quiet -o ").append((dir / "box.png").string());
  args.append(" -o ").append((dir / "box.svg").string());
  EXPECT_EQ(run(alone, args, output), 0) << output;
  EXPECT_TRUE(fs::exists(dir / "box.png"));
  EXPECT_TRUE(fs::exists(dir / "box.svg"));
  // Beside linework-gl (the build folder), the same command line is handed over and works.
  const auto listed = lw::testing::run_linework({"--help"});
  EXPECT_NE(listed.output.find("preview"), std::string::npos);
}

// `linework preview ... --screenshot` in a window: on the display the tests run under
// (scripts/test.sh runs ctest in xvfb-run), else in an Xvfb of its own.
lw::testing::CommandResult preview_screenshot(const std::string& args) {
  std::string program;
  if (!std::getenv("DISPLAY")) program = "xvfb-run -a -s '-screen 0 640x480x24' ";
  program.append("'").append(lw::testing::linework_binary().string()).append("'");
  lw::testing::CommandResult result;
  std::string command = program + " preview " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// The preview tests need linework-gl beside linework (a build with LINEWORK_GL, the default).
bool have_linework_gl() { return fs::exists(lw::testing::linework_binary().parent_path() / "linework-gl"); }

// Pixels strictly between ink (black) and paper (white) in an 8-bit screenshot, and ink pixels.
struct InkCount {
  int grey = 0, ink = 0;
};
InkCount count_ink(const lw::testing::Rgba8& image) {
  InkCount n;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const unsigned char r = image.at(x, y)[0];
      n.grey += r > 5 && r < 250 ? 1 : 0;
      n.ink += r <= 5 ? 1 : 0;
    }
  return n;
}

// The window is anti-aliased by its multisampled framebuffer object. Before, GLFW_SAMPLES asked
// the display for a multisampled visual, Xvfb has none, and screenshots had one sample whatever
// --samples said.
TEST(GlProgram, PreviewScreenshotIsAntialiasedBySamples) {
  if (!have_linework_gl()) GTEST_SKIP() << "built without LINEWORK_GL: no linework-gl";
  const fs::path dir = lw::testing::scratch_dir();
  // A black square turned 20 degrees in its plane, seen head-on (view front looks along -z).
  Mesh square = make_plane(0.0, 0.0, 0.0, 1.0, 1);
  const double a = 20.0 * 3.14159265358979 / 180.0;
  for (glm::vec3& p : square.positions)
    p = glm::vec3(float(std::cos(a) * p.x - std::sin(a) * p.y), float(std::sin(a) * p.x + std::cos(a) * p.y), p.z);
  set_single_object(square, "ink", glm::vec3(0.0f));
  write_obj(dir / "square.obj", square);
  const std::string common = (dir / "square.obj").string() + " --style flat --view front --size 96x96 --screenshot ";
  const auto four = preview_screenshot(common + (dir / "samples4.png").string() + " --samples 4");
  ASSERT_EQ(four.exit_code, 0) << four.output;
  const auto one = preview_screenshot(common + (dir / "samples1.png").string() + " --samples 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const InkCount aa = count_ink(lw::testing::read_rgba8(dir / "samples4.png"));
  const InkCount hard = count_ink(lw::testing::read_rgba8(dir / "samples1.png"));
  // The square (and its black border quads) is drawn: a good part of the window is ink.
  ASSERT_GT(aa.ink, 96 * 96 / 8);
  // Edge pixels are blends with 4 samples: over half the outline's length (4 sqrt(ink area)).
  const double perimeter = 4.0 * std::sqrt(double(aa.ink));
  EXPECT_GT(double(aa.grey), 0.5 * perimeter) << aa.grey << " grey pixels along about " << perimeter << " px";
  // With 1 sample every pixel is ink or paper.
  EXPECT_EQ(hard.grey, 0);
  std::printf("grey pixels along about %.0f px of edge: %d with 4 samples, %d with 1\n", perimeter, aa.grey, hard.grey);
  // More samples than the driver has: capped, and said.
  const auto many = preview_screenshot(common + (dir / "samples64.png").string() + " --samples 64");
  EXPECT_EQ(many.exit_code, 0) << many.output;
  EXPECT_NE(many.output.find("linework preview: --samples 64 is more than this GL driver allows (GL_MAX_SAMPLES"),
            std::string::npos)
      << many.output;
  // And headless, once per run.
  const auto headless = lw::testing::run_linework({"render", (dir / "square.obj").string(), "--backend", "gl", "--samples", "64",
                                                   "--size", "32x32", "-o", (dir / "headless64.png").string()});
  EXPECT_EQ(headless.exit_code, 0) << headless.output;
  const std::string said = "linework: --backend gl: --samples 64 is more than this GL driver allows (GL_MAX_SAMPLES";
  const std::size_t first = headless.output.find(said);
  EXPECT_NE(first, std::string::npos) << headless.output;
  EXPECT_EQ(headless.output.find(said, first + 1), std::string::npos) << headless.output;
}

// Style pixel on a mesh without uvs: blocks of --pixel-size on the window's grid (from its top
// left), each one colour, the outline too; and shaded, not one flat colour.
TEST(GlProgram, PreviewPixelStyleDrawsSolidBlocksWithoutUvs) {
  if (!have_linework_gl()) GTEST_SKIP() << "built without LINEWORK_GL: no linework-gl";
  const fs::path dir = lw::testing::scratch_dir();
  const Mesh sphere = make_icosphere({0.0, 0.0, 0.0}, 1.0, 3);
  ASSERT_FALSE(sphere.has_uvs());
  write_obj(dir / "sphere.obj", sphere);
  const auto run = preview_screenshot((dir / "sphere.obj").string() + " --style pixel --pixel-size 6 --size 128x96 --screenshot " +
                                      (dir / "pixel.png").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const lw::testing::Rgba8 image = lw::testing::read_rgba8(dir / "pixel.png");
  ASSERT_EQ(image.width, 128);
  ASSERT_EQ(image.height, 96);
  int blocks = 0, uniform = 0, ink = 0;
  std::set<std::uint32_t> colours;
  for (int y0 = 0; y0 < image.height; y0 += 6)
    for (int x0 = 0; x0 < image.width; x0 += 6) {
      ++blocks;
      const unsigned char* c = image.at(x0, y0);
      bool same = true;
      for (int y = y0; y < std::min(y0 + 6, image.height); ++y)
        for (int x = x0; x < std::min(x0 + 6, image.width); ++x)
          same = same && std::equal(c, c + 3, image.at(x, y));
      if (!same) continue;
      ++uniform;
      ink += c[0] == 0 && c[1] == 0 && c[2] == 0 ? 1 : 0;
      colours.insert(std::uint32_t(c[0]) << 16 | std::uint32_t(c[1]) << 8 | c[2]);
    }
  EXPECT_EQ(uniform, blocks) << blocks - uniform << " of " << blocks << " blocks are not one colour";
  EXPECT_GT(colours.size(), 15u);  // the lit sphere in shades, not one flat colour
  EXPECT_GT(ink, 20);              // its outline, in whole blocks
  std::printf("%d blocks, %d one colour, %zu colours, %d ink blocks\n", blocks, uniform, colours.size(), ink);
}

// The window shows the headless renderer's image: same framing, shading, outlines and pixel
// pass, sRGB-encoded by the present pass, within one level of 255 (float vs 8-bit rounding).
// One sample: the window shades once per pixel, the headless path every sample.
TEST(GlProgram, PreviewShowsTheHeadlessImage) {
  if (!have_linework_gl()) GTEST_SKIP() << "built without LINEWORK_GL: no linework-gl";
  const fs::path dir = lw::testing::scratch_dir();
  Mesh mesh = make_icosphere({0.0, 0.0, 0.0}, 1.0, 3);
  append_mesh(mesh, make_box({1.2, -0.8, -0.6}, {2.4, 0.4, 0.6}));
  write_obj(dir / "scene.obj", mesh);
  const std::string obj = (dir / "scene.obj").string();
  lw::testing::ImageCompareOptions within_a_level;
  within_a_level.mean_tolerance = 0.1;
  within_a_level.pixel_tolerance = 1;
  within_a_level.max_bad_fraction = 0.0;
  const std::vector<std::vector<std::string>> looks = {{"--style", "toon", "--samples", "1"},
                                                       {"--style", "pixel", "--pixel-size", "6", "--palette", "8", "--samples", "1"}};
  for (const std::vector<std::string>& look : looks) {
    const std::string name = look[1];
    const fs::path window = dir / (name + "_window.png"), headless = dir / (name + "_headless.png");
    std::string options;
    for (const std::string& option : look) options += " " + option;
    const auto shot = preview_screenshot(obj + " --size 160x120" + options + " --screenshot " + window.string());
    ASSERT_EQ(shot.exit_code, 0) << shot.output;
    std::vector<std::string> args = {"render", obj, "--backend", "gl", "--size", "160x120", "--quiet", "-o", headless.string()};
    args.insert(args.end(), look.begin(), look.end());
    const auto render = lw::testing::run_linework(args);
    ASSERT_EQ(render.exit_code, 0) << render.output;
    EXPECT_EQ(lw::testing::compare_png_files(window, headless, within_a_level), "") << name;
  }
}

}  // namespace
}  // namespace lw
