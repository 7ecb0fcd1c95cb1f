#pragma once
// Shared by the fuzz targets: writing the input to a file (the importers read files; there is
// no in-memory entry point), import limits suited to fuzzing, and invariant checks that abort
// (so libFuzzer records the input) when a result breaks its documented contract.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/import.h"
#include "geometry/mesh.h"
#include "geometry/polyline.h"
#include "geometry/topology.h"

namespace lw::fuzz {

[[noreturn]] inline void violated(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}
#define LW_FUZZ_CHECK(expr) ((expr) ? (void)0 : ::lw::fuzz::violated(#expr))

// One file per process (and extension), in memory-backed /dev/shm when there is one.
inline const std::filesystem::path& write_input(const char* extension, const std::uint8_t* data, std::size_t size) {
  static std::filesystem::path paths[8];
  static const char* extensions[8] = {};
  std::size_t slot = 0;
  while (extensions[slot] && extensions[slot] != extension) ++slot;
  if (!extensions[slot]) {
    const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    paths[slot] = dir / ("linework-fuzz-" + std::to_string(::getpid()) + extension);
    extensions[slot] = extension;
  }
  std::ofstream out(paths[slot], std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return paths[slot];
}

// Small limits: the fuzzer looks for crashes, not for big meshes; a mesh of 20000 triangles
// from a 4 KB input would only slow it down.
inline ImportOptions import_options() {
  ImportOptions options;
  options.max_triangles = 20'000;
  return options;
}

inline void check_mesh(const Mesh& mesh) {
  const std::size_t faces = mesh.triangles.size();
  LW_FUZZ_CHECK(faces > 0);
  for (const glm::vec3& p : mesh.positions) LW_FUZZ_CHECK(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  for (const glm::uvec3& t : mesh.triangles)
    LW_FUZZ_CHECK(t.x < mesh.positions.size() && t.y < mesh.positions.size() && t.z < mesh.positions.size());
  LW_FUZZ_CHECK(mesh.corner_normals.empty() || mesh.corner_normals.size() == 3 * faces);
  for (const glm::vec3& n : mesh.corner_normals) LW_FUZZ_CHECK(std::abs(glm::length(n) - 1.0f) < 1e-3f);
  LW_FUZZ_CHECK(mesh.corner_uvs.empty() || mesh.corner_uvs.size() == 3 * faces);
  LW_FUZZ_CHECK(mesh.object_ids.size() == faces && mesh.material_ids.size() == faces);
  for (std::size_t f = 0; f < faces; ++f)
    LW_FUZZ_CHECK(mesh.object_ids[f] < mesh.object_names.size() && mesh.material_ids[f] < mesh.materials.size());
}

inline void check_topology(const Mesh& mesh, const Topology& topo) {
  LW_FUZZ_CHECK(topo.face_edges.size() == mesh.triangles.size());
  LW_FUZZ_CHECK(topo.edge_face_offsets.size() == topo.edges.size() + 1);
  for (std::size_t e = 0; e < topo.edges.size(); ++e) {
    const TopoEdge& edge = topo.edges[e];
    LW_FUZZ_CHECK(edge.v0 < edge.v1 && edge.v1 < mesh.positions.size());
    LW_FUZZ_CHECK(edge.face_count >= 1 && edge.face_count == topo.faces_of(std::uint32_t(e)).size());
    LW_FUZZ_CHECK(std::isfinite(edge.dihedral) && edge.dihedral >= 0.0 && edge.dihedral <= 3.1415927);
  }
}

inline void check_features(const Topology& topo, const std::vector<FeatureEdge>& lines) {
  for (const FeatureEdge& f : lines) {
    for (int k = 0; k < 3; ++k) LW_FUZZ_CHECK(std::isfinite(f.a[k]) && std::isfinite(f.b[k]));
    LW_FUZZ_CHECK(f.edge == kNoEdge || f.edge < topo.edges.size());
    LW_FUZZ_CHECK(int(f.type) < kLineTypeCount);
  }
}

}  // namespace lw::fuzz
