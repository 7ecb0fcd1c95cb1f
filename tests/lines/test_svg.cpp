// SVG writer: the document parses back into the layers and paths written, with the chains'
// length, is valid XML, and rsvg-convert renders it onto the pixels the geometry covers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>


#include "geometry/error.h"
#include "lines/bezier.h"
#include "lines/svg.h"
#include "tests/support/stroke_fixtures.h"
#include "tests/support/test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::circle;
using lw::testing::geometric_mask;
using lw::testing::segment_distance;

// --- Building strokes by hand -----------------------------------------------------------------

Stroke make_stroke(std::vector<glm::dvec2> points, bool closed, LineType type, bool visible,
                   double width) {
  Stroke s;
  for (const glm::dvec2& p : points) s.line.points.emplace_back(p, 5.0);
  s.line.closed = closed;
  s.line.type = type;
  s.line.qi = visible ? 0 : 1;
  s.style.width_px = width;
  if (!visible) {
    s.style.color = {0.3f, 0.3f, 0.3f, 1.0f};
    s.style.dash_px = {6, 4};
  }
  return s;
}

std::vector<glm::dvec2> square(glm::dvec2 lo, double side) {
  return {lo, lo + glm::dvec2(side, 0), lo + glm::dvec2(side, side), lo + glm::dvec2(0, side)};
}

std::vector<glm::dvec2> random_walk(glm::dvec2 start, int steps, double step, unsigned seed,
                                    glm::dvec2 lo, glm::dvec2 hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> turn(-0.6, 0.6);
  std::vector<glm::dvec2> p{start};
  double heading = 0;
  for (int i = 0; i < steps; ++i) {
    heading += turn(rng);
    glm::dvec2 next = p.back() + step * glm::dvec2(std::cos(heading), std::sin(heading));
    if (next.x < lo.x || next.y < lo.y || next.x > hi.x || next.y > hi.y) {
      heading += std::numbers::pi;
      next = glm::clamp(next, lo, hi);
    }
    p.push_back(next);
  }
  return p;
}

// --- Reading the SVG back ---------------------------------------------------------------------

struct ParsedPath {
  std::string d, attributes;
};
struct ParsedGroup {
  std::string label, attributes;
  std::vector<ParsedPath> paths;
};

std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos) return {};
  const std::size_t begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

// A deliberately small reader for what the writer makes: <g ...> ... </g> blocks (not nested)
// holding <path .../> elements.
std::vector<ParsedGroup> parse_groups(const std::string& svg) {
  std::vector<ParsedGroup> groups;
  std::size_t at = 0;
  while ((at = svg.find("<g ", at)) != std::string::npos) {
    const std::size_t tag_end = svg.find('>', at);
    const std::size_t close = svg.find("</g>", tag_end);
    ParsedGroup g;
    g.attributes = svg.substr(at, tag_end - at);
    g.label = attribute(g.attributes, "inkscape:label");
    const std::string body = svg.substr(tag_end + 1, close - tag_end - 1);
    std::size_t p = 0;
    while ((p = body.find("<path", p)) != std::string::npos) {
      const std::size_t e = body.find("/>", p);
      const std::string tag = body.substr(p, e - p);
      g.paths.push_back({attribute(tag, "d"), tag});
      p = e;
    }
    groups.push_back(std::move(g));
    at = close;
  }
  return groups;
}

// Length of an SVG path made of M, L, C and Z (curves by fine sampling).
double path_length(const std::string& d) {
  std::istringstream in(d);
  double length = 0;
  glm::dvec2 pen(0), subpath_start(0);
  char command = 0;
  auto number = [&]() {
    double v;
    in >> v;
    return v;
  };
  auto point = [&]() {
    const double x = number();
    return glm::dvec2(x, number());
  };
  while (in >> std::ws && !in.eof()) {
    const int c = in.peek();
    if (std::isalpha(c)) {
      command = char(in.get());
      if (command == 'Z') {
        length += glm::length(subpath_start - pen);
        pen = subpath_start;
        continue;
      }
    }
    if (command == 'M') {
      pen = subpath_start = point();
      command = 'L';
    } else if (command == 'L') {
      const glm::dvec2 q = point();
      length += glm::length(q - pen);
      pen = q;
    } else if (command == 'C') {
      CubicBezier b{pen, point(), point(), point()};
      glm::dvec2 last = pen;
      for (int k = 1; k <= 256; ++k) {
        const glm::dvec2 q = bezier_point(b, k / 256.0);
        length += glm::length(q - last);
        last = q;
      }
      pen = b.p3;
    } else {
      ADD_FAILURE() << "unexpected path command " << command;
      return length;
    }
  }
  return length;
}

// --- Rendering --------------------------------------------------------------------------------

bool have(const char* program) { return fs::exists(program); }

// Alpha (coverage) of a PNG file, row-major from the top.
std::vector<float> read_alpha(const fs::path& path, int& width, int& height) {
  const lw::testing::Rgba8 image = lw::testing::read_rgba8(path);
  if (!image.ok()) {
    ADD_FAILURE() << "cannot read " << path;
    return {};
  }
  width = image.width;
  height = image.height;
  std::vector<float> alpha(std::size_t(width) * std::size_t(height));
  for (std::size_t i = 0; i < alpha.size(); ++i)
    alpha[i] = image.file_channels == 4 ? float(image.data[i * 4 + 3]) / 255.0f : 1.0f - float(image.data[i * 4]) / 255.0f;
  return alpha;
}

std::vector<float> render_svg(const std::string& svg, const fs::path& folder, const std::string& name,
                              int width, int height) {
  const fs::path svg_path = folder / (name + ".svg"), png_path = folder / (name + ".png");
  lw::testing::write_file(svg_path, svg);
  const std::string command = "/usr/bin/rsvg-convert -w " + std::to_string(width) + " -h " +
                              std::to_string(height) + " '" + svg_path.string() + "' -o '" +
                              png_path.string() + "'";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  int w = 0, h = 0;
  std::vector<float> alpha = read_alpha(png_path, w, h);
  EXPECT_EQ(w, width);
  EXPECT_EQ(h, height);
  return alpha;
}



double intersection_over_union(const std::vector<float>& coverage, const std::vector<bool>& mask) {
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const bool a = coverage[i] >= 0.5f;
    both += a && mask[i];
    either += a || mask[i];
  }
  return either ? double(both) / double(either) : 1.0;
}

// Options for a canvas of the given size (designated initialisers would leave -Wextra
// complaining about the members they skip).
SvgOptions canvas(int width, int height) {
  SvgOptions o;
  o.width_px = width;
  o.height_px = height;
  return o;
}

std::vector<Stroke> test_scene() {
  std::vector<Stroke> s;
  s.push_back(make_stroke(circle({80, 80}, 50, 400), true, LineType::contour, true, 3));
  s.push_back(make_stroke(circle({220, 90}, 35, 300), true, LineType::contour, true, 3));
  s.push_back(make_stroke(square({40, 170}, 90), true, LineType::ridge, true, 2));
  s.push_back(make_stroke(square({170, 180}, 60), true, LineType::ridge, true, 2));
  s.push_back(make_stroke(random_walk({150, 150}, 300, 1.5, 7, {10, 10}, {290, 290}), false,
                          LineType::border, true, 2.5));
  s.push_back(make_stroke({{20, 280}, {280, 280}}, false, LineType::contour, false, 2));
  return s;
}

TEST(Svg, LayersAndPathsParseBackWithTheChainsLength) {
  const std::vector<Stroke> strokes = test_scene();
  SvgOptions options = canvas(300, 300);
  options.mm_per_px = 0.25;
  const std::string svg = svg_document(strokes, options);

  EXPECT_NE(svg.find("xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\""), std::string::npos);
  EXPECT_NE(svg.find("width=\"75mm\" height=\"75mm\""), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"0 0 300 300\""), std::string::npos);

  const std::vector<ParsedGroup> groups = parse_groups(svg);
  ASSERT_EQ(groups.size(), 4u);
  // Hidden layers come first (underneath), then visible in LineType order.
  EXPECT_EQ(groups[0].label, "contour hidden");
  EXPECT_EQ(groups[1].label, "contour visible");
  EXPECT_EQ(groups[2].label, "border visible");
  EXPECT_EQ(groups[3].label, "ridge visible");
  const std::size_t expected_paths[4] = {1, 2, 1, 2};
  const std::vector<std::vector<std::size_t>> members = {{5}, {0, 1}, {4}, {2, 3}};
  for (std::size_t g = 0; g < 4; ++g) {
    EXPECT_NE(groups[g].attributes.find("inkscape:groupmode=\"layer\""), std::string::npos);
    ASSERT_EQ(groups[g].paths.size(), expected_paths[g]) << groups[g].label;
    double written = 0, expected = 0, points = 0;
    for (const ParsedPath& p : groups[g].paths) written += path_length(p.d);
    for (std::size_t i : members[g]) {
      expected += polyline_length_2d(strokes[i].line);
      points += double(strokes[i].line.points.size());
    }
    // Each coordinate moves by at most 0.005 px, so each point by 0.0071 and each segment's
    // length by twice that.
    EXPECT_NEAR(written, expected, 0.0142 * points) << groups[g].label;
  }
  EXPECT_EQ(attribute(groups[0].attributes, "stroke-dasharray"), "4,6");  // 6 on, 4 off, round caps of 2
  EXPECT_EQ(attribute(groups[1].attributes, "stroke"), "#000000");
  EXPECT_EQ(attribute(groups[3].attributes, "stroke-width"), "2");
}

// The strokes with their fitted curves, as stylize makes them with --curves.
std::vector<Stroke> with_curves(std::vector<Stroke> strokes, double tolerance) {
  std::vector<std::vector<glm::dvec2>> curves = fit_stroke_curves(strokes, {.tolerance = tolerance});
  for (std::size_t i = 0; i < strokes.size(); ++i) strokes[i].curve = std::move(curves[i]);
  return strokes;
}

TEST(Svg, IsValidXml) {
  if (!have("/usr/bin/xmllint")) GTEST_SKIP() << "xmllint not installed";
  const fs::path folder = lw::testing::scratch_dir();
  SvgOptions options = canvas(300, 300);
  options.margin_mm = 5;
  options.underlay_png = std::string("\x89PNG\r\n\x1a\n", 8);
  std::vector<Stroke> strokes = with_curves(test_scene(), 0.2);
  strokes[4].widths_px.assign(strokes[4].line.points.size(), 3.0);
  write_svg(folder / "scene.svg", strokes, options);
  const std::string command = "/usr/bin/xmllint --noout '" + (folder / "scene.svg").string() + "'";
  EXPECT_EQ(std::system(command.c_str()), 0);
}

TEST(Svg, RsvgRenderingCoversTheStrokesPixels) {
  if (!have("/usr/bin/rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed";
  std::vector<Stroke> strokes = test_scene();
  strokes.pop_back();  // solid lines only: the mask knows no dashes
  for (Stroke& s : strokes) s.style.width_px = 4;
  const std::string svg = svg_document(strokes, canvas(300, 300));
  const std::vector<float> rendered = render_svg(svg, lw::testing::scratch_dir(), "scene", 300, 300);
  ASSERT_EQ(rendered.size(), 300u * 300u);
  const double iou = intersection_over_union(rendered, geometric_mask(strokes, 300, 300));
  EXPECT_GE(iou, 0.95);
  std::cout << "rsvg vs geometry IoU " << iou << "\n";
}

TEST(Svg, BezierPathsCoverWhatThePolylinesCover) {
  if (!have("/usr/bin/rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed";
  std::vector<Stroke> strokes = test_scene();
  strokes.pop_back();
  const fs::path folder = lw::testing::scratch_dir();
  const std::string curved = svg_document(with_curves(strokes, 0.25), canvas(300, 300));
  const std::vector<ParsedGroup> groups = parse_groups(curved);
  std::size_t paths = 0, curves = 0;
  for (const ParsedGroup& g : groups)
    for (const ParsedPath& p : g.paths) {
      ++paths;
      curves += p.d.find('C') != std::string::npos;
    }
  EXPECT_EQ(paths, strokes.size());
  EXPECT_EQ(curves, strokes.size());
  // Fewer bytes: a 400-point circle is a handful of curves.
  const std::string straight = svg_document(strokes, canvas(300, 300));
  EXPECT_LT(curved.size(), straight.size());
  const std::vector<float> rendered = render_svg(curved, folder, "curved", 300, 300);
  ASSERT_EQ(rendered.size(), 300u * 300u);
  EXPECT_GE(intersection_over_union(rendered, geometric_mask(strokes, 300, 300)), 0.95);
}

TEST(Svg, DashedHiddenLineHasThePatternsDutyCycle) {
  if (!have("/usr/bin/rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed";
  // 6 on / 4 off, width 2, along y = 10.5: the ink along the line is 60% of its length.
  Stroke s = make_stroke({{20, 10.5}, {420, 10.5}}, false, LineType::contour, false, 2);
  const std::string svg = svg_document({s}, canvas(440, 20));
  const std::vector<float> alpha = render_svg(svg, lw::testing::scratch_dir(), "dash", 440, 20);
  ASSERT_EQ(alpha.size(), 440u * 20u);
  // Along the centre row the pen is down 60% of the way (each dash: 4 px + two caps of 1).
  double row = 0, ink = 0;
  for (int x = 0; x < 440; ++x) row += alpha[10 * 440 + std::size_t(x)];
  for (float a : alpha) ink += a;
  EXPECT_NEAR(row / 400.0, 0.6, 0.02);
  // In area, each of the 40 dashes is a 4 x 2 rectangle and a disc of radius 1.
  const double dash_area = 40 * (4.0 * 2.0 + std::numbers::pi);
  EXPECT_NEAR(ink, dash_area, 0.03 * dash_area);
}

TEST(Svg, TaperedOutlineCoversTheIntegralOfItsWidth) {
  if (!have("/usr/bin/rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed";
  // Width growing linearly 2 -> 8 px along a 200 px line: area = mean width * length plus the
  // two half-disc caps.
  Stroke s = make_stroke({}, false, LineType::contour, true, 1);
  std::vector<double> widths;
  for (int i = 0; i <= 100; ++i) {
    s.line.points.emplace_back(20 + 2 * i, 30.5, 1.0);
    widths.push_back(2.0 + 6.0 * i / 100.0);
  }
  SvgOptions options = canvas(240, 60);
  s.widths_px = widths;
  const std::string svg = svg_document({s}, options);
  EXPECT_NE(svg.find("stroke=\"none\""), std::string::npos);
  const std::vector<float> alpha = render_svg(svg, lw::testing::scratch_dir(), "taper", 240, 60);
  ASSERT_EQ(alpha.size(), 240u * 60u);
  double ink = 0;
  for (float a : alpha) ink += a;
  const double expected = 5.0 * 200.0 + 0.5 * std::numbers::pi * (1.0 + 16.0);
  EXPECT_NEAR(ink, expected, 0.03 * expected);
}

TEST(Svg, UnderlayIsEmbeddedAsBase64Png) {
  EXPECT_EQ(base64_encode("Man"), "TWFu");
  EXPECT_EQ(base64_encode("Ma"), "TWE=");
  EXPECT_EQ(base64_encode("M"), "TQ==");
  const std::string png("\x89PNG\r\n\x1a\nabc", 11);
  SvgOptions options = canvas(300, 200);
  options.underlay_png = png;
  const std::string svg = svg_document(test_scene(), options);
  const std::size_t image = svg.find("<image ");
  ASSERT_NE(image, std::string::npos);
  EXPECT_LT(image, svg.find("contour visible"));  // underneath the lines
  EXPECT_NE(svg.find("xlink:href=\"data:image/png;base64," + base64_encode(png) + "\""), std::string::npos);
  EXPECT_NE(svg.find("width=\"300\" height=\"200\""), std::string::npos);
}

TEST(Svg, MarginWidensThePageAndTheViewBox) {
  SvgOptions options = canvas(400, 200);
  options.mm_per_px = 0.5;
  options.margin_mm = 10;
  const std::string svg = svg_document(test_scene(), options);
  EXPECT_NE(svg.find("width=\"220mm\" height=\"120mm\""), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"-20 -20 440 240\""), std::string::npos);
}

TEST(Svg, RejectsAnEmptyCanvas) {
  EXPECT_THROW(svg_document(test_scene(), {}), InputError);
}

}  // namespace
}  // namespace lw
