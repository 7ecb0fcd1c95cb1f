// PDF output: the page has the requested physical size, the lines land where the raster puts
// them, and the shading is embedded underneath.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <regex>

#include "geometry/error.h"
#include "shading/composite.h"
#include "shading/image.h"
#include "shading/pdf.h"
#include "tests/support/stroke_fixtures.h"
#include "tests/support/test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::circle;
using lw::testing::geometric_mask;
using lw::testing::make_stroke;
using lw::testing::segment_distance;


// The first /MediaBox [x0 y0 x1 y1] of the file, in points.
std::vector<double> media_box(const fs::path& pdf) {
  const std::string bytes = lw::testing::read_file(pdf);
  std::smatch m;
  const std::regex box(R"(/MediaBox\s*\[\s*([-0-9.]+)\s+([-0-9.]+)\s+([-0-9.]+)\s+([-0-9.]+)\s*\])");
  const std::string head = bytes.substr(0, std::min<std::size_t>(bytes.size(), 1 << 20));
  if (!std::regex_search(head, m, box)) return {};
  return {std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
}

TEST(Pdf, PageHasTheRequestedSize) {
  const fs::path folder = lw::testing::scratch_dir();
  struct Case {
    const char* page;
    Orientation orientation;
    double width_mm, height_mm;
  };
  for (const Case& c : {Case{"A4", Orientation::portrait, 210, 297}, Case{"A3", Orientation::landscape, 420, 297},
                        Case{"letter", Orientation::as_given, 215.9, 279.4}, Case{"100x50mm", Orientation::as_given, 100, 50}}) {
    PdfOptions options;
    options.layout = page_layout(parse_page(c.page, c.orientation), 50, 5);
    Image shading(options.layout.width_px, options.layout.height_px, glm::vec4(0.9f, 0.9f, 0.9f, 1.0f));
    const fs::path path = folder / (std::string(c.page) + ".pdf");
    write_pdf(path, shading, {make_stroke(circle({100, 100}, 50, 100), true, 3)}, options);
    const std::vector<double> box = media_box(path);
    ASSERT_EQ(box.size(), 4u) << c.page;
    EXPECT_NEAR(box[2] - box[0], c.width_mm / 25.4 * 72, 0.01) << c.page;
    EXPECT_NEAR(box[3] - box[1], c.height_mm / 25.4 * 72, 0.01) << c.page;
  }
  if (fs::exists("/usr/bin/pdfinfo")) {
    const fs::path out = folder / "pdfinfo.txt";
    const std::string command = "/usr/bin/pdfinfo '" + (folder / "A4.pdf").string() + "' > '" + out.string() + "'";
    ASSERT_EQ(std::system(command.c_str()), 0);
    EXPECT_NE(lw::testing::read_file(out).find("(A4)"), std::string::npos) << lw::testing::read_file(out);
  }
}

// Ink coverage over white, in display (sRGB) values: PDF renderers blend anti-aliased edges in
// sRGB, and so does the raster by default (LineBlend::srgb).
std::vector<float> srgb_darkness(const Image& image) {
  std::vector<float> d(image.pixels.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = 1.0f - srgb_from_linear(image.pixels[i].g);
  return d;
}

double iou(const std::vector<float>& a, const std::vector<float>& b) {
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    both += a[i] >= 0.5f && b[i] >= 0.5f;
    either += a[i] >= 0.5f || b[i] >= 0.5f;
  }
  return either ? double(both) / double(either) : 1.0;
}

TEST(Pdf, LinesLandWhereTheRasterPutsThemAndTheShadingIsUnderneath) {
  if (!fs::exists("/usr/bin/pdftoppm")) GTEST_SKIP() << "pdftoppm not installed";
  const fs::path folder = lw::testing::scratch_dir();
  PdfOptions options;
  options.layout = page_layout(parse_page("60x40mm"), 127, 0);  // exactly 300 x 200 px
  const int w = options.layout.width_px, h = options.layout.height_px;
  ASSERT_EQ(w, 300);
  ASSERT_EQ(h, 200);
  // Shading: white with a red block in the lower right quarter.
  Image shading(w, h, glm::vec4(1.0f));
  for (int y = h / 2; y < h; ++y)
    for (int x = w / 2; x < w; ++x) shading.at(x, y) = {1.0f, 0.0f, 0.0f, 1.0f};
  const std::vector<Stroke> strokes = {make_stroke(circle({110, 100}, 70, 360), true, 4),
                                       make_stroke({{20, 20}, {280, 40}, {260, 180}}, false, 3)};
  write_pdf(folder / "page.pdf", shading, strokes, options);

  const std::string command = "/usr/bin/pdftoppm -scale-to-x 300 -scale-to-y 200 -png -singlefile '" + (folder / "page.pdf").string() +
                              "' '" + (folder / "page").string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const Image page = read_image(folder / "page.png");
  ASSERT_EQ(page.width, w);
  ASSERT_EQ(page.height, h);
  Image raster = shading;
  composite_strokes(raster, strokes);
  write_image(raster, folder / "raster.png");
  // Lines: the same dark pixels (the red block is dark in green too, so compare outside it).
  std::vector<float> a = srgb_darkness(page), b = srgb_darkness(raster);
  for (int y = h / 2 - 3; y < h; ++y)
    for (int x = w / 2 - 3; x < w; ++x) a[std::size_t(y) * std::size_t(w) + std::size_t(x)] = b[std::size_t(y) * std::size_t(w) + std::size_t(x)] = 0;
  const double score = iou(a, b);
  EXPECT_GE(score, 0.95);
  std::cout << "pdf (pdftoppm) vs raster IoU " << score << "\n";
  // Shading: the red block is there, and red.
  const glm::vec4 red = page.at(w - 10, h - 10);
  EXPECT_GT(red.r, 0.9f);
  EXPECT_LT(red.g, 0.05f);
  const glm::vec4 white = page.at(w - 10, 5);
  EXPECT_GT(white.g, 0.95f);
}

TEST(Pdf, FailsCleanlyWithoutAFolder) {
  PdfOptions options;
  options.layout = page_layout(parse_page("A5"), 72);
  EXPECT_THROW(write_pdf("/nonexistent-folder/x.pdf", Image(), {}, options), InputError);
}

}  // namespace
}  // namespace lw
