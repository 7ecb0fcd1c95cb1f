// libFuzzer target: the import-to-topology path. The first byte picks the format (OBJ, PLY,
// STL, OFF), the rest is the file; a mesh that loads goes through build_topology and
// extract_feature_lines (every line type, mesh contours and smooth contours) for a fixed
// camera framing it, and the results are checked against their documented invariants.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "geometry/camera.h"
#include "geometry/error.h"
#include "geometry/import.h"
#include "geometry/topology.h"
#include "lines/extract.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".obj", ".ply", ".stl", ".off"};
  const std::filesystem::path& path = lw::fuzz::write_input(kExtensions[data[0] % 4], data + 1, size - 1);
  lw::Mesh mesh;
  try {
    mesh = lw::load_mesh(path, lw::fuzz::import_options());
  } catch (const lw::InputError&) {
    return 0;
  }
  lw::fuzz::check_mesh(mesh);
  const lw::Topology topology = lw::build_topology(mesh);
  lw::fuzz::check_topology(mesh, topology);
  lw::Camera intrinsics;
  intrinsics.width = 64;
  intrinsics.height = 48;
  const lw::Camera camera = lw::frame_points(mesh.positions, lw::ViewAngles{30, 25}, intrinsics);
  lw::ExtractOptions options;
  options.types = lw::LineTypeSet::all();
  for (const lw::ContourMode mode : {lw::ContourMode::mesh, lw::ContourMode::smooth}) {
    options.contours = mode;
    const std::vector<lw::FeatureEdge> lines = lw::extract_feature_lines(mesh, topology, camera, options);
    lw::fuzz::check_features(topology, lines);
  }
  return 0;
}
