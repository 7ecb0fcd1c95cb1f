// The outputs of one render agree with each other: the raster lines and the SVG (rendered by
// rsvg-convert) cover the same pixels and carry the same ink; the PDF page has the requested size.
#include <gtest/gtest.h>


#include <cmath>
#include <cstdlib>
#include <regex>
#include <set>

#include "geometry/export.h"
#include "geometry/primitives.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::run_linework;
using lw::testing::scratch_dir;

std::vector<bool> ink_mask(const fs::path& png, int& width, int& height) {
  const lw::testing::Rgba8 image = lw::testing::read_rgba8(png);
  if (!image.ok()) return {};
  width = image.width;
  height = image.height;
  std::vector<bool> mask(std::size_t(width) * std::size_t(height));
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const unsigned char* p = &image.data[i * 4];
    // The value a viewer shows over white paper, mixed in sRGB as viewers mix (rsvg leaves the
    // background transparent; the raster is already over white): the same test for both. The
    // threshold takes in the grey hidden lines (sRGB 0.6) where they are more than half covered.
    const double alpha = p[3] / 255.0;
    const double value = alpha * (p[0] + p[1] + p[2]) / (3.0 * 255.0) + (1.0 - alpha);
    mask[i] = value < 0.8;
  }
  return mask;
}

// A hex nut (creases, a bore) beside a sphere (contours), written as an OBJ in `dir`.
fs::path write_nut_and_sphere(const fs::path& dir) {
  const fs::path mesh = dir / "scene.obj";
  Mesh scene = make_hex_nut(1.0, 0.5, 0.6, 6);
  append_mesh(scene, make_uv_sphere({2.5, 0.5, 0}, 0.8, 24, 48));
  write_obj(mesh, scene);
  return mesh;
}

TEST(Outputs, RasterLinesAndSvgCoverTheSamePixels) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_nut_and_sphere(dir);
  const auto result = run_linework({"render", mesh.string(), "--style", "none", "--hidden", "--size", "600x400",
                                    "-o", (dir / "lines.png").string(), "-o", (dir / "lines.svg").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string convert = "rsvg-convert -w 600 -h 400 '" + (dir / "lines.svg").string() + "' -o '" +
                              (dir / "rsvg.png").string() + "'";
  ASSERT_EQ(std::system(convert.c_str()), 0) << "rsvg-convert (librsvg2-bin) is needed: run scripts/install-deps.sh";
  int w1 = 0, h1 = 0, w2 = 0, h2 = 0;
  const auto raster = ink_mask(dir / "lines.png", w1, h1);
  const auto svg = ink_mask(dir / "rsvg.png", w2, h2);
  ASSERT_EQ(w1, w2);
  ASSERT_EQ(h1, h2);
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < raster.size(); ++i) {
    both += raster[i] && svg[i];
    either += raster[i] || svg[i];
  }
  ASSERT_GT(either, 2000u);  // there are lines to compare
  EXPECT_GE(double(both) / double(either), 0.95) << both << " / " << either;
}

// Ink as a viewer shows it: the sum over pixels of 1 - the displayed (sRGB) value, over white.
double displayed_ink(const fs::path& png) {
  const lw::testing::Rgba8 image = lw::testing::read_rgba8(png);
  if (!image.ok()) return -1.0;
  double ink = 0;
  for (std::size_t i = 0; i < std::size_t(image.width) * std::size_t(image.height); ++i) {
    const unsigned char* p = &image.data[i * 4];
    const double alpha = p[3] / 255.0, value = (p[0] + p[1] + p[2]) / (3.0 * 255.0);
    ink += alpha * (1.0 - value);
  }
  return ink;
}

// Issue 17: the PNG's lines weigh what the SVG's lines weigh in a viewer (within 5% of ink),
// lines alone and over the shading (the SVG embedding it), because raster edges blend in sRGB
// as viewers blend them. --line-blend linear, the physical mean of each pixel, is lighter.
TEST(Outputs, RasterLinesCarryTheInkTheSvgShows) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = write_nut_and_sphere(dir);
  struct Case {
    std::vector<std::string> options;
    double min_ratio, max_ratio;
  };
  const std::vector<Case> cases = {
      {{"--style", "none", "--hidden"}, 0.95, 1.05},
      {{"--style", "toon", "--svg-shading"}, 0.95, 1.05},
      {{"--style", "none", "--hidden", "--line-blend", "linear"}, 0.5, 0.92},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"render", mesh.string(), "--size", "600x400", "-o", (dir / "lines.png").string(),
                                  "-o", (dir / "lines.svg").string()};
    args.insert(args.end(), c.options.begin(), c.options.end());
    const auto result = run_linework(args);
    ASSERT_EQ(result.exit_code, 0) << result.output;
    const std::string convert = "rsvg-convert -b white -w 600 -h 400 '" + (dir / "lines.svg").string() + "' -o '" +
                                (dir / "rsvg.png").string() + "'";
    ASSERT_EQ(std::system(convert.c_str()), 0) << "rsvg-convert (librsvg2-bin) is needed: run scripts/install-deps.sh";
    const double raster = displayed_ink(dir / "lines.png"), svg = displayed_ink(dir / "rsvg.png");
    ASSERT_GT(svg, 2000.0) << "there are lines to compare";
    EXPECT_GE(raster / svg, c.min_ratio) << c.options.back() << ": raster " << raster << " svg " << svg;
    EXPECT_LE(raster / svg, c.max_ratio) << c.options.back() << ": raster " << raster << " svg " << svg;
  }
}

TEST(Outputs, PdfPageHasTheRequestedSizeAndRasterTheRequestedDpi) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = dir / "box.obj";
  write_obj(mesh, make_box({-1, -1, -1}, {1, 1, 1}));
  const auto result = run_linework({"render", mesh.string(), "--page", "A5", "--orientation", "landscape", "--dpi",
                                    "72", "--margin", "5", "--samples", "1", "-o", (dir / "a5.pdf").string(), "-o",
                                    (dir / "a5.tif").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string pdf = lw::testing::read_file(dir / "a5.pdf");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(pdf, m, std::regex(R"(/MediaBox \[\s*0 0 ([0-9.]+) ([0-9.]+)\s*\])")));
  EXPECT_NEAR(std::stod(m[1]), 210.0 / 25.4 * 72.0, 0.05);  // A5 landscape: 210 x 148 mm
  EXPECT_NEAR(std::stod(m[2]), 148.0 / 25.4 * 72.0, 0.05);
  const lw::testing::Rgba8 tiff = lw::testing::read_rgba8(dir / "a5.tif");
  ASSERT_TRUE(tiff.ok());
  EXPECT_NEAR(tiff.dpi, 72.0, 1e-3);
  EXPECT_EQ(tiff.width, int(std::lround((210.0 - 10.0) / 25.4 * 72.0)));
}

// JPEG's JFIF header carries the density in dots per inch (units 1), as PNG's pHYs and TIFF's
// resolution tags do: a JPEG for print keeps its size.
TEST(Outputs, JpegKeepsItsDpiInTheJfifHeader) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = dir / "box.obj";
  write_obj(mesh, make_box({-1, -1, -1}, {1, 1, 1}));
  const auto result = run_linework({"render", mesh.string(), "--size", "200x100", "--dpi", "300", "--samples", "1",
                                    "--quiet", "-o", (dir / "box.jpg").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string jpeg = lw::testing::read_file(dir / "box.jpg");
  const std::size_t jfif = jpeg.find(std::string("JFIF\0", 5));
  ASSERT_NE(jfif, std::string::npos);
  ASSERT_GT(jpeg.size(), jfif + 12);
  const auto byte = [&](std::size_t i) { return int(static_cast<unsigned char>(jpeg[jfif + i])); };
  EXPECT_EQ(byte(7), 1) << "density units: 1 = dots per inch";
  EXPECT_EQ(byte(8) * 256 + byte(9), 300);
  EXPECT_EQ(byte(10) * 256 + byte(11), 300);
}

// With --page the SVG is the whole page, the drawing inside its margins where the PDF puts it;
// Inkscape gets millimetres as document units, a title and the command and camera as its
// description; layer ids carry the file's name, so two files' layers stay apart in one document.
TEST(Outputs, PageSvgIsTheWholePageWithTheDrawingWhereThePdfHasIt) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = dir / "box.obj";
  write_obj(mesh, make_box({-1, -1, -1}, {1, 1, 1}));
  const auto result = run_linework({"render", mesh.string(), "--page", "A5", "--dpi", "100", "--margin", "10",
                                    "--style", "none", "--quiet", "-o", (dir / "a5.svg").string(), "-o",
                                    (dir / "other.svg").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string svg = lw::testing::read_file(dir / "a5.svg");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex(R"re(width="([0-9.]+)mm" height="([0-9.]+)mm")re")));
  EXPECT_NEAR(std::stod(m[1]), 148.0, 0.01);  // A5 portrait
  EXPECT_NEAR(std::stod(m[2]), 210.0, 0.01);
  // User units are image pixels (0.254 mm at 100 dpi); the canvas starts 10 mm (39.37 px) in,
  // plus half the rounding remainder, as in PdfOptions' layout.
  ASSERT_TRUE(std::regex_search(svg, m, std::regex(R"re(viewBox="([-0-9.]+) ([-0-9.]+) ([0-9.]+) ([0-9.]+)")re")));
  const double px_per_mm = 100.0 / 25.4;
  EXPECT_NEAR(std::stod(m[3]), 148.0 * px_per_mm, 0.01);
  EXPECT_NEAR(std::stod(m[4]), 210.0 * px_per_mm, 0.01);
  EXPECT_NEAR(-std::stod(m[1]), 10.0 * px_per_mm, 0.5);
  EXPECT_NEAR(-std::stod(m[2]), 10.0 * px_per_mm, 0.5);
  EXPECT_NE(svg.find("inkscape:document-units=\"mm\""), std::string::npos);
  EXPECT_NE(svg.find("<title>box</title>"), std::string::npos);
  ASSERT_TRUE(std::regex_search(svg, m, std::regex(R"(<desc>([^<]*)</desc>)")));
  const std::string desc = m[1];
  EXPECT_NE(desc.find("linework render"), std::string::npos) << desc;
  EXPECT_NE(desc.find("--page A5"), std::string::npos) << desc;
  for (const char* option : {"--eye ", "--target ", "--up ", "--fov "}) EXPECT_NE(desc.find(option), std::string::npos) << desc;
  // Ids: the file's stem first, so a5.svg and other.svg share none.
  std::set<std::string> ids, other_ids;
  const std::regex id(R"re( id="([^"]+)")re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), id); it != std::sregex_iterator(); ++it) ids.insert((*it)[1]);
  const std::string other = lw::testing::read_file(dir / "other.svg");
  for (auto it = std::sregex_iterator(other.begin(), other.end(), id); it != std::sregex_iterator(); ++it)
    other_ids.insert((*it)[1]);
  ASSERT_GE(ids.size(), 2u);  // the named view and at least one layer
  for (const std::string& i : ids) {
    EXPECT_EQ(i.rfind("a5-", 0), 0u) << i;
    EXPECT_EQ(other_ids.count(i), 0u) << i;
  }
}

}  // namespace
}  // namespace lw
