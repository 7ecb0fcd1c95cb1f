// Cameras from files and Blender-like lenses: a glTF camera (glTF 2.0: yfov, aspectRatio,
// xmag/ymag, node transforms) must give the drawing of the equivalent --eye/--target/--fov,
// and --focal-length/--sensor the field of view Blender's sensor fit "auto" gives.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>

#include <glm/gtc/quaternion.hpp>

#include "apps/pipeline.h"
#include "geometry/camera.h"
#include "geometry/import.h"
#include "geometry/primitives.h"
#include "lines/svg.h"
#include "test_support.h"

namespace lw {
namespace {

namespace fs = std::filesystem;
using lw::testing::read_file;
using lw::testing::run_linework;
using lw::testing::scratch_dir;
using lw::testing::svg_drawing;
using lw::testing::write_file;
using Json = nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

struct TestCamera {
  std::string node_name, camera_name;
  Json lens;                         // {"type": ..., "perspective"/"orthographic": {...}}
  Json node_transform;               // translation/rotation/scale or matrix of the camera node
  Json parent_transform = nullptr;   // a parent node's transform, or none
};

Json quaternion(const glm::dquat& q) { return Json::array({q.x, q.y, q.z, q.w}); }

// The rotation of a camera at eye looking at target with up, as a glTF quaternion.
glm::dquat look_rotation(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up) {
  const Camera c = look_at(eye, target, up, Camera{});
  return glm::quat_cast(glm::dmat3(c.world_from_camera));
}

// A .gltf with the mesh (one node, buffer embedded as a data: URI) and the cameras.
void write_gltf(const fs::path& path, const Mesh& mesh, const std::vector<TestCamera>& cameras) {
  std::string buffer(reinterpret_cast<const char*>(mesh.positions.data()), mesh.positions.size() * 12);
  const std::size_t index_offset = buffer.size();
  buffer.append(reinterpret_cast<const char*>(mesh.triangles.data()), mesh.triangles.size() * 12);
  const Bounds3 b = mesh_bounds(mesh);
  Json doc = {
      {"asset", {{"version", "2.0"}}},
      {"buffers", {{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + base64_encode(buffer)}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", index_offset}},
        {{"buffer", 0}, {"byteOffset", index_offset}, {"byteLength", buffer.size() - index_offset}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", mesh.positions.size()}, {"type", "VEC3"},
         {"min", {b.lo.x, b.lo.y, b.lo.z}}, {"max", {b.hi.x, b.hi.y, b.hi.z}}},
        {{"bufferView", 1}, {"componentType", 5125}, {"count", 3 * mesh.triangles.size()}, {"type", "SCALAR"}}}},
      {"meshes", {{{"name", "shape"}, {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
      {"nodes", {{{"name", "shape"}, {"mesh", 0}}}},
      {"cameras", Json::array()},
  };
  Json roots = {0};
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const TestCamera& c = cameras[i];
    Json lens = c.lens;
    if (!c.camera_name.empty()) lens["name"] = c.camera_name;
    doc["cameras"].push_back(lens);
    Json node = c.node_transform;
    node["camera"] = i;
    if (!c.node_name.empty()) node["name"] = c.node_name;
    doc["nodes"].push_back(node);
    const std::size_t camera_node = doc["nodes"].size() - 1;
    if (c.parent_transform.is_null()) {
      roots.push_back(camera_node);
    } else {
      Json parent = c.parent_transform;
      parent["children"] = {camera_node};
      doc["nodes"].push_back(parent);
      roots.push_back(doc["nodes"].size() - 1);
    }
  }
  doc["scenes"] = {{{"nodes", roots}}};
  doc["scene"] = 0;
  write_file(path, doc.dump(1));
}

Mesh shapes() {
  Mesh mesh = make_box({-1, -1, -1}, {1, 1, 1});
  append_mesh(mesh, make_uv_sphere({2.2, 0, 0}, 0.8, 24, 12));
  return mesh;
}

const std::vector<std::string> kDrawing = {"--size", "240x180", "--style", "none", "--quiet"};

std::string render_svg(const fs::path& out, std::vector<std::string> a) {
  a.insert(a.end(), kDrawing.begin(), kDrawing.end());
  a.push_back("-o");
  a.push_back(out.string());
  a.insert(a.begin(), "render");
  const auto run = run_linework(a);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  return svg_drawing(read_file(out));
}

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

const glm::dvec3 kEye{3.0, 2.0, 5.0}, kTarget{0.5, 0.0, 0.0}, kUp{0.0, 1.0, 0.0};

TEST(FileCameras, GltfPerspectiveCameraIsTheEquivalentEyeTargetFov) {
  const fs::path dir = scratch_dir();
  const fs::path gltf = dir / "scene.gltf";
  const double yfov = 35.0 * kPi / 180.0;
  write_gltf(gltf, shapes(),
             {{"Camera", "CameraLens", {{"type", "perspective"}, {"perspective", {{"yfov", yfov}, {"aspectRatio", 4.0 / 3.0}, {"znear", 0.1}}}},
               {{"translation", {kEye.x, kEye.y, kEye.z}}, {"rotation", quaternion(look_rotation(kEye, kTarget, kUp))}}}});
  const Mesh loaded = load_mesh(gltf);
  ASSERT_EQ(loaded.cameras.size(), 1u);
  EXPECT_EQ(loaded.cameras[0].name, "Camera");
  EXPECT_EQ(loaded.cameras[0].camera_name, "CameraLens");
  EXPECT_NEAR(loaded.cameras[0].yfov_degrees, 35.0, 1e-9);
  EXPECT_NEAR(loaded.cameras[0].aspect, 4.0 / 3.0, 1e-12);
  const std::string from_file = render_svg(dir / "file.svg", {gltf.string()});
  const std::string by_hand = render_svg(dir / "hand.svg", {gltf.string(), "--eye", "3,2,5", "--target", "0.5,0,0", "--fov", "35"});
  EXPECT_NE(from_file.find("<path"), std::string::npos);
  EXPECT_EQ(from_file, by_hand);
  // The default auto-framed iso view is another drawing: the file's camera really was used.
  const std::string iso = render_svg(dir / "iso.svg", {gltf.string(), "--view", "iso"});
  EXPECT_NE(iso, from_file);
}

// A camera under a parent that moves and scales it: the world pose is parent * child, the scale
// dropped (a lens does not grow with its node).
TEST(FileCameras, NodeTransformsArePlacedAndScaleIsDropped) {
  const fs::path dir = scratch_dir();
  const fs::path gltf = dir / "scene.gltf";
  const glm::dvec3 parent_t{1.0, 0.0, 0.0};
  const glm::dvec3 local = (kEye - parent_t) / 2.0;
  write_gltf(gltf, shapes(),
             {{"Child", "", {{"type", "perspective"}, {"perspective", {{"yfov", 35.0 * kPi / 180.0}}}},
               {{"translation", {local.x, local.y, local.z}}, {"rotation", quaternion(look_rotation(kEye, kTarget, kUp))}},
               {{"translation", {parent_t.x, parent_t.y, parent_t.z}}, {"scale", {2.0, 2.0, 2.0}}}}});
  const Mesh loaded = load_mesh(gltf);
  ASSERT_EQ(loaded.cameras.size(), 1u);
  const glm::dmat4& m = loaded.cameras[0].world_from_camera;
  EXPECT_NEAR(glm::distance(glm::dvec3(m[3]), kEye), 0.0, 1e-6);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(glm::length(glm::dvec3(m[c])), 1.0, 1e-12);
  const std::string from_file = render_svg(dir / "file.svg", {gltf.string()});
  const std::string by_hand = render_svg(dir / "hand.svg", {gltf.string(), "--eye", "3,2,5", "--target", "0.5,0,0", "--fov", "35"});
  EXPECT_EQ(from_file, by_hand);
}

// Orthographic: ymag is half the view height (glTF 2.0), so --ortho 2*ymag.
TEST(FileCameras, GltfOrthographicCameraIsTheEquivalentOrtho) {
  const fs::path dir = scratch_dir();
  const fs::path gltf = dir / "scene.gltf";
  // A matrix this time (column-major), the camera's rotation and translation.
  const Camera c = look_at(kEye, kTarget, kUp, Camera{});
  Json matrix = Json::array();
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) matrix.push_back(c.world_from_camera[col][row]);
  write_gltf(gltf, shapes(),
             {{"Perspective", "", {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}}}},
               {{"translation", {0.0, 0.0, 9.0}}}},
              {"Top", "TopLens", {{"type", "orthographic"}, {"orthographic", {{"xmag", 2.4}, {"ymag", 1.8}, {"znear", 0.01}, {"zfar", 100.0}}}},
               {{"matrix", matrix}}}});
  const Mesh loaded = load_mesh(gltf);
  ASSERT_EQ(loaded.cameras.size(), 2u);
  EXPECT_TRUE(loaded.cameras[1].orthographic);
  EXPECT_DOUBLE_EQ(loaded.cameras[1].ortho_height, 3.6);
  EXPECT_DOUBLE_EQ(loaded.cameras[1].aspect, 2.4 / 1.8);
  // By the node's name and by the camera's own name.
  const std::string by_node = render_svg(dir / "node.svg", {gltf.string(), "--camera", "Top"});
  const std::string by_lens = render_svg(dir / "lens.svg", {gltf.string(), "--camera", "TopLens"});
  const std::string by_hand = render_svg(dir / "hand.svg", {gltf.string(), "--eye", "3,2,5", "--target", "0.5,0,0", "--ortho", "3.6"});
  EXPECT_EQ(by_node, by_hand);
  EXPECT_EQ(by_lens, by_hand);
  // A wrong name is refused with the names there are.
  const auto wrong = run_linework({"render", gltf.string(), "--camera", "Tpo", "-o", (dir / "x.svg").string(), "--quiet"});
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.output.find("--camera Tpo: no camera of that name (there are: Perspective, Top); did you mean 'Top'?"),
            std::string::npos)
      << wrong.output;
  EXPECT_FALSE(fs::exists(dir / "x.svg"));
}

// Explicit options override the file: a lens option its lens only, a pose option its pose only.
TEST(FileCameras, CommandLineOptionsOverrideTheFileCamera) {
  const fs::path dir = scratch_dir();
  const fs::path gltf = dir / "scene.gltf";
  write_gltf(gltf, shapes(),
             {{"Camera", "", {{"type", "perspective"}, {"perspective", {{"yfov", 35.0 * kPi / 180.0}}}},
               {{"translation", {kEye.x, kEye.y, kEye.z}}, {"rotation", quaternion(look_rotation(kEye, kTarget, kUp))}}}});
  EXPECT_EQ(render_svg(dir / "a.svg", {gltf.string(), "--fov", "20"}),
            render_svg(dir / "b.svg", {gltf.string(), "--eye", "3,2,5", "--target", "0.5,0,0", "--fov", "20"}));
  EXPECT_EQ(render_svg(dir / "c.svg", {gltf.string(), "--view", "front"}),
            render_svg(dir / "d.svg", {gltf.string(), "--view", "front", "--fov", "35"}));
}

// A lens glTF does not allow, or a node that scales to nothing, leaves the camera out with a
// warning naming it; the mesh is still drawn (by the default view).
TEST(FileCameras, BrokenCamerasAreLeftOut) {
  const fs::path dir = scratch_dir();
  const fs::path gltf = dir / "scene.gltf";
  write_gltf(gltf, shapes(),
             {{"Flat", "", {{"type", "perspective"}, {"perspective", {{"yfov", 0.6}}}},
               {{"translation", {1.0, 2.0, 3.0}}}, {{"scale", {0.0, 0.0, 0.0}}}},
              {"Wide", "", {{"type", "perspective"}, {"perspective", {{"yfov", 4.0}}}}, {{"translation", {0.0, 0.0, 9.0}}}},
              {"Thin", "", {{"type", "orthographic"}, {"orthographic", {{"xmag", 0.0}, {"ymag", 1.0}}}}, Json::object()}});
  const auto run = run_linework({"render", gltf.string(), "--size", "240x180", "--style", "none", "--quiet", "-o", (dir / "a.svg").string()});
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("node transform is degenerate; camera left out"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("glTF camera 1: yfov must lie between 0 and pi"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("glTF camera 2: xmag and ymag must be non-zero"), std::string::npos) << run.output;
  EXPECT_EQ(svg_drawing(read_file(dir / "a.svg")), render_svg(dir / "b.svg", {gltf.string(), "--view", "iso"}));
}

// glTF's aspectRatio is the viewport's: without --size the image takes it (the width kept).
TEST(FileCameras, TheImageTakesTheCamerasAspectUnlessASizeIsGiven) {
  const fs::path dir = scratch_dir();
  const fs::path gltf = dir / "scene.gltf";
  write_gltf(gltf, shapes(),
             {{"Wide", "", {{"type", "perspective"}, {"perspective", {{"yfov", 0.6}, {"aspectRatio", 16.0 / 9.0}}}},
               {{"translation", {kEye.x, kEye.y, kEye.z}}, {"rotation", quaternion(look_rotation(kEye, kTarget, kUp))}}}});
  const auto size_of = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> a = {"render", gltf.string(), "--style", "none", "--quiet", "-o", (dir / "out.png").string()};
    a.insert(a.end(), extra.begin(), extra.end());
    const auto run = run_linework(a);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    const lw::testing::Rgba8 image = lw::testing::read_rgba8(dir / "out.png");
    return std::to_string(image.width) + "x" + std::to_string(image.height);
  };
  EXPECT_EQ(size_of({}), "1600x900");
  EXPECT_EQ(size_of({"--width", "800"}), "800x600") << "a size given keeps its own aspect";
  EXPECT_EQ(size_of({"--size", "320x240"}), "320x240");
  EXPECT_EQ(size_of({"--view", "front"}), "1600x1200") << "the file's camera is not used";
}

TEST(FileCameras, UpAxisZTurnsTheCameraWithTheMesh) {
  const fs::path dir = scratch_dir();
  const fs::path gltf = dir / "scene.gltf";
  write_gltf(gltf, shapes(),
             {{"Camera", "", {{"type", "perspective"}, {"perspective", {{"yfov", 0.6}}}},
               {{"translation", {kEye.x, kEye.y, kEye.z}}, {"rotation", quaternion(look_rotation(kEye, kTarget, kUp))}}}});
  ImportOptions z_up;
  z_up.up = UpAxis::z;
  z_up.scale = 2.0;
  const Mesh turned = load_mesh(gltf, z_up);
  ASSERT_EQ(turned.cameras.size(), 1u);
  const glm::dmat4& m = turned.cameras[0].world_from_camera;
  // (x, y, z) -> (x, z, -y), then scaled: the eye and the view direction alike.
  EXPECT_NEAR(glm::distance(glm::dvec3(m[3]), 2.0 * glm::dvec3(kEye.x, kEye.z, -kEye.y)), 0.0, 1e-5);
  const glm::dvec3 forward = glm::normalize(kTarget - kEye);
  EXPECT_NEAR(glm::distance(-glm::dvec3(m[2]), glm::dvec3(forward.x, forward.z, -forward.y)), 0.0, 1e-6);
}

// Blender's sensor fit auto: the sensor spans the larger image side. 50 mm on 36 mm at 16:9 is
// 2 atan(18/50) = 39.598 deg across and 2 atan(18/50 * 9/16) = 22.895 deg up; portrait, the
// 39.598 deg are up.
TEST(FileCameras, FocalLengthOnASensorGivesBlendersFieldOfView) {
  EXPECT_NEAR(fov_y_from_focal_length(50, 36, 1920, 1080), 2.0 * std::atan(18.0 / 50.0 * 9.0 / 16.0) * 180.0 / kPi, 1e-12);
  EXPECT_NEAR(fov_y_from_focal_length(50, 36, 1920, 1080), 22.8952, 1e-4);
  EXPECT_NEAR(fov_y_from_focal_length(50, 36, 1080, 1920), 39.5978, 1e-4);
  EXPECT_NEAR(fov_y_from_focal_length(50, 36, 1000, 1000), 39.5978, 1e-4);
  const fs::path dir = scratch_dir();
  const fs::path obj = dir / "box.obj";
  write_file(obj, "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n");
  const auto run = run_linework({"render", obj.string(), "--eye", "0,0,6", "--target", "0,0,0", "--size", "320x180",
                                 "--focal-length", "50", "--style", "none", "--quiet", "-o", (dir / "f.svg").string()});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string svg = read_file(dir / "f.svg");
  EXPECT_NE(svg.find("--fov 22.8952"), std::string::npos) << "the camera in the SVG's description";
  const auto by_fov = run_linework({"render", obj.string(), "--eye", "0,0,6", "--target", "0,0,0", "--size", "320x180",
                                    "--fov", number(fov_y_from_focal_length(50, 36, 320, 180)), "--style", "none",
                                    "--quiet", "-o", (dir / "v.svg").string()});
  ASSERT_EQ(by_fov.exit_code, 0) << by_fov.output;
  EXPECT_EQ(svg_drawing(read_file(dir / "v.svg")), svg_drawing(svg));
  // A 24 mm sensor on the same lens narrows the view by 24/36 in tangent.
  const auto small = run_linework({"render", obj.string(), "--eye", "0,0,6", "--target", "0,0,0", "--size", "320x180",
                                   "--focal-length", "50", "--sensor", "24", "--style", "none", "--quiet", "-o",
                                   (dir / "s.svg").string()});
  ASSERT_EQ(small.exit_code, 0) << small.output;
  char expected[64];
  std::snprintf(expected, sizeof expected, "--fov %.6g", 2.0 * std::atan(12.0 / 50.0 * 180.0 / 320.0) * 180.0 / kPi);
  EXPECT_NE(read_file(dir / "s.svg").find(expected), std::string::npos) << expected;
  const auto both = run_linework({"render", obj.string(), "--focal-length", "50", "--fov", "30", "-o", (dir / "x.svg").string()});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.output.find("--focal-length sets the field of view"), std::string::npos) << both.output;
}

}  // namespace
}  // namespace lw
