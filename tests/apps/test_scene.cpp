// Scene files: errors that name the file, line and key; what each section turns into.
#include <gtest/gtest.h>

#include "apps/scene.h"
#include "geometry/error.h"
#include "geometry/export.h"
#include "geometry/primitives.h"
#include "shading/image.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::scratch_dir;

// The message parse_scene (or plan_batch on the parsed scene) throws, or "" when none.
std::string scene_error(const std::string& text, const fs::path& file, bool plan = false) {
  try {
    const Scene scene = parse_scene(text, file);
    if (plan) plan_batch(scene, {});
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

fs::path write_box_obj(const fs::path& dir) {
  const fs::path path = dir / "box.obj";
  write_obj(path, make_box({-1, -1, -1}, {1, 1, 1}));
  return path;
}

TEST(SceneFile, SyntaxErrorNamesTheLine) {
  const fs::path dir = scratch_dir();
  // Line 4 lacks the comma after "size": the parser meets "style" where it wants , or }.
  const std::string text = "{\n  \"meshes\": [\"box.obj\"],\n  \"size\": \"64x48\"\n  \"style\": \"toon\"\n}\n";
  const std::string message = scene_error(text, dir / "scene.json");
  EXPECT_EQ(message.rfind((dir / "scene.json").string() + ":4: JSON syntax error", 0), 0u) << message;
  // Truncated text: the error is on the last line.
  const std::string truncated = scene_error("{\n  \"meshes\": [\n    \"box.obj\",\n", dir / "t.json");
  EXPECT_NE(truncated.find("t.json:3:"), std::string::npos) << truncated;
}

TEST(SceneFile, UnknownKeyNamesLineAndPathAndSuggests) {
  const fs::path dir = scratch_dir();
  write_box_obj(dir);
  const std::string text = R"({
  "meshes": ["box.obj"],
  // comments are allowed
  "lines": [
    {"types": "contour", "width": 3},
    {"types": "crease",
     "colour": "#ff0000"}
  ]
})";
  EXPECT_EQ(scene_error(text, dir / "scene.json"),
            (dir / "scene.json").string() + ":7: unknown key 'colour' in lines[1] (did you mean 'color'?)");
  // Top level: a mistyped render option.
  EXPECT_EQ(scene_error("{\"meshes\": [\"box.obj\"],\n\n \"sise\": \"64x48\"}", dir / "s.json"),
            (dir / "s.json").string() + ":3: unknown key 'sise' (did you mean 'size'?)");
  // Nothing close: no suggestion.
  EXPECT_EQ(scene_error("{\"meshes\": [\"box.obj\"], \"wobble\": 1}", dir / "s.json"),
            (dir / "s.json").string() + ":1: unknown key 'wobble'");
  // Inside a camera, with the camera's own keys.
  const std::string camera = "{\"meshes\": [\"box.obj\"],\n \"cameras\": [\n  {\"name\": \"a\",\n   \"azimut\": 30}]}";
  EXPECT_EQ(scene_error(camera, dir / "c.json"),
            (dir / "c.json").string() + ":4: unknown key 'azimut' in cameras[0] (did you mean 'azimuth'?)");
}

TEST(SceneFile, WrongTypesAndBadValuesNameLineAndKey) {
  const fs::path dir = scratch_dir();
  write_box_obj(dir);
  const fs::path file = dir / "scene.json";
  EXPECT_EQ(scene_error("{\"meshes\": [\n {\"file\": \"box.obj\",\n  \"translate\": [1, 2]}]}", file),
            file.string() + ":3: meshes[0].translate: expected a list of three numbers [x, y, z], got a list");
  EXPECT_EQ(scene_error("{\"meshes\": [\"box.obj\"],\n \"light\": {\"ambient\": \"dim\"}}", file),
            file.string() + ":2: light.ambient: expected a number, got a string");
  // Option values are checked by the render command's own parser, and still point at the key.
  const std::string samples = scene_error("{\"meshes\": [\"box.obj\"],\n\n  \"samples\": 0}", file, true);
  EXPECT_EQ(samples.rfind(file.string() + ":3: key 'samples': --samples", 0), 0u) << samples;
  const std::string size = scene_error("{\"meshes\": [\"box.obj\"],\n \"outputs\": [\n  {\"file\": \"a.png\",\n   \"size\": \"12by5\"}]}",
                                       file, true);
  EXPECT_EQ(size.rfind(file.string() + ":4: key 'size': --size 12by5", 0), 0u) << size;
  const std::string fov = scene_error("{\"meshes\": [\"box.obj\"],\n \"cameras\": {\"wide\": {\n   \"fov\": 500}}}", file, true);
  EXPECT_EQ(fov.rfind(file.string() + ":3: key 'fov'", 0), 0u) << fov;
  // A mesh file that does not exist, and an object the mesh does not have.
  EXPECT_EQ(scene_error("{\"meshes\": [\n \"nothere.obj\"]}", file),
            file.string() + ":2: meshes[0]: no such mesh file " + (dir / "nothere.obj").string());
  EXPECT_EQ(scene_error("{\"size\": 1, \"size\": 2}", file), file.string() + ":1: duplicate key 'size'");
}

TEST(SceneFile, SectionsBecomeSettings) {
  const fs::path dir = scratch_dir();
  write_box_obj(dir);
  const std::string text = R"({
  "meshes": [{"file": "box.obj", "translate": [1, 2, 3], "rotate": [0, 90, 0], "scale": 2,
              "style": "gooch", "objects": {"box": {"color": [1, 0.5, 0]}}}],
  "size": [320, 200],
  "frame_margin": 0.1,
  "light": {"direction": [0, 0, 1], "ambient": 0.3},
  "lines": [{"types": ["contour", "border"], "color": "#ff0000", "width": 4},
            {"types": "crease", "hidden": true, "dash": [3, 2]}],
  "cameras": [{"name": "side", "view": "right", "ortho": true}],
  "outputs": [{"file": "out/{camera}.png", "samples": 2}]
})";
  const Scene scene = parse_scene(text, dir / "scene.json");
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].file, dir / "box.obj");  // relative to the scene file's folder
  // translate * rotate(90 about Y) * scale 2: the point (1, 0, 0) goes to (1, 2, 3) + (0, 0, -2).
  const glm::dvec4 p = scene.meshes[0].world_from_file * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 2.0, 1e-12);
  EXPECT_NEAR(p.z, 1.0, 1e-12);
  ASSERT_EQ(scene.meshes[0].looks.size(), 2u);
  EXPECT_EQ(scene.meshes[0].looks[1].object, "box");

  fs::create_directories(dir / "out");
  const std::vector<RenderJob> jobs = plan_batch(scene, {});
  ASSERT_EQ(jobs.size(), 1u);
  const RenderSettings& s = jobs[0].settings;
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 200);
  EXPECT_EQ(s.shade.samples, 2);
  EXPECT_DOUBLE_EQ(s.camera.margin, 0.1);
  EXPECT_EQ(s.camera.view, "right");
  EXPECT_EQ(s.camera.projection, Projection::orthographic);
  EXPECT_FLOAT_EQ(s.shade.ambient, 0.3f);
  EXPECT_EQ(s.shade.light_dir, glm::vec3(0, 0, 1));
  ASSERT_EQ(s.outputs.size(), 1u);
  EXPECT_EQ(s.outputs[0], dir / "out" / "side.png");
  // Line sets: the drawn types, their styles, and hidden lines for the hidden set (the old
  // "hidden": true, now visibility hidden: QI 1 and deeper).
  EXPECT_TRUE(s.lines.extract.types.has(LineType::contour));
  EXPECT_TRUE(s.lines.extract.types.has(LineType::ridge));
  EXPECT_FALSE(s.lines.extract.types.has(LineType::intersection));
  EXPECT_EQ(s.lines.visibility.max_qi, kAllHiddenQi);
  ASSERT_EQ(s.lines.sets.size(), 2u);
  const LineSet& outline = s.lines.sets[0].set;
  EXPECT_EQ(outline.name, "contour,border visible");
  EXPECT_EQ(*outline.color, glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(*outline.width_px, 4.0);
  EXPECT_EQ(outline.qi_max, 0);
  const LineSet& hidden = s.lines.sets[1].set;
  EXPECT_TRUE(hidden.types.has(LineType::valley));
  EXPECT_EQ(hidden.qi_min, 1);
  EXPECT_EQ(*hidden.dash_px, (std::vector<double>{3, 2}));
  // The mesh's look (gooch) and the object's colour, resolved per job.
  ASSERT_EQ(s.placements.size(), 1u);
  ASSERT_EQ(s.placements[0].looks.size(), 2u);
  EXPECT_EQ(s.placements[0].looks[0].shade.style, ShadeStyle::gooch);
  EXPECT_EQ(s.placements[0].looks[1].shade.style, ShadeStyle::gooch);  // inherited from the mesh
  ASSERT_TRUE(s.placements[0].looks[1].shade.color.has_value());
  EXPECT_NEAR(s.placements[0].looks[1].shade.color->y, linear_from_srgb(0.5f), 1e-6);
}

TEST(SceneFile, ColoursAreSrgbAndChecked) {
  const glm::vec4 c = parse_scene_color("#ff8000", "here");
  EXPECT_FLOAT_EQ(c.r, 1.0f);
  EXPECT_NEAR(c.g, linear_from_srgb(128.0f / 255.0f), 1e-6);
  EXPECT_FLOAT_EQ(c.b, 0.0f);
  EXPECT_FLOAT_EQ(c.a, 1.0f);
  EXPECT_THROW(parse_scene_color("orange", "here"), InputError);
  EXPECT_THROW(parse_scene_color("#ff80zz", "here"), InputError);
}

}  // namespace
}  // namespace lw
