// Raster compositing: strokes cover the area their width says, blend in sRGB (or linear light), keep the
// dash duty cycle, and cover the same pixels as the exact geometry and as rsvg-convert's
// rendering of the same strokes. Page sizes and the DPI written into PNG and TIFF files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>


#include "geometry/error.h"
#include "geometry/math.h"
#include "shading/composite.h"
#include "shading/image.h"
#include "shading/page.h"
#include "tests/support/stroke_fixtures.h"
#include "tests/support/test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::circle;
using lw::testing::geometric_mask;
using lw::testing::make_stroke;
using lw::testing::segment_distance;


std::vector<glm::dvec2> random_walk(unsigned seed, int steps) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> turn(-0.5, 0.5);
  std::vector<glm::dvec2> p{{150, 150}};
  double heading = 0;
  for (int i = 0; i < steps; ++i) {
    heading += turn(rng);
    p.push_back(glm::clamp(p.back() + 1.5 * glm::dvec2(std::cos(heading), std::sin(heading)),
                           glm::dvec2(15), glm::dvec2(285)));
  }
  return p;
}

std::vector<Stroke> test_scene(double width) {
  return {make_stroke(circle({80, 80}, 50, 400), true, width),
          make_stroke(circle({220, 90}, 35, 300), true, width),
          make_stroke({{40, 170}, {130, 170}, {130, 260}, {40, 260}}, true, width),
          make_stroke(random_walk(7, 300), false, width)};
}

double sum(const std::vector<float>& v) {
  double s = 0;
  for (float x : v) s += x;
  return s;
}



double iou(const std::vector<float>& a, const std::vector<float>& b) {
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    both += a[i] >= 0.5f && b[i] >= 0.5f;
    either += a[i] >= 0.5f || b[i] >= 0.5f;
  }
  return either ? double(both) / double(either) : 1.0;
}

std::vector<float> as_float(const std::vector<bool>& mask) {
  std::vector<float> out(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) out[i] = mask[i] ? 1.0f : 0.0f;
  return out;
}

// --- Pages -------------------------------------------------------------------------------------

TEST(Page, NamedAndCustomSizes) {
  const PageSize a4 = parse_page("A4");
  EXPECT_DOUBLE_EQ(a4.width_mm, 210);
  EXPECT_DOUBLE_EQ(a4.height_mm, 297);
  const PageSize a3 = parse_page("a3", Orientation::landscape);
  EXPECT_DOUBLE_EQ(a3.width_mm, 420);
  EXPECT_DOUBLE_EQ(a3.height_mm, 297);
  EXPECT_DOUBLE_EQ(parse_page("A5").width_mm, 148);
  EXPECT_DOUBLE_EQ(parse_page("A0").height_mm, 1189);
  EXPECT_DOUBLE_EQ(parse_page("a6").width_mm, 105);
  EXPECT_DOUBLE_EQ(parse_page("letter").height_mm, 279.4);
  EXPECT_DOUBLE_EQ(parse_page("Legal").height_mm, 355.6);
  const PageSize custom = parse_page("300x200mm");
  EXPECT_DOUBLE_EQ(custom.width_mm, 300);  // custom sizes keep their order...
  EXPECT_DOUBLE_EQ(parse_page("300x200mm", Orientation::portrait).width_mm, 200);  // ...unless asked
  const PageSize inches = parse_page("8.5x11in");
  EXPECT_NEAR(inches.width_mm, 215.9, 1e-9);
  EXPECT_NEAR(inches.height_mm, 279.4, 1e-9);
  EXPECT_DOUBLE_EQ(parse_page("10x15cm").height_mm, 150);
  EXPECT_EQ(parse_orientation("Landscape"), Orientation::landscape);
  for (const char* bad : {"A7", "B5", "x200mm", "200x-3mm", "200x300", "200by300mm", "0x10mm", ""})
    EXPECT_THROW(parse_page(bad), InputError) << bad;
  EXPECT_THROW(parse_orientation("sideways"), InputError);
}

TEST(Page, LayoutGivesPixelsAndMillimetresPerPixel) {
  const PageLayout a4 = page_layout(parse_page("A4"), 300);
  EXPECT_EQ(a4.width_px, 2480);  // 210 mm at 300 dpi = 2480.3 px
  EXPECT_EQ(a4.height_px, 3508);
  EXPECT_DOUBLE_EQ(a4.mm_per_px, 25.4 / 300);
  EXPECT_NEAR(a4.image_x_mm, 0.5 * (210 - 2480 * 25.4 / 300), 1e-12);
  const PageLayout margin = page_layout(parse_page("A4", Orientation::landscape), 100, 10);
  EXPECT_EQ(margin.width_px, 1091);  // 277 mm at 100 dpi = 1090.6 px
  EXPECT_EQ(margin.height_px, 748);  // 190 mm
  EXPECT_NEAR(margin.image_x_mm + margin.width_px * margin.mm_per_px / 2, 297.0 / 2, 1e-9);  // centred
  EXPECT_THROW(page_layout(parse_page("A4"), 0), InputError);
  EXPECT_THROW(page_layout(parse_page("A4"), 300, 110), InputError);
  EXPECT_THROW(page_layout(parse_page("A4"), 300, -1), InputError);
}

// --- Coverage ----------------------------------------------------------------------------------

TEST(Composite, StrokeOfWidthWCoversItsArea) {
  // A straight line: length * w plus two half-disc caps.
  for (double w : {1.0, 2.0, 3.5, 8.0}) {
    const std::vector<float> line = stroke_coverage(300, 60, {make_stroke({{50, 30.3}, {250, 30.3}}, false, w)});
    const double expected = 200 * w + std::numbers::pi * w * w / 4;
    EXPECT_NEAR(sum(line), expected, 0.02 * expected) << "width " << w;
  }
  // A circle of radius 60: 2 pi r w.
  const std::vector<float> ring = stroke_coverage(200, 200, {make_stroke(circle({100, 100}, 60, 720), true, 3)});
  EXPECT_NEAR(sum(ring), 2 * std::numbers::pi * 60 * 3, 0.02 * 2 * std::numbers::pi * 60 * 3);
}

TEST(Composite, BlendsInLinearLightWhenAsked) {
  const LineBlend linear = LineBlend::linear;
  // Half-transparent black over linear white: exactly linear 0.5 where fully covered.
  Image image(60, 20, glm::vec4(1.0f));
  Stroke s = make_stroke({{5, 10}, {55, 10}}, false, 6);
  s.style.color = {0, 0, 0, 0.5f};
  composite_strokes(image, {s}, linear);
  EXPECT_NEAR(image.at(30, 10).r, 0.5f, 1e-6f);
  EXPECT_NEAR(image.at(30, 10).a, 1.0f, 1e-6f);
  EXPECT_EQ(image.at(30, 2).r, 1.0f);  // untouched
  // Opaque black at width 2.5 across a column: the ink removed is the width, in linear units
  // (blending in sRGB would make the two partly covered edge pixels count about double).
  // cairo samples 15 sub-rows per pixel, so each horizontal edge is good to 1/30 px.
  Image white(60, 20, glm::vec4(1.0f));
  composite_strokes(white, {make_stroke({{5, 10.2}, {55, 10.2}}, false, 2.5)}, linear);
  double ink = 0;
  for (int y = 0; y < 20; ++y) ink += 1.0 - white.at(30, y).r;
  EXPECT_NEAR(ink, 2.5, 0.07);
  // Colour over a transparent image stays premultiplied.
  Image clear(60, 20);
  Stroke red = make_stroke({{5, 10.3}, {55, 10.3}}, false, 6);
  red.style.color = {0.8f, 0.1f, 0.0f, 1.0f};
  composite_strokes(clear, {red}, linear);
  EXPECT_NEAR(clear.at(30, 10).r, 0.8f, 1e-6f);
  EXPECT_NEAR(clear.at(30, 10).a, 1.0f, 1e-6f);
  const glm::vec4 edge = clear.at(30, 7);  // the stroke's edge (y = 7.3) crosses this pixel
  EXPECT_GT(edge.a, 0.0f);
  EXPECT_LT(edge.a, 1.0f);
  EXPECT_NEAR(edge.r, 0.8f * edge.a, 1e-6f);
}

// The default: edges mix in sRGB-encoded values, as cairo, rsvg and PDF viewers mix them.
TEST(Composite, BlendsInDisplayValuesByDefault) {
  const auto srgb = [](float linear) { return srgb_from_linear(linear); };
  // Half-transparent black over white: sRGB 0.5 where fully covered (linear 0.214).
  Image image(60, 20, glm::vec4(1.0f));
  Stroke s = make_stroke({{5, 10}, {55, 10}}, false, 6);
  s.style.color = {0, 0, 0, 0.5f};
  composite_strokes(image, {s});
  EXPECT_NEAR(srgb(image.at(30, 10).r), 0.5f, 1e-5f);
  EXPECT_NEAR(image.at(30, 10).a, 1.0f, 1e-6f);
  EXPECT_EQ(image.at(30, 2).r, 1.0f);  // untouched
  // Opaque black 2.5 px wide across a column: the ink removed, in display values, is the width.
  Image white(60, 20, glm::vec4(1.0f));
  composite_strokes(white, {make_stroke({{5, 10.2}, {55, 10.2}}, false, 2.5)});
  double ink = 0, linear_ink = 0;
  for (int y = 0; y < 20; ++y) {
    ink += 1.0 - srgb(white.at(30, y).r);
    linear_ink += 1.0 - white.at(30, y).r;
  }
  EXPECT_NEAR(ink, 2.5, 0.07);
  EXPECT_GT(linear_ink, 2.5 + 0.1);  // in linear light the edge pixels are darker than their area share
  // A coloured edge over a coloured background: the sRGB mix of the two, a the coverage.
  Image blue(60, 20, glm::vec4(0.05f, 0.2f, 0.6f, 1.0f));
  Stroke red = make_stroke({{5, 10.3}, {55, 10.3}}, false, 6);
  red.style.color = {0.8f, 0.1f, 0.0f, 1.0f};
  composite_strokes(blue, {red});
  const std::vector<float> coverage = stroke_coverage(60, 20, {red});
  const float a = coverage[7 * 60 + 30];
  ASSERT_GT(a, 0.05f);
  ASSERT_LT(a, 0.95f);
  const glm::vec4 edge = blue.at(30, 7);
  EXPECT_NEAR(srgb(edge.r), srgb(0.8f) * a + srgb(0.05f) * (1 - a), 1e-5f);
  EXPECT_NEAR(srgb(edge.g), srgb(0.1f) * a + srgb(0.2f) * (1 - a), 1e-5f);
  EXPECT_NEAR(srgb(edge.b), srgb(0.0f) * a + srgb(0.6f) * (1 - a), 1e-5f);
  EXPECT_NEAR(blue.at(30, 10).r, 0.8f, 1e-6f);  // fully covered: the line's colour
  // Over a transparent image: premultiplied, the colour as a viewer would show it.
  Image clear(60, 20);
  composite_strokes(clear, {red});
  const glm::vec4 over_nothing = clear.at(30, 7);
  EXPECT_NEAR(over_nothing.a, a, 1e-6f);
  EXPECT_NEAR(over_nothing.r / over_nothing.a, 0.8f, 1e-5f);
}

TEST(Composite, LaterColoursGoOnTop) {
  Image image(40, 40, glm::vec4(1.0f));
  Stroke grey = make_stroke({{0, 20}, {40, 20}}, false, 6);
  grey.style.color = {0.3f, 0.3f, 0.3f, 1};
  Stroke black = make_stroke({{20, 0}, {20, 40}}, false, 6);
  composite_strokes(image, {grey, black});
  EXPECT_NEAR(image.at(20, 20).r, 0.0f, 1e-6f);
  EXPECT_NEAR(image.at(5, 20).r, 0.3f, 1e-6f);
}

TEST(Composite, DashedLineHasThePatternsDutyCycle) {
  for (double w : {1.0, 2.0, 3.0}) {
    Stroke s = make_stroke({{20, 10.5}, {420, 10.5}}, false, w);
    s.style.dash_px = {6, 4};
    const std::vector<float> c = stroke_coverage(440, 21, {s});
    double row = 0;
    for (int x = 0; x < 440; ++x) row += c[10 * 440 + std::size_t(x)];
    // Along the centre the pen is down 6 of every 10 px (round caps included). The middle
    // pixel row samples the caps a little short of their tips (at w = 2, 5.91 of 6 px);
    // at w = 1 it is the whole stroke and only the area below says anything.
    if (w >= 2) {
      EXPECT_NEAR(row / 400.0, 0.6, 0.02) << "width " << w;
    }
    // By area each dash is a (6 - w) x w rectangle plus a disc of diameter w.
    const double dashes = 40 * ((6 - w) * w + std::numbers::pi * w * w / 4);
    EXPECT_NEAR(sum(c), dashes, 0.03 * dashes) << "width " << w;
  }
  EXPECT_EQ(dashes_for_round_caps({6, 4}, 2), (std::vector<double>{4, 6}));
  EXPECT_EQ(dashes_for_round_caps({1, 4}, 2), (std::vector<double>{0, 5}));  // a dot
  EXPECT_EQ(dashes_for_round_caps({5}, 1), (std::vector<double>{4, 6}));     // odd: doubled
}

TEST(Composite, TaperedStrokeCoversTheIntegralOfItsWidth) {
  Stroke s = make_stroke({}, false, 1);
  std::vector<double> widths;
  for (int i = 0; i <= 100; ++i) {
    s.line.points.emplace_back(20 + 2 * i, 30.5, 1.0);
    widths.push_back(2.0 + 6.0 * i / 100.0);
  }
  Stroke tapered = s;
  tapered.widths_px = widths;
  const std::vector<float> c = stroke_coverage(240, 60, {tapered});
  const double expected = 5.0 * 200.0 + 0.5 * std::numbers::pi * (1.0 + 16.0);
  EXPECT_NEAR(sum(c), expected, 0.02 * expected);
  // One fill of the union: no seams where the discs and quads overlap inside the stroke.
  for (int x = 30; x < 210; ++x) EXPECT_NEAR(c[30 * 240 + std::size_t(x)], 1.0f, 1e-6f) << x;
  // A constant profile covers what the plain stroke covers.
  Stroke bent = make_stroke(random_walk(3, 200), false, 3);
  Stroke constant = bent;
  constant.widths_px.assign(bent.line.points.size(), 3.0);
  EXPECT_GE(iou(stroke_coverage(300, 300, {constant}), stroke_coverage(300, 300, {bent})), 0.97);
}

TEST(Composite, CoversTheExactStrokeGeometry) {
  const std::vector<Stroke> strokes = test_scene(4);
  const std::vector<float> raster = stroke_coverage(300, 300, strokes);
  const double score = iou(raster, as_float(geometric_mask(strokes, 300, 300)));
  EXPECT_GE(score, 0.95);
  std::cout << "raster vs geometry IoU " << score << "\n";
}

TEST(Composite, BezierCurvesDrawTheCircleThePolylineDraws) {
  // Four cubic quarter arcs (handle 0.5523 r) against the 720-gon.
  const glm::dvec2 c(100, 100);
  const double r = 60, k = 0.5523 * r;
  Stroke s = make_stroke(circle(c, r, 720), true, 3);
  std::vector<glm::dvec2> controls{c + glm::dvec2(r, 0)};
  for (int q = 0; q < 4; ++q) {
    const double a0 = q * std::numbers::pi / 2, a1 = a0 + std::numbers::pi / 2;
    const glm::dvec2 p0 = c + r * glm::dvec2(std::cos(a0), std::sin(a0));
    const glm::dvec2 p1 = c + r * glm::dvec2(std::cos(a1), std::sin(a1));
    controls.push_back(p0 + k * glm::dvec2(-std::sin(a0), std::cos(a0)));
    controls.push_back(p1 - k * glm::dvec2(-std::sin(a1), std::cos(a1)));
    controls.push_back(p1);
  }
  Stroke curved = s;
  curved.curve = controls;
  EXPECT_GE(iou(stroke_coverage(200, 200, {curved}), stroke_coverage(200, 200, {s})), 0.97);
}

// rsvg-convert's rendering of the same strokes, written by hand here (the SVG writer lives in
// lines/, which this test binary does not link; tests/lines checks the writer against the same
// geometry).
TEST(Composite, CoversWhatRsvgCoversForTheSameStrokes) {
  if (!fs::exists("/usr/bin/rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed";
  const std::vector<Stroke> strokes = test_scene(3);
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"300\" height=\"300\" viewBox=\"0 0 300 300\">\n"
                    "<g fill=\"none\" stroke=\"#000\" stroke-width=\"3\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (const Stroke& s : strokes) {
    svg += "<path d=\"";
    for (std::size_t i = 0; i < s.line.points.size(); ++i)
      svg += (i ? " L" : "M") + std::to_string(s.line.points[i].x) + " " + std::to_string(s.line.points[i].y);
    svg += s.line.closed ? " Z\"/>\n" : "\"/>\n";
  }
  svg += "</g></svg>\n";
  const fs::path folder = lw::testing::scratch_dir();
  lw::testing::write_file(folder / "scene.svg", svg);
  const std::string command = "/usr/bin/rsvg-convert -w 300 -h 300 '" + (folder / "scene.svg").string() +
                              "' -o '" + (folder / "scene.png").string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const Image rendered = read_image(folder / "scene.png");
  ASSERT_EQ(rendered.width, 300);
  std::vector<float> alpha(rendered.pixels.size());
  for (std::size_t i = 0; i < alpha.size(); ++i) alpha[i] = rendered.pixels[i].a;
  const double score = iou(stroke_coverage(300, 300, strokes), alpha);
  EXPECT_GE(score, 0.95);
  std::cout << "raster vs rsvg IoU " << score << "\n";

  Image picture(300, 300, glm::vec4(1.0f));
  composite_strokes(picture, strokes);
  write_image(picture, folder / "raster.png");
}

// --- Files -------------------------------------------------------------------------------------


TEST(Composite, DpiReadsBackFromPngAndTiff) {
  const fs::path folder = lw::testing::scratch_dir();
  Image image(40, 30, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
  composite_strokes(image, {make_stroke({{5, 5}, {35, 25}}, false, 2)});
  for (const char* name : {"a.png", "a.tif"})
    for (int bits : {8, 16}) {
      ImageWriteOptions options;
      options.dpi = 300;
      options.bits = bits;
      write_image(image, folder / name, options);
      const lw::testing::Rgba8 back = lw::testing::read_rgba8(folder / name);
      ASSERT_TRUE(back.ok()) << name;
      EXPECT_NEAR(back.dpi, 300.0, 0.01) << name << " " << bits << " bit";
      EXPECT_EQ(back.file_bits, bits) << name;
    }
}

TEST(Composite, EncodesPngInSrgb) {
  const fs::path folder = lw::testing::scratch_dir();
  Image image(8, 4, glm::vec4(0.0f));
  image.at(0, 0) = {0.214f, 0.214f, 0.214f, 1.0f};  // linear 0.214 = sRGB 0.5
  image.at(1, 0) = {0.107f, 0.0f, 0.0f, 0.5f};      // half-transparent, premultiplied
  const std::string png = encode_png(image);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  lw::testing::write_file(folder / "encoded.png", png);
  const lw::testing::Rgba8 back = lw::testing::read_rgba8(folder / "encoded.png");
  ASSERT_EQ(back.width, 8);
  ASSERT_EQ(back.file_channels, 4);
  EXPECT_NEAR(int(back.at(0, 0)[0]), 128, 1);  // sRGB 0.5
  EXPECT_EQ(int(back.at(0, 0)[3]), 255);
  // Straight (unassociated) sRGB 0.5 is what the file stores: linear 0.107 / 0.5 = 0.214.
  EXPECT_NEAR(int(back.at(1, 0)[0]), 128, 2);
  EXPECT_NEAR(int(back.at(1, 0)[3]), 128, 1);
  EXPECT_EQ(int(back.at(2, 0)[3]), 0);
}

}  // namespace
}  // namespace lw
