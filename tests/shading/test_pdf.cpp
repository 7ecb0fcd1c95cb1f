// PDF output: the page has the requested physical size, the lines land where the raster puts
// them, and the shading is embedded underneath.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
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

// The writer is Linework's own: every entry of its cross-reference table must point at its
// object, or readers fall back to reconstructing the file (and some refuse it).
TEST(Pdf, CrossReferenceTablePointsAtEveryObject) {
  PdfOptions options;
  options.layout = page_layout(parse_page("60x40mm"), 127, 0);
  Image shading(options.layout.width_px, options.layout.height_px, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
  std::vector<Stroke> strokes = {make_stroke(circle({110, 100}, 70, 90), true, 4), make_stroke({{20, 20}, {280, 40}}, false, 3)};
  strokes[1].line_set = 0;  // a group of its own: a form XObject
  strokes[1].style.color.a = 0.5f;
  const std::string pdf = pdf_document(shading, strokes, options);
  const std::size_t startxref = pdf.rfind("startxref\n");
  ASSERT_NE(startxref, std::string::npos);
  const std::size_t xref = std::stoul(pdf.substr(startxref + 10));
  ASSERT_EQ(pdf.compare(xref, 5, "xref\n"), 0);
  std::istringstream table(pdf.substr(xref + 5));
  int first = -1, count = 0;
  table >> first >> count;
  ASSERT_EQ(first, 0);
  ASSERT_GE(count, 8);  // image, form, resources, contents, pages, page, catalog, info
  std::string offset, generation, kind;
  table >> offset >> generation >> kind;
  EXPECT_EQ(kind, "f");
  for (int k = 1; k < count; ++k) {
    table >> offset >> generation >> kind;
    ASSERT_EQ(kind, "n") << "object " << k;
    const std::string header = std::to_string(k) + " 0 obj";
    EXPECT_EQ(pdf.compare(std::stoul(offset), header.size(), header), 0) << "object " << k << " at " << offset;
  }
  EXPECT_NE(pdf.find("/Subtype /Form"), std::string::npos);
  EXPECT_NE(pdf.find("/CA 0.5 /ca 0.5"), std::string::npos);
  // A reader that finds anything amiss says so on standard error.
  if (!fs::exists("/usr/bin/pdfinfo")) return;
  const fs::path folder = lw::testing::scratch_dir();
  {
    std::ofstream file(folder / "xref.pdf", std::ios::binary);
    file << pdf;
  }
  const std::string command = "/usr/bin/pdfinfo '" + (folder / "xref.pdf").string() + "' > /dev/null 2> '" +
                              (folder / "errors.txt").string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(lw::testing::read_file(folder / "errors.txt"), "");
}

// A transparent background (--transparent) reaches the PDF as the image's soft mask: the alpha
// comes back sample for sample, the colour unpremultiplied.
TEST(Pdf, TranslucentShadingKeepsItsAlphaAsASoftMask) {
  if (!fs::exists("/usr/bin/pdfimages")) GTEST_SKIP() << "pdfimages not installed";
  const fs::path folder = lw::testing::scratch_dir();
  PdfOptions options;
  options.layout = page_layout(parse_page("60x40mm"), 127, 0);
  const int w = options.layout.width_px, h = options.layout.height_px;
  Image shading(w, h, glm::vec4(0.0f));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float a = float(x) / float(w - 1);
      shading.at(x, y) = glm::vec4(1.0f, 0.0f, 0.0f, 1.0f) * a;  // premultiplied red
    }
  write_pdf(folder / "alpha.pdf", shading, {}, options);
  const std::string command = "/usr/bin/pdfimages -png '" + (folder / "alpha.pdf").string() + "' '" +
                              (folder / "i").string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  // pdfimages writes the colour image, then its mask.
  const StoredImage colour = read_image_samples8(folder / "i-000.png"), mask = read_image_samples8(folder / "i-001.png");
  ASSERT_EQ(mask.width, w);
  ASSERT_EQ(mask.channels, 1);
  int worst = 0;
  for (int x = 0; x < w; ++x) {
    const int expected = int(std::lround(255.0 * x / (w - 1)));
    worst = std::max(worst, std::abs(int(mask.samples[std::size_t(h / 2) * std::size_t(w) + std::size_t(x)]) - expected));
  }
  EXPECT_EQ(worst, 0);
  const std::size_t mid = (std::size_t(h / 2) * std::size_t(w) + std::size_t(w / 2)) * std::size_t(colour.channels);
  EXPECT_EQ(int(colour.samples[mid]), 255);
  EXPECT_EQ(int(colour.samples[mid + 1]), 0);
}

// Document information in Unicode (a mesh named in any language) reads back as written.
TEST(Pdf, TitleOutsideAsciiReadsBack) {
  if (!fs::exists("/usr/bin/pdfinfo")) GTEST_SKIP() << "pdfinfo not installed";
  const fs::path folder = lw::testing::scratch_dir();
  PdfOptions options;
  options.layout = page_layout(parse_page("A6"), 72);
  options.title = "Teekanne (gr\u00fcn) \u2013 \u8336\u58fa \U0001F375";
  options.subject = "back\\slash (and brackets)";
  write_pdf(folder / "title.pdf", Image(), {make_stroke({{1, 1}, {50, 50}}, false, 2)}, options);
  const fs::path out = folder / "info.txt";
  const std::string command = "/usr/bin/pdfinfo -enc UTF-8 '" + (folder / "title.pdf").string() + "' > '" + out.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string info = lw::testing::read_file(out);
  EXPECT_NE(info.find(options.title), std::string::npos) << info;
  EXPECT_NE(info.find(options.subject), std::string::npos) << info;
}

// Coordinates far off the page (a line towards a point behind the eye) or not numbers at all
// must still give a file readers draw without complaint: PDF has no exponents and readers cap
// a number's digits.
TEST(Pdf, FarAndNonFiniteCoordinatesStayReadable) {
  if (!fs::exists("/usr/bin/pdftoppm")) GTEST_SKIP() << "pdftoppm not installed";
  const fs::path folder = lw::testing::scratch_dir();
  PdfOptions options;
  options.layout = page_layout(parse_page("60x40mm"), 127, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Stroke> strokes = {make_stroke({{20, 20}, {1e300, 40}, {-1e308, 1e200}}, false, 3),
                                 make_stroke({{nan, 20}, {280, nan}, {100, 100}}, false, 3),
                                 make_stroke({{30, 150}, {270, 150}}, false, 5)};
  write_pdf(folder / "far.pdf", Image(), strokes, options);
  EXPECT_LT(fs::file_size(folder / "far.pdf"), 4000u);
  const std::string command = "/usr/bin/pdftoppm -r 50 -png -singlefile '" + (folder / "far.pdf").string() + "' '" +
                              (folder / "far").string() + "' 2> '" + (folder / "errors.txt").string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(lw::testing::read_file(folder / "errors.txt"), "");
  // The ordinary stroke is drawn: the page's middle row across it is dark.
  const Image page = read_image(folder / "far.png");
  ASSERT_GT(page.width, 0);
  float darkest = 1.0f;
  for (int y = 0; y < page.height; ++y) darkest = std::min(darkest, page.at(page.width / 2, y).g);
  EXPECT_LT(darkest, 0.2f);
}

TEST(Pdf, FailsCleanlyWithoutAFolder) {
  PdfOptions options;
  options.layout = page_layout(parse_page("A5"), 72);
  EXPECT_THROW(write_pdf("/nonexistent-folder/x.pdf", Image(), {}, options), InputError);
}

}  // namespace
}  // namespace lw
