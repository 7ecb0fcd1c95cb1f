// Reference images of every style on a procedural scene (a sphere and a box on a floor,
// 128x128), compared with a tolerance. On failure a difference image is written beside the
// test output. To regenerate the committed references after an intended change:
//   LINEWORK_UPDATE_REFERENCES=1 ./test_shading --gtest_filter='ShadeReference*'
// and look at tests/shading/reference/*.png before committing them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "geometry/ray_scene.h"
#include "shading/shade.h"
#include "tests/shading/test_shade_scenes.h"
#include "tests/support/test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;

fs::path reference_dir() { return lw::testing::source_dir() / "tests" / "shading" / "reference"; }

bool updating_references() {
  const char* v = std::getenv("LINEWORK_UPDATE_REFERENCES");
  return v != nullptr && std::string(v) == "1";
}

// A checkerboard texture for the pixel style, written as a PNG so it goes through read_image.
fs::path write_checker_texture(const fs::path& dir) {
  Image texture(64, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const bool odd = ((x / 8) + (y / 8)) % 2 == 1;
      const float shade = 0.55f + 0.45f * float(x) / 63.0f;
      texture.at(x, y) = odd ? glm::vec4(0.9f * shade, 0.35f * shade, 0.2f, 1.0f) : glm::vec4(0.95f, 0.9f, 0.7f, 1.0f);
    }
  const fs::path path = dir / "checker.png";
  write_image(texture, path);
  return path;
}

struct ReferenceCase {
  const char* name;
  ShadeOptions options;
};

void check_reference(const ReferenceCase& c, const Mesh& mesh, const RayScene& scene) {
  const Image image = shade_image(mesh, scene, shade_test::reference_camera(128), c.options);
  const fs::path actual = testing::scratch_dir() / (std::string(c.name) + ".png");
  write_image(image, actual);
  const fs::path expected = reference_dir() / (std::string(c.name) + ".png");
  if (updating_references()) {
    fs::create_directories(reference_dir());
    fs::copy_file(actual, expected, fs::copy_options::overwrite_existing);
    return;
  }
  ASSERT_TRUE(fs::exists(expected)) << expected << " is missing; run with LINEWORK_UPDATE_REFERENCES=1";
  testing::ImageCompareOptions tolerance;
  tolerance.mean_tolerance = 1.5;
  tolerance.pixel_tolerance = 24;
  tolerance.max_bad_fraction = 0.01;
  const std::string message = testing::compare_png_files(actual, expected, tolerance);
  EXPECT_TRUE(message.empty()) << message;
}

class ShadeReference : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = shade_test::sphere_and_box();
    scene_ = std::make_unique<RayScene>(mesh_);
  }
  Mesh mesh_;
  std::unique_ptr<RayScene> scene_;
};

ShadeOptions with_style(ShadeStyle style) {
  ShadeOptions o;
  o.style = style;
  o.shadows = true;
  return o;
}

TEST_F(ShadeReference, Toon) { check_reference({"toon", with_style(ShadeStyle::toon)}, mesh_, *scene_); }

TEST_F(ShadeReference, ToonSoftThreeLevels) {
  ShadeOptions o = with_style(ShadeStyle::toon);
  o.toon.levels = 3;
  o.toon.edge_width = 0.05f;
  o.shadows = false;
  check_reference({"toon_soft3", o}, mesh_, *scene_);
}

TEST_F(ShadeReference, Gooch) { check_reference({"gooch", with_style(ShadeStyle::gooch)}, mesh_, *scene_); }

TEST_F(ShadeReference, HatchTriplanar) { check_reference({"hatch", with_style(ShadeStyle::hatch)}, mesh_, *scene_); }

TEST_F(ShadeReference, HatchUv) {
  ShadeOptions o = with_style(ShadeStyle::hatch);
  o.hatch.space = HatchSpace::uv;
  check_reference({"hatch_uv", o}, mesh_, *scene_);
}

TEST_F(ShadeReference, PixelatedToonWithPalette) {
  ShadeOptions o = with_style(ShadeStyle::toon);
  o.pixelate.block_px = 4;
  o.pixelate.mode = PixelateMode::average;
  o.pixelate.palette_colors = 8;
  check_reference({"toon_pixelated", o}, mesh_, *scene_);
}

TEST_F(ShadeReference, PixelTextured) {
  // The report's pixelation: a texture sampled at snapped texel coordinates, plus the
  // default screen-space pass of the pixel style.
  Mesh textured = mesh_;
  Material checker;
  checker.name = "checker";
  checker.diffuse_texture = write_checker_texture(testing::scratch_dir());
  textured.materials.push_back(checker);
  for (std::size_t f = 0; f < textured.triangle_count(); ++f)
    if (textured.object_ids[f] == 0) textured.material_ids[f] = std::uint32_t(textured.materials.size() - 1);
  ShadeOptions o = with_style(ShadeStyle::pixel);
  o.pixelate.block_px = 2;
  check_reference({"pixel", o}, textured, *scene_);
}

TEST_F(ShadeReference, Flat) { check_reference({"flat", with_style(ShadeStyle::flat)}, mesh_, *scene_); }

TEST_F(ShadeReference, DiffuseTransparent) {
  ShadeOptions o = with_style(ShadeStyle::diffuse);
  o.transparent = true;
  check_reference({"diffuse_transparent", o}, mesh_, *scene_);
}

}  // namespace
}  // namespace lw
