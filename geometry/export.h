#pragma once
// Mesh writers, for generated benchmark meshes, the demo scene and tests that need files.
#include <filesystem>

#include "geometry/mesh.h"

namespace lw {

// Wavefront OBJ with one group per object and, when the mesh has named materials with
// colours, an .mtl beside it (same stem). Normals and uvs are written when present.
void write_obj(const std::filesystem::path& path, const Mesh& mesh);
// Binary little-endian PLY: positions and triangles only.
void write_ply(const std::filesystem::path& path, const Mesh& mesh);
// By extension: .obj or .ply.
void write_mesh(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace lw
