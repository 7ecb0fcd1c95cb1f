#pragma once
// The whole render as one function: load, build, frame, extract, resolve, chain, shade,
// composite, write. RenderSettings is what the command line (or a scene file) asks for.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/camera.h"
#include "geometry/import.h"
#include "shading/shade.h"

namespace lw {

class Progress;

struct CameraSettings {
  Projection projection = Projection::perspective;
  double fov_y_degrees = 30.0;
  double ortho_height = 0.0;  // 0: fit to the mesh
  std::string view = "iso";   // named view, used unless azimuth/elevation or eye are given
  std::optional<double> azimuth_degrees, elevation_degrees;
  std::optional<glm::dvec3> eye, target;
  glm::dvec3 up{0.0, 1.0, 0.0};
  double margin = 0.05;
};

struct RenderSettings {
  std::vector<std::filesystem::path> meshes;
  std::vector<std::filesystem::path> outputs;
  ImportOptions import;
  int width = 1600, height = 1200;
  CameraSettings camera;
  ShadeOptions shade;
  double dpi = 0;
  int bits = 8;
  bool quiet = false;
};

struct RenderReport {
  std::size_t triangles = 0, vertices = 0;
  std::vector<std::pair<std::string, double>> stage_seconds;
};

// The camera the settings describe for this mesh (auto-framed, named view, orbit angles, or
// exact eye/target/up).
Camera make_camera(const CameraSettings& settings, const Mesh& mesh, int width, int height);

// Loads every mesh of the settings into one, ids renumbered per file.
Mesh load_meshes(const RenderSettings& settings);

RenderReport render(const RenderSettings& settings, Progress& progress);

}  // namespace lw
