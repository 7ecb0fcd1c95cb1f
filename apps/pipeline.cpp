#include "apps/pipeline.h"

#include <chrono>

#include "apps/progress.h"
#include "geometry/error.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "shading/image.h"

namespace lw {
namespace fs = std::filesystem;

namespace {

class StageTimer {
 public:
  StageTimer(RenderReport& report, Progress& progress) : report_(report), progress_(progress) {}
  void start(const std::string& name) {
    stop();
    name_ = name;
    progress_.stage(name);
    start_ = std::chrono::steady_clock::now();
  }
  void stop() {
    if (name_.empty()) return;
    report_.stage_seconds.emplace_back(name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    name_.clear();
  }

 private:
  RenderReport& report_;
  Progress& progress_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
};

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

Camera make_camera(const CameraSettings& s, const Mesh& mesh, int width, int height) {
  Camera intrinsics;
  intrinsics.projection = s.projection;
  intrinsics.fov_y_degrees = s.fov_y_degrees;
  intrinsics.width = width;
  intrinsics.height = height;
  if (s.ortho_height > 0) intrinsics.ortho_height = s.ortho_height;
  const Bounds3 bounds = mesh_bounds(mesh);
  if (s.eye) {
    const glm::dvec3 target = s.target ? *s.target : bounds.center();
    Camera camera = look_at(*s.eye, target, s.up, intrinsics);
    fit_clip_planes(camera, bounds);
    return camera;
  }
  ViewAngles angles = named_view(s.view);
  if (s.azimuth_degrees) angles.azimuth_degrees = *s.azimuth_degrees;
  if (s.elevation_degrees) angles.elevation_degrees = *s.elevation_degrees;
  Camera camera = frame_points(mesh.positions, angles, intrinsics, s.margin);
  if (s.ortho_height > 0) camera.ortho_height = s.ortho_height;
  return camera;
}

Mesh load_meshes(const RenderSettings& settings) {
  if (settings.meshes.empty()) throw InputError("no mesh given");
  Mesh mesh = load_mesh(settings.meshes[0], settings.import);
  for (std::size_t i = 1; i < settings.meshes.size(); ++i) append_mesh(mesh, load_mesh(settings.meshes[i], settings.import));
  return mesh;
}

RenderReport render(const RenderSettings& settings, Progress& progress) {
  RenderReport report;
  StageTimer timer(report, progress);
  // Check outputs before the long work, so a typo costs nothing.
  if (settings.outputs.empty()) throw InputError("no output given (use -o FILE.png, .tif, .exr, .svg or .pdf)");
  for (const fs::path& out : settings.outputs) {
    const std::string ext = lower_extension(out);
    if (ext != ".png" && ext != ".tif" && ext != ".tiff" && ext != ".exr" && ext != ".jpg" && ext != ".jpeg")
      throw InputError(out.string() + ": unknown output format '" + ext + "' (use .png, .tif, .exr or .jpg)");
    const fs::path folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(folder)) throw InputError(out.string() + ": cannot write: folder " + folder.string() + " does not exist");
  }

  timer.start("import");
  const Mesh mesh = load_meshes(settings);
  report.triangles = mesh.triangle_count();
  report.vertices = mesh.vertex_count();

  timer.start("bvh");
  const RayScene scene(mesh);

  const Camera camera = make_camera(settings.camera, mesh, settings.width, settings.height);

  timer.start("shade");
  Image image = shade_image(mesh, scene, camera, settings.shade);

  timer.start("write");
  ImageWriteOptions write_options;
  write_options.dpi = settings.dpi;
  write_options.bits = settings.bits;
  write_options.alpha = settings.shade.transparent;
  for (const fs::path& out : settings.outputs) write_image(image, out, write_options);
  timer.stop();
  progress.finish();
  return report;
}

}  // namespace lw
