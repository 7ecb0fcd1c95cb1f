// Line sets (--line-set, a scene file's "lines"): each set selects types, a QI range and
// objects, draws them in its own style, and becomes its own SVG layer, PDF group and plotter pen,
// in set order. Lengths are checked against what the geometry says they must be.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

#include <glm/glm.hpp>

#include "apps/scene.h"
#include "geometry/error.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::read_file;
using lw::testing::run_linework;
using lw::testing::scratch_dir;
using lw::testing::write_file;

// --- meshes, as OBJ text with named objects ----------------------------------------------------

// A square facing +z (two triangles, its edges borders) of half side h at depth z.
std::string square(const std::string& name, double h, double z, int& vertices) {
  std::ostringstream s;
  s << "o " << name << "\n";
  for (const auto& [x, y] : {std::pair{-h, -h}, {h, -h}, {h, h}, {-h, h}}) s << "v " << x << " " << y << " " << z << "\n";
  const int v = vertices + 1;
  s << "f " << v << " " << v + 1 << " " << v + 2 << "\nf " << v << " " << v + 2 << " " << v + 3 << "\n";
  vertices += 4;
  return s.str();
}

// An axis-aligned box from lo to hi, outward-facing triangles.
std::string box(const std::string& name, glm::dvec3 lo, glm::dvec3 hi, int& vertices) {
  std::ostringstream s;
  s << "o " << name << "\n";
  for (int i = 0; i < 8; ++i)
    s << "v " << (i & 1 ? hi.x : lo.x) << " " << (i & 2 ? hi.y : lo.y) << " " << (i & 4 ? hi.z : lo.z) << "\n";
  // Corner i has bits x=1, y=2, z=4; each face's quad counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const int b = vertices + 1;
  for (const auto& q : quads)
    s << "f " << b + q[0] << " " << b + q[1] << " " << b + q[2] << "\nf " << b + q[0] << " " << b + q[2] << " "
      << b + q[3] << "\n";
  vertices += 8;
  return s.str();
}

// --- reading the SVG back ----------------------------------------------------------------------

std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos) return {};
  const std::size_t begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

// Length of a path of M, L and Z commands (what the writer makes for polylines).
double path_length(const std::string& d) {
  std::istringstream in(d);
  double length = 0;
  glm::dvec2 pen(0), start(0);
  char command = 0;
  while (in >> std::ws && !in.eof()) {
    if (std::isalpha(in.peek())) {
      command = char(in.get());
      if (command == 'Z') {
        length += glm::length(start - pen);
        pen = start;
      }
      continue;
    }
    glm::dvec2 p;
    in >> p.x >> p.y;
    if (command == 'M') pen = start = p, command = 'L';
    else length += glm::length(p - pen), pen = p;
  }
  return length;
}

struct Layer {
  std::string label, attributes;
  std::vector<std::string> paths;  // d attributes
  double length() const {
    double sum = 0;
    for (const std::string& d : paths) sum += path_length(d);
    return sum;
  }
};

// The document's layers in order (the writer's <g> are not nested).
std::vector<Layer> layers_of(const std::string& svg) {
  std::vector<Layer> layers;
  std::size_t at = 0;
  while ((at = svg.find("<g inkscape:groupmode=\"layer\"", at)) != std::string::npos) {
    const std::size_t tag_end = svg.find('>', at), close = svg.find("</g>", tag_end);
    Layer layer;
    layer.attributes = svg.substr(at, tag_end - at);
    layer.label = attribute(layer.attributes, "inkscape:label");
    const std::string body = svg.substr(tag_end, close - tag_end);
    for (std::size_t p = 0; (p = body.find("<path", p)) != std::string::npos; ++p)
      layer.paths.push_back(attribute(body.substr(p, body.find("/>", p) - p), "d"));
    layers.push_back(std::move(layer));
    at = close;
  }
  return layers;
}

double total_length(const std::vector<Layer>& layers) {
  double sum = 0;
  for (const Layer& l : layers) sum += l.length();
  return sum;
}

std::vector<std::string> labels(const std::vector<Layer>& layers) {
  std::vector<std::string> out;
  for (const Layer& l : layers) out.push_back(l.label);
  return out;
}

// Three squares, each behind the last and smaller, seen head-on: the front one's border is
// visible, the middle one's behind one surface (QI 1), the back one's behind two (QI 2).
// Orthographic, 10 units across 400 px: 40 px a unit, so the borders are 8 h * 40 px long.
fs::path nested_squares(const fs::path& dir) {
  int v = 0;
  const fs::path mesh = dir / "squares.obj";
  write_file(mesh, square("front", 3, 4, v) + square("middle", 2, 0, v) + square("back", 1, -4, v));
  return mesh;
}
const std::vector<std::string> kHeadOn = {"--eye", "0,0,20", "--target", "0,0,0", "--ortho", "10", "--size",
                                          "400x400", "--style", "none"};
constexpr double kFrontPx = 8 * 3 * 40.0, kMiddlePx = 8 * 2 * 40.0, kBackPx = 8 * 1 * 40.0;

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The issue's test: sets with different QI ranges land in their own layers, in set order (not
// QI order), each holding exactly the lines at its depth.
TEST(LineSets, QiRangesLandInTheirOwnLayersInSetOrder) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = nested_squares(dir), out = dir / "qi.svg";
  const auto result = run_linework(with({"render", mesh.string()},
                                        with(kHeadOn, {"--line-set", "name=two deep;qi=2..2;color=#c00000",
                                                       "--line-set", "name=visible;qi=0..0", "--line-set",
                                                       "name=one deep;qi=1..1;color=#0000c0", "-o", out.string()})));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::vector<Layer> layers = layers_of(read_file(out));
  ASSERT_EQ(labels(layers), (std::vector<std::string>{"two deep", "visible", "one deep"}));
  EXPECT_NEAR(layers[0].length(), kBackPx, 0.01 * kBackPx);
  EXPECT_NEAR(layers[1].length(), kFrontPx, 0.01 * kFrontPx);
  EXPECT_NEAR(layers[2].length(), kMiddlePx, 0.01 * kMiddlePx);
  // Each set's colour on its layer; unset fields take the default style (visible: black).
  EXPECT_NE(layers[0].attributes.find("stroke=\"#c00000\""), std::string::npos) << layers[0].attributes;
  EXPECT_NE(layers[1].attributes.find("stroke=\"#000000\""), std::string::npos) << layers[1].attributes;
  EXPECT_NE(layers[2].attributes.find("stroke=\"#0000c0\""), std::string::npos) << layers[2].attributes;
}

// "hidden" is every level from 1, "all" from 0; a polyline several sets select is drawn by
// each, and one no set selects is not drawn.
TEST(LineSets, VisibilityWordsAreQiRangesAndSetsOverlap) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = nested_squares(dir), out = dir / "words.svg";
  const auto result = run_linework(with({"render", mesh.string()},
                                        with(kHeadOn, {"--line-set", "name=all;visibility=all", "--line-set",
                                                       "name=hidden;visibility=hidden", "--line-set",
                                                       "name=deep;qi=2..", "-o", out.string()})));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::vector<Layer> layers = layers_of(read_file(out));
  ASSERT_EQ(labels(layers), (std::vector<std::string>{"all", "hidden", "deep"}));
  EXPECT_NEAR(layers[0].length(), kFrontPx + kMiddlePx + kBackPx, 0.01 * (kFrontPx + kMiddlePx + kBackPx));
  EXPECT_NEAR(layers[1].length(), kMiddlePx + kBackPx, 0.01 * (kMiddlePx + kBackPx));
  EXPECT_NEAR(layers[2].length(), kBackPx, 0.01 * kBackPx);
  // A set's lines do not depend on the other sets: the hidden set alone draws the same paths.
  const fs::path alone = dir / "alone.svg";
  ASSERT_EQ(run_linework(with({"render", mesh.string()}, with(kHeadOn, {"--line-set", "name=hidden;visibility=hidden",
                                                                         "-o", alone.string()})))
                .exit_code,
            0);
  const std::vector<Layer> hidden_alone = layers_of(read_file(alone));
  ASSERT_EQ(hidden_alone.size(), 1u);
  EXPECT_EQ(hidden_alone[0].paths, layers[1].paths);
  // Borders only: a set of creases selects nothing here, so it has no layer and nothing is drawn.
  const fs::path none = dir / "none.svg";
  ASSERT_EQ(run_linework(with({"render", mesh.string()}, with(kHeadOn, {"--line-set", "types=crease;visibility=all",
                                                                         "-o", none.string()})))
                .exit_code,
            0);
  EXPECT_TRUE(layers_of(read_file(none)).empty());
}

// Two boxes in one OBJ, a set per object: each layer holds only its object's lines, as long as
// the object drawn alone with the same camera.
TEST(LineSets, ObjectSetsHoldOnlyTheirObjectsLines) {
  const fs::path dir = scratch_dir();
  int v = 0;
  const std::string left = box("left", {-3, -1, -1}, {-1, 1, 1}, v);
  const std::string right = box("right", {1, -1, -1}, {3, 1, 1}, v);
  write_file(dir / "both.obj", left + right);
  v = 0;
  write_file(dir / "left.obj", box("left", {-3, -1, -1}, {-1, 1, 1}, v));
  v = 0;
  write_file(dir / "right.obj", box("right", {1, -1, -1}, {3, 1, 1}, v));
  const std::vector<std::string> camera = {"--eye", "2,4,10", "--target", "0,0,0", "--fov", "40", "--size", "400x300",
                                           "--style", "none", "--lines", "contour,crease,border"};
  const auto svg = [&](const std::string& mesh, std::vector<std::string> sets) {
    const fs::path out = dir / (mesh + std::to_string(sets.size()) + ".svg");
    std::vector<std::string> args = with({"render", (dir / mesh).string()}, camera);
    for (const std::string& s : sets) args.insert(args.end(), {"--line-set", s});
    args.insert(args.end(), {"-o", out.string()});
    const auto result = run_linework(args);
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return layers_of(read_file(out));
  };
  const std::vector<Layer> sets = svg("both.obj", {"name=R;objects=right;color=#0000ff", "name=L;objects=left"});
  ASSERT_EQ(labels(sets), (std::vector<std::string>{"R", "L"}));
  const double left_alone = total_length(svg("left.obj", {})), right_alone = total_length(svg("right.obj", {}));
  ASSERT_GT(left_alone, 500.0);
  ASSERT_GT(right_alone, 500.0);
  EXPECT_NEAR(sets[0].length(), right_alone, 0.01 * right_alone);
  EXPECT_NEAR(sets[1].length(), left_alone, 0.01 * left_alone);
  // Only its object: every point of the right set's paths lies right of the image's centre line
  // between the boxes, where the left box is not (the boxes are 2 units apart).
  for (const std::string& d : sets[0].paths) {
    double minimum = 1e9;
    std::string cleaned = d;
    for (char& c : cleaned)
      if (std::isalpha(static_cast<unsigned char>(c))) c = ' ';
    std::istringstream numbers(cleaned);
    for (double x, y; numbers >> x >> y;) minimum = std::min(minimum, x);
    EXPECT_GT(minimum, 200.0) << d;
  }
}

// A line between two objects belongs to both: where two boxes pass through each other, the
// intersection line is in the set of either box, whole.
TEST(LineSets, IntersectionLinesBelongToBothObjects) {
  const fs::path dir = scratch_dir();
  int v = 0;
  write_file(dir / "pierced.obj", box("big", {-1, -1, -1}, {1, 1, 1}, v) + box("bar", {0, -0.5, -0.5}, {2, 0.5, 0.5}, v));
  const fs::path out = dir / "pierced.svg";
  const auto result = run_linework({"render", (dir / "pierced.obj").string(), "--eye", "3,2,4", "--target", "0.5,0,0",
                                    "--size", "400x300", "--style", "none", "--line-set",
                                    "name=big;types=intersection;objects=big", "--line-set",
                                    "name=bar;types=intersection;objects=bar", "--line-set",
                                    "name=all;types=intersection", "--line-set", "name=bar edges;types=crease;objects=bar",
                                    "-o", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::vector<Layer> layers = layers_of(read_file(out));
  ASSERT_EQ(labels(layers), (std::vector<std::string>{"big", "bar", "all", "bar edges"}));
  ASSERT_GT(layers[2].length(), 100.0);
  EXPECT_NEAR(layers[0].length(), layers[2].length(), 1e-6 * layers[2].length());
  EXPECT_NEAR(layers[1].length(), layers[2].length(), 1e-6 * layers[2].length());
  // The bar's own creases: its visible edges outside the big box, none of the big box's.
  EXPECT_GT(layers[3].length(), 100.0);
  const fs::path alone = dir / "big-creases.svg";
  ASSERT_EQ(run_linework({"render", (dir / "pierced.obj").string(), "--eye", "3,2,4", "--target", "0.5,0,0", "--size",
                          "400x300", "--style", "none", "--line-set", "types=crease", "--line-set",
                          "types=crease;objects=big", "-o", alone.string()})
                .exit_code,
            0);
  const std::vector<Layer> creases = layers_of(read_file(alone));
  ASSERT_EQ(creases.size(), 2u);
  EXPECT_NEAR(creases[1].length() + layers[3].length(), creases[0].length(), 0.01 * creases[0].length());
}

// Scene files: new keys and old ones; the old "hidden": true means visibility hidden, and a set
// without a name is named by its types and range.
TEST(LineSets, SceneFileSetsWithOldAndNewKeys) {
  const fs::path dir = scratch_dir();
  nested_squares(dir);
  write_file(dir / "scene.json", R"({
  "meshes": ["squares.obj"],
  "eye": [0, 0, 20], "target": [0, 0, 0], "ortho": 10, "size": [400, 400], "style": "none",
  "lines": [
    {"types": "border", "hidden": true, "dash": [4, 3]},
    {"name": "middle only", "objects": ["middle"], "visibility": "all", "color": "#00a000", "width": 4},
    {"types": ["border"], "qi": [0, 0]},
    {"name": "back", "qi": 2}
  ],
  "outputs": ["scene.svg"]
})");
  const auto result = run_linework({"render", "--scene", (dir / "scene.json").string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::vector<Layer> layers = layers_of(read_file(dir / "scene.svg"));
  ASSERT_EQ(labels(layers), (std::vector<std::string>{"border hidden", "middle only", "border visible", "back"}));
  EXPECT_NEAR(layers[0].length(), kMiddlePx + kBackPx, 0.01 * (kMiddlePx + kBackPx));
  EXPECT_NE(layers[0].attributes.find("stroke-dasharray"), std::string::npos);
  EXPECT_NEAR(layers[1].length(), kMiddlePx, 0.01 * kMiddlePx);  // the middle square is behind the front one
  EXPECT_NE(layers[1].attributes.find("stroke=\"#00a000\" stroke-width=\"4\""), std::string::npos);
  EXPECT_NEAR(layers[2].length(), kFrontPx, 0.01 * kFrontPx);
  EXPECT_NEAR(layers[3].length(), kBackPx, 0.01 * kBackPx);
  // --line-set on the command line replaces the file's sets.
  const fs::path out = dir / "cli.svg";
  ASSERT_EQ(run_linework({"render", "--scene", (dir / "scene.json").string(), "--line-set", "name=only", "-o",
                          out.string()})
                .exit_code,
            0);
  EXPECT_EQ(labels(layers_of(read_file(out))), (std::vector<std::string>{"only"}));
}

// The plotter SVG has a pen per set, named as the set, in set order (solid: a dashed set would
// be drawn dash by dash); the PDF holds a group (form XObject) per set.
TEST(LineSets, PlotterPensAndPdfGroupsPerSet) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = nested_squares(dir);
  const fs::path plot = dir / "plot.svg", pdf = dir / "sets.pdf", plain = dir / "plain.pdf";
  const auto result = run_linework(with({"render", mesh.string()},
                                        with(kHeadOn, {"--line-set", "name=deep;qi=1..;dash=none", "--line-set", "name=top",
                                                       "--plotter", "-o", plot.string(), "-o", pdf.string()})));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::vector<Layer> pens = layers_of(read_file(plot));
  ASSERT_EQ(labels(pens), (std::vector<std::string>{"1 deep", "2 top"}));
  EXPECT_NEAR(pens[0].length(), kMiddlePx + kBackPx, 0.01 * (kMiddlePx + kBackPx));
  EXPECT_NEAR(pens[1].length(), kFrontPx, 0.01 * kFrontPx);
  ASSERT_EQ(run_linework(with({"render", mesh.string()}, with(kHeadOn, {"-o", plain.string()}))).exit_code, 0);
  const auto forms = [](const std::string& bytes) {
    std::size_t n = 0;
    for (std::size_t at = 0; (at = bytes.find("/Subtype /Form", at)) != std::string::npos; ++at) ++n;
    return n;
  };
  EXPECT_EQ(forms(read_file(pdf)), forms(read_file(plain)) + 2);
}

// Taper and width by depth per set: only that set's strokes get a width profile (written as
// filled outlines), and the plotter SVG says it leaves them out.
TEST(LineSets, TaperPerSet) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = nested_squares(dir), out = dir / "widths.svg";
  // The squares lie at different depths, so width by depth varies along nothing but between
  // them: each visible stroke still gets a profile, written as a filled outline.
  const std::vector<std::string> sets = {"--line-set", "name=plain;qi=1..1", "--line-set",
                                         "name=by depth;qi=0..0;depth-width=0.5"};
  const auto result = run_linework(with({"render", mesh.string()}, with(kHeadOn, with(sets, {"-o", out.string()}))));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string svg = read_file(out);
  ASSERT_EQ(labels(layers_of(svg)), (std::vector<std::string>{"plain", "by depth"}));
  const std::size_t second = svg.find("inkscape:label=\"by depth\"");
  EXPECT_EQ(svg.substr(0, second).find("stroke=\"none\""), std::string::npos);  // plain: stroked
  EXPECT_NE(svg.find("stroke=\"none\"", second), std::string::npos);              // by depth: filled outline
  const auto plot = run_linework(with({"render", mesh.string()},
                                      with(kHeadOn, with(sets, {"--plotter", "-o", (dir / "plot.svg").string()}))));
  ASSERT_EQ(plot.exit_code, 0) << plot.output;
  EXPECT_NE(plot.output.find("leaves out --taper and --depth-width"), std::string::npos) << plot.output;
}

// Without line sets nothing changes: the layers are per type and visibility as before.
TEST(LineSets, WithoutSetsLayersStayPerTypeAndVisibility) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = nested_squares(dir), out = dir / "default.svg";
  ASSERT_EQ(run_linework(with({"render", mesh.string()}, with(kHeadOn, {"--hidden", "-o", out.string()}))).exit_code, 0);
  const std::vector<Layer> layers = layers_of(read_file(out));
  ASSERT_EQ(labels(layers), (std::vector<std::string>{"border hidden", "border visible"}));
  EXPECT_NEAR(layers[0].length(), kMiddlePx + kBackPx, 0.01 * (kMiddlePx + kBackPx));
  EXPECT_NEAR(layers[1].length(), kFrontPx, 0.01 * kFrontPx);
}

// One set that selects everything and sets no style draws what the default draws, in the same
// order (hidden first): the PNG is byte for byte the default one, the SVG has the same paths.
TEST(LineSets, ASetOfEverythingDrawsTheDefaultDrawing) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = dir / "nut.obj";
  ASSERT_EQ(run_linework({"generate", "hex-nut", "-o", mesh.string()}).exit_code, 0);
  const auto render = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args = {"render", mesh.string(), "--size", "320x240", "--samples", "1", "-o",
                                     (dir / (name + ".png")).string(), "-o", (dir / (name + ".svg")).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto result = run_linework(args);
    EXPECT_EQ(result.exit_code, 0) << result.output;
  };
  render("default", {"--hidden"});
  render("set", {"--line-set", "name=everything;visibility=all"});
  EXPECT_EQ(read_file(dir / "set.png"), read_file(dir / "default.png"));
  const std::vector<Layer> by_type = layers_of(read_file(dir / "default.svg")), by_set = layers_of(read_file(dir / "set.svg"));
  ASSERT_EQ(by_set.size(), 1u);
  ASSERT_GE(by_type.size(), 3u);  // contour, ridge and valley at least, hidden and visible
  std::vector<std::string> paths, set_paths = by_set[0].paths;
  for (const Layer& l : by_type) paths.insert(paths.end(), l.paths.begin(), l.paths.end());
  std::sort(paths.begin(), paths.end());
  std::sort(set_paths.begin(), set_paths.end());
  EXPECT_EQ(set_paths, paths);
}

// The message parse_scene or plan_batch throws, or "" when none.
std::string scene_error(const fs::path& file, const std::string& text) {
  write_file(file, text);
  try {
    plan_batch(parse_scene(text, file), {});
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

TEST(LineSets, SceneFileMistakesNameTheLine) {
  const fs::path dir = scratch_dir();
  nested_squares(dir);
  const fs::path file = dir / "bad.json";
  const std::string head = "{\"meshes\": [\"squares.obj\"], \"outputs\": [\"x.svg\"],\n \"lines\": [\n";
  EXPECT_EQ(scene_error(file, head + "  {\"qi\": [2, 1]}]}"), file.string() + ":3: lines[0].qi: min 2 is over max 1");
  EXPECT_EQ(scene_error(file, head + "  {\"qi\": [0, 1.5]}]}"),
            file.string() + ":3: lines[0].qi[1]: a QI level is a whole number of surfaces");
  EXPECT_EQ(scene_error(file, head + "  {\"types\": \"border\"},\n  {\"visibility\": \"hiden\"}]}"),
            file.string() + ":4: lines[1].visibility: unknown visibility 'hiden' (expected visible, hidden or all); "
                            "did you mean 'hidden'?");
  EXPECT_EQ(scene_error(file, head + "  {\"visibility\": \"all\", \"qi\": 1}]}"),
            file.string() + ":3: lines[0]: give one of 'visibility', 'qi' and 'hidden' (they all choose the hidden levels)");
  EXPECT_EQ(scene_error(file, head + "  {\"objects\": []}]}"),
            file.string() + ":3: lines[0].objects: name at least one object (leave it out for every object)");
  EXPECT_EQ(scene_error(file, head + "  {\"nmae\": \"a\"}]}"),
            file.string() + ":3: unknown key 'nmae' in lines[0] (did you mean 'name'?)");
  EXPECT_EQ(scene_error(file, "{\"meshes\": [\"squares.obj\"],\n \"line-set\": [\"qi=1\"],\n \"lines\": [{}]}"),
            file.string() + ":2: line-set: give the line sets once, as \"lines\": [...] or as \"line-set\"");
  // An object the meshes lack: found when the mesh is loaded, named with those there are.
  write_file(file, head + "  {\"types\": \"border\"},\n  {\"objects\": [\"front\", \"midle\"]}]}");
  const auto result = run_linework({"render", "--scene", file.string()});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(file.string() + ":4: lines[1]: no object named 'midle' (there are: front, middle, "
                                               "back); did you mean 'middle'?"),
            std::string::npos)
      << result.output;
  EXPECT_FALSE(fs::exists(dir / "x.svg"));
}

TEST(LineSets, CommandLineMistakesExitTwoNamingTheField) {
  const fs::path dir = scratch_dir();
  const fs::path mesh = nested_squares(dir), out = dir / "x.svg";
  const std::map<std::string, std::string> cases = {
      {"qi=3..1", "--line-set 'qi=3..1': qi=3..1: min 3 is over max 1"},
      {"qi=x", "--line-set 'qi=x': qi=x: expected a number"},
      {"wdth=3", "--line-set 'wdth=3': unknown key 'wdth'; did you mean 'width'?"},
      {"visibility=al", "--line-set 'visibility=al': visibility=al: expected visible, hidden or all; did you mean 'all'?"},
      {"qi=1;visibility=all", "give visibility or qi, not both"},
      {"width=0", "--line-set 'width=0': width=0: expected a finite number"},
      {"types=contour,bogus", "unknown type 'bogus'"},
      {"color=red", "--line-set 'color=red': color: bad colour 'red'"},
      {"name", "'name': expected key=value"},
      {"name=a;name=b", "'name' is given twice"},
      {"objects=frnt", "--line-set 'objects=frnt': no object named 'frnt' (there are: front, middle, back); did you mean 'front'?"},
  };
  for (const auto& [value, message] : cases) {
    const auto result = run_linework(with({"render", mesh.string()}, with(kHeadOn, {"--line-set", value, "-o", out.string()})));
    EXPECT_EQ(result.exit_code, 2) << value << ": " << result.output;
    EXPECT_NE(result.output.find(message), std::string::npos) << value << ": " << result.output;
    EXPECT_FALSE(fs::exists(out)) << value;
  }
}

// parse_line_set's fields, as the settings get them.
TEST(LineSets, CommandLineSyntax) {
  const LineSetRequest r = parse_line_set("name=outline;types=contour,border;qi=1..2;objects=a,b;color=#000;width=3;"
                                          "dash=4,2;taper=5;depth-width=0.5");
  EXPECT_EQ(r.set.name, "outline");
  EXPECT_TRUE(r.types_given);
  EXPECT_TRUE(r.set.types.has(LineType::contour) && r.set.types.has(LineType::border));
  EXPECT_FALSE(r.set.types.has(LineType::ridge));
  EXPECT_EQ(r.set.qi_min, 1);
  EXPECT_EQ(r.set.qi_max, 2);
  EXPECT_EQ(r.objects, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(*r.set.color, glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(*r.set.width_px, 3.0);
  EXPECT_EQ(*r.set.dash_px, (std::vector<double>{4, 2}));
  EXPECT_EQ(*r.set.taper_px, 5.0);
  EXPECT_EQ(*r.set.far_factor, 0.5);
  // Defaults: every drawn type, visible, every object, the table's style, a name from both.
  const LineSetRequest d = parse_line_set("");
  EXPECT_FALSE(d.types_given);
  EXPECT_EQ(d.set.qi_min, 0);
  EXPECT_EQ(d.set.qi_max, 0);
  EXPECT_TRUE(d.objects.empty());
  EXPECT_FALSE(d.set.color || d.set.width_px || d.set.dash_px);
  EXPECT_EQ(d.set.name, "lines visible");
  EXPECT_EQ(parse_line_set("types=crease;visibility=hidden").set.name, "crease hidden");
  EXPECT_EQ(parse_line_set("qi=1..").set.qi_max, kAllHiddenQi);
  EXPECT_EQ(parse_line_set("qi=2").set.name, "lines qi 2..2");
  EXPECT_TRUE(parse_line_set("dash=none").set.dash_px->empty());
  // Settings: the drawn types are the sets' (--lines' own for a set naming none), and QI is
  // counted over the sets' ranges.
  const fs::path mesh = nested_squares(scratch_dir());
  const RenderSettings s = parse_render_arguments({mesh.string(), "--lines", "contour", "--line-set", "types=crease;qi=0..3",
                                                   "--line-set", "qi=1..2"});
  EXPECT_TRUE(s.lines.extract.types.has(LineType::contour));
  EXPECT_TRUE(s.lines.extract.types.has(LineType::ridge));
  EXPECT_FALSE(s.lines.extract.types.has(LineType::border));
  EXPECT_EQ(s.lines.visibility.min_qi, 0);
  EXPECT_EQ(s.lines.visibility.max_qi, 3);
  ASSERT_EQ(s.lines.sets.size(), 2u);
}

}  // namespace
}  // namespace lw
