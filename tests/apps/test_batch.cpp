// Batches: cameras x outputs, per-object looks in the right pixels, turntables at one distance,
// slices that cover a batch exactly once, and the command line beating the scene file.
#include <gtest/gtest.h>


#include <algorithm>
#include <set>

#include "apps/scene.h"
#include "geometry/error.h"
#include "geometry/export.h"
#include "geometry/primitives.h"
#include "shading/image.h"
#include "shading/shade.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::run_linework;
using lw::testing::scratch_dir;
using lw::testing::write_file;

// Two boxes, objects "left" (x in [-2, -0.5]) and "right" (x in [0.5, 2]), in one OBJ.
fs::path write_two_boxes(const fs::path& dir) {
  Mesh left = make_box({-2.0, -0.75, -0.75}, {-0.5, 0.75, 0.75});
  set_single_object(left, "left", {0.8f, 0.8f, 0.8f});
  Mesh right = make_box({0.5, -0.75, -0.75}, {2.0, 0.75, 0.75});
  set_single_object(right, "right", {0.8f, 0.8f, 0.8f});
  append_mesh(left, right);
  const fs::path path = dir / "two.obj";
  write_obj(path, left);
  return path;
}

// The stored RGB of one pixel of a drawing.
glm::ivec3 rgb_at(const lw::testing::Rgba8& image, int x, int y) {
  const unsigned char* p = image.at(x, y);
  return {p[0], p[1], p[2]};
}

std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
  return names;
}

TEST(Batch, TwoCamerasTimesTwoOutputsWriteFourFilesOfTheirSizes) {
  const fs::path dir = scratch_dir();
  write_two_boxes(dir);
  write_file(dir / "scene.json", R"({
  "meshes": ["two.obj"],
  "samples": 1,
  "cameras": [{"name": "front", "view": "front"}, {"name": "top", "view": "top", "ortho": true}],
  "outputs": [{"file": "{camera}-small.png", "size": [120, 90]},
              {"file": "{camera}-wide.png", "size": "200x100", "style": "flat"}]
})");
  const auto result = run_linework({"render", "--scene", (dir / "scene.json").string(), "--quiet"});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(files_in(dir), (std::set<std::string>{"scene.json", "two.obj", "two.mtl", "front-small.png", "front-wide.png",
                                                  "top-small.png", "top-wide.png"}));
  for (const char* name : {"front-small.png", "top-small.png"}) {
    const lw::testing::Rgba8 image = lw::testing::read_rgba8(dir / name);
    EXPECT_EQ(image.width, 120) << name;
    EXPECT_EQ(image.height, 90) << name;
  }
  for (const char* name : {"front-wide.png", "top-wide.png"}) {
    const lw::testing::Rgba8 image = lw::testing::read_rgba8(dir / name);
    EXPECT_EQ(image.width, 200) << name;
    EXPECT_EQ(image.height, 100) << name;
  }
}

TEST(Batch, PerObjectLooksShowInTheirPixels) {
  const fs::path dir = scratch_dir();
  write_two_boxes(dir);
  // Front view, orthographic: each box shows one face, normal +Z (towards the camera). The light
  // makes n.l = 0.5 there, so toon with 4 levels is band 2 of 3 and no highlight.
  write_file(dir / "scene.json", R"({
  "meshes": [{"file": "two.obj",
              "objects": {"left": {"style": "toon", "color": "#00ff00"},
                          "right": {"style": "flat", "color": "#ff8000"}}}],
  "style": "gooch",
  "view": "front", "ortho": true, "size": [200, 100], "samples": 1, "lines": "none",
  "light": {"direction": [0, 0.8660254, 0.5], "ambient": 0.2},
  "outputs": ["looks.png"]
})");
  const Scene scene = read_scene(dir / "scene.json");
  const std::vector<RenderJob> jobs = plan_batch(scene, {});
  ASSERT_EQ(jobs.size(), 1u);
  ASSERT_EQ(run_batch(jobs, 0, 1, false), 1u);
  const lw::testing::Rgba8 image = lw::testing::read_rgba8(dir / "looks.png");
  ASSERT_EQ(image.width, 200);

  // Where the face centres land, from the job's own camera.
  const Mesh mesh = load_meshes(jobs[0].settings);
  const Camera camera = make_camera(jobs[0].settings.camera, mesh, 200, 100);
  const ImagePoint left = project(camera, {-1.25, 0.0, 0.75});
  const ImagePoint right = project(camera, {1.25, 0.0, 0.75});
  ASSERT_LT(left.x, 100.0);
  ASSERT_GT(right.x, 100.0);

  const glm::vec3 n(0, 0, 1), v(0, 0, 1), l = glm::normalize(glm::vec3(0, 0.8660254f, 0.5f));
  const glm::vec3 toon = toon_color({0, 1, 0}, n, l, v, 1.0f, 0.2f, ToonParams{});
  const int toon_green = int(std::lround(srgb_from_linear(toon.g) * 255.0f));
  EXPECT_EQ(toon_green, 222);  // 0.2 + 0.8 * 2/3 = 0.7333 linear, sRGB 0.872
  const glm::ivec3 l_px = rgb_at(image, int(left.x), int(left.y)), r_px = rgb_at(image, int(right.x), int(right.y));
  EXPECT_LE(l_px.r, 1);
  EXPECT_NEAR(l_px.g, toon_green, 1);
  EXPECT_LE(l_px.b, 1);
  EXPECT_EQ(r_px, glm::ivec3(255, 128, 0));
  // The background between them is paper white.
  EXPECT_EQ(rgb_at(image, 100, int(left.y)), glm::ivec3(255, 255, 255));
}

TEST(Batch, OutputLooksApplyToTheirFilesOnly) {
  const fs::path dir = scratch_dir();
  write_two_boxes(dir);
  write_file(dir / "scene.json", R"({
  "meshes": ["two.obj"], "style": "flat", "view": "front", "ortho": true, "size": [200, 100], "samples": 1,
  "lines": "none", "objects": {"left": {"color": "#0000ff"}},
  "outputs": ["plain.png",
              {"file": "mixed.png",
               "objects": {"right": {"color": "#ff8000"}}}]
})");
  const std::vector<RenderJob> jobs = plan_batch(read_scene(dir / "scene.json"), {});
  ASSERT_EQ(jobs.size(), 2u);
  ASSERT_EQ(run_batch(jobs, 0, 1, false), 2u);
  const Mesh mesh = load_meshes(jobs[0].settings);
  const Camera camera = make_camera(jobs[0].settings.camera, mesh, 200, 100);
  const ImagePoint left = project(camera, {-1.25, 0.0, 0.75}), right = project(camera, {1.25, 0.0, 0.75});
  const lw::testing::Rgba8 plain = lw::testing::read_rgba8(dir / "plain.png"), mixed = lw::testing::read_rgba8(dir / "mixed.png");
  // The scene-wide look is in both; the output's own only in its file. The material colour
  // (0.8 linear) is sRGB 231.
  EXPECT_EQ(rgb_at(plain, int(left.x), int(left.y)), glm::ivec3(0, 0, 255));
  EXPECT_EQ(rgb_at(mixed, int(left.x), int(left.y)), glm::ivec3(0, 0, 255));
  EXPECT_EQ(rgb_at(plain, int(right.x), int(right.y)), glm::ivec3(231, 231, 231));
  EXPECT_EQ(rgb_at(mixed, int(right.x), int(right.y)), glm::ivec3(255, 128, 0));
  // An object no mesh has is named with its line, before anything is written.
  write_file(dir / "bad.json", "{\"meshes\": [\"two.obj\"], \"outputs\": [\"bad.png\"],\n \"objects\": {\n  \"middle\": {\"color\": \"#ffffff\"}}}");
  const auto result = run_linework({"render", "--scene", (dir / "bad.json").string(), "--quiet"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find("bad.json:3: objects.middle: no mesh has an object named 'middle'"), std::string::npos)
      << result.output;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

TEST(Batch, CommandLineOverridesTheSceneFile) {
  const fs::path dir = scratch_dir();
  write_two_boxes(dir);
  write_file(dir / "scene.json", R"({
  "meshes": ["two.obj"], "samples": 1, "size": [320, 240], "style": "toon",
  "outputs": [{"file": "a-{style}.png", "size": [300, 200]}]
})");
  const auto result = run_linework({"render", "--scene", (dir / "scene.json").string(), "--size", "90x60", "--style",
                                    "flat", "--quiet"});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const lw::testing::Rgba8 image = lw::testing::read_rgba8(dir / "a-flat.png");
  EXPECT_EQ(image.width, 90);
  EXPECT_EQ(image.height, 60);
  EXPECT_FALSE(fs::exists(dir / "a-toon.png"));
  // -o replaces the scene's outputs (relative to the working folder, as for a plain render).
  const auto o = run_linework({"render", "--scene", (dir / "scene.json").string(), "--width", "50", "-o",
                               (dir / "o-{camera}.png").string(), "--quiet"});
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const lw::testing::Rgba8 small = lw::testing::read_rgba8(dir / "o-default.png");
  EXPECT_EQ(small.width, 50);
  EXPECT_EQ(small.height, 38);  // --width alone keeps the default 4:3 aspect, as on the command line
}

TEST(Batch, NearerLayersWinWholeGroups) {
  const fs::path dir = scratch_dir();
  write_two_boxes(dir);
  const Scene scene = parse_scene(R"({
  "meshes": ["two.obj"], "ortho": true, "azimuth": 10, "elevation": 5, "page": "A5", "samples": 3,
  "cameras": [{"name": "a"}, {"name": "b", "view": "top", "ortho": false}],
  "outputs": [{"file": "{camera}-page.png"}, {"file": "{camera}-px.png", "width": 300, "samples": 1}]
})",
                                  dir / "scene.json");
  const std::vector<RenderJob> jobs = plan_batch(scene, {});
  ASSERT_EQ(jobs.size(), 4u);
  const RenderSettings& a_page = jobs[0].settings;
  EXPECT_EQ(a_page.camera.projection, Projection::orthographic);
  EXPECT_EQ(a_page.camera.azimuth_degrees, 10.0);
  EXPECT_EQ(a_page.output.page, "A5");
  EXPECT_EQ(a_page.shade.samples, 3);
  const RenderSettings& a_px = jobs[1].settings;
  EXPECT_EQ(a_px.output.page, "");  // "width" replaces the scene's page
  EXPECT_EQ(a_px.width, 300);
  EXPECT_EQ(a_px.height, 225);
  EXPECT_EQ(a_px.shade.samples, 1);
  const RenderSettings& b_page = jobs[2].settings;
  EXPECT_EQ(b_page.camera.projection, Projection::perspective);  // "ortho": false beats the scene's
  EXPECT_EQ(b_page.camera.view, "top");
  EXPECT_FALSE(b_page.camera.azimuth_degrees.has_value());        // "view" replaces the angles
  EXPECT_FALSE(b_page.camera.elevation_degrees.has_value());
}

TEST(Batch, SlicedJobsCoverATurntableExactlyOnce) {
  const fs::path dir = scratch_dir();
  write_two_boxes(dir);
  write_file(dir / "scene.json", R"({"meshes": ["two.obj"], "samples": 1, "size": [48, 32], "lines": "contour",
                                     "outputs": ["frames/spin-{frame:04d}.png"]})");
  fs::create_directories(dir / "frames");
  std::set<std::string> all;
  std::size_t written = 0;
  for (int k = 0; k < 3; ++k) {
    const std::set<std::string> before = files_in(dir / "frames");
    const auto result = run_linework({"render", "--scene", (dir / "scene.json").string(), "--turntable", "7", "--jobs",
                                      "3", "--job", std::to_string(k), "--quiet"});
    ASSERT_EQ(result.exit_code, 0) << result.output;
    const std::set<std::string> after = files_in(dir / "frames");
    std::set<std::string> fresh;
    std::set_difference(after.begin(), after.end(), before.begin(), before.end(), std::inserter(fresh, fresh.end()));
    // Job k renders frames k, k+3, k+6 (those below 7), and writes nothing else.
    std::set<std::string> expected;
    for (int f = k; f < 7; f += 3) expected.insert("spin-000" + std::to_string(f) + ".png");
    EXPECT_EQ(fresh, expected) << "job " << k;
    written += fresh.size();
    all.insert(fresh.begin(), fresh.end());
  }
  EXPECT_EQ(written, 7u);
  EXPECT_EQ(all.size(), 7u);
  // --list-jobs shows the same slice without rendering.
  const auto list = run_linework({"render", "--scene", (dir / "scene.json").string(), "--turntable", "7", "--jobs", "3",
                                  "--job", "1", "--list-jobs"});
  ASSERT_EQ(list.exit_code, 0) << list.output;
  EXPECT_EQ(std::count(list.output.begin(), list.output.end(), '\n'), 2);
  EXPECT_NE(list.output.find("spin-0004.png"), std::string::npos) << list.output;
  // A slice out of range is refused.
  const auto bad = run_linework({"render", "--scene", (dir / "scene.json").string(), "--jobs", "3", "--job", "3"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--job 3"), std::string::npos) << bad.output;
}

TEST(Batch, SlicesPartitionAnyBatch) {
  for (int jobs = 1; jobs <= 5; ++jobs)
    for (std::size_t i = 0; i < 23; ++i) {
      int owners = 0;
      for (int k = 0; k < jobs; ++k) owners += in_slice(i, k, jobs) ? 1 : 0;
      EXPECT_EQ(owners, 1);
    }
  EXPECT_THROW(check_slice(3, 3), InputError);
  EXPECT_THROW(check_slice(-1, 3), InputError);
  EXPECT_THROW(check_slice(0, 0), InputError);
}

TEST(Batch, TurntableKeepsOneDistanceThatFitsEveryFrame) {
  // A cube of half-size 1 turned in 8 steps of 45 degrees at elevation 0: the 45-degree frames
  // need the most room (corners at |x| = sqrt 2, z = 0), so every frame stands at
  // sqrt(2) / (tan(15 deg) * 0.9) from the centre (fov 30, margin 0.05, square image).
  const Mesh cube = make_box({-1, -1, -1}, {1, 1, 1});
  CameraSettings base;
  base.azimuth_degrees = 0;
  base.elevation_degrees = 0;
  const std::vector<CameraSettings> frames = turntable_cameras(base, cube, 100, 100, 8);
  ASSERT_EQ(frames.size(), 8u);
  const double expected = std::sqrt(2.0) / (std::tan(15.0 * 3.14159265358979323846 / 180.0) * 0.9);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    ASSERT_TRUE(frames[f].eye && frames[f].target);
    EXPECT_NEAR(glm::length(*frames[f].eye - *frames[f].target), expected, 1e-9) << f;
    EXPECT_NEAR(frames[f].eye->y, 0.0, 1e-9);
    const double azimuth = std::atan2(frames[f].eye->x, frames[f].eye->z) * 180.0 / 3.14159265358979323846;
    EXPECT_NEAR(std::remainder(azimuth - 45.0 * double(f), 360.0), 0.0, 1e-9) << f;
    // Every corner is inside the image, within the margin.
    const Camera camera = make_camera(frames[f], cube, 100, 100);
    for (const glm::vec3& p : cube.positions) {
      const ImagePoint q = project(camera, glm::dvec3(p));
      EXPECT_GE(q.x, 5.0 - 1e-6);
      EXPECT_LE(q.x, 95.0 + 1e-6);
      EXPECT_GE(q.y, 5.0 - 1e-6);
      EXPECT_LE(q.y, 95.0 + 1e-6);
    }
  }
  // Orthographic: one view height for all frames, the widest silhouette's (2 sqrt 2 / 0.9).
  base.projection = Projection::orthographic;
  for (const CameraSettings& c : turntable_cameras(base, cube, 100, 100, 8))
    EXPECT_NEAR(c.ortho_height, 2.0 * std::sqrt(2.0) / 0.9, 1e-6);
}

TEST(Batch, PatternsAndCollisions) {
  EXPECT_EQ(expand_pattern("{camera}-{frame:04d}-{style}.png", "front", 7, "toon"), "front-0007-toon.png");
  EXPECT_EQ(expand_pattern("f{frame}.svg", "a", 12, "none"), "f12.svg");
  EXPECT_EQ(expand_pattern("f{frame:02d}.svg", "a", 123, "none"), "f123.svg");
  EXPECT_THROW(expand_pattern("{colour}.png", "a", 0, "toon"), InputError);
  EXPECT_THROW(expand_pattern("{camera.png", "a", 0, "toon"), InputError);

  const fs::path dir = scratch_dir();
  write_two_boxes(dir);
  // Two cameras writing one file name: refused before any rendering, naming the file.
  const Scene scene = parse_scene(R"({"meshes": ["two.obj"], "cameras": {"a": {"view": "front"}, "b": {"view": "top"}},
                                      "outputs": ["same.png"]})",
                                  dir / "scene.json");
  try {
    plan_batch(scene, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("same.png"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(files_in(dir) == (std::set<std::string>{"two.obj", "two.mtl"}));
  // Output styles multiply the jobs: cameras x frames x outputs x styles, in that order.
  const Scene styles = parse_scene(R"({"meshes": ["two.obj"], "cameras": {"a": {}, "b": {"view": "top"}},
                                       "outputs": [{"file": "{camera}-{style}.png", "style": ["toon", "hatch", "none"]}]})",
                                   dir / "scene.json");
  const std::vector<RenderJob> jobs = plan_batch(styles, {});
  ASSERT_EQ(jobs.size(), 6u);
  EXPECT_EQ(jobs[0].settings.outputs[0], dir / "a-toon.png");
  EXPECT_EQ(jobs[2].settings.outputs[0], dir / "a-none.png");
  EXPECT_FALSE(jobs[2].settings.shading);
  EXPECT_EQ(jobs[4].settings.outputs[0], dir / "b-hatch.png");
  EXPECT_EQ(jobs[4].settings.shade.style, ShadeStyle::hatch);
}

}  // namespace
}  // namespace lw
