#pragma once
// Mesh import: OBJ (+MTL, groups), PLY (ASCII and binary), STL (ASCII and binary), OFF,
// glTF/GLB. Polygons are triangulated; coincident vertices are welded by exact position for
// topology while per-corner normals/uvs are kept. Errors throw InputError naming the file.
#include <cstdint>
#include <filesystem>
#include <string>

#include "geometry/mesh.h"

namespace lw {

enum class UpAxis { y, z };

struct ImportOptions {
  UpAxis up = UpAxis::y;          // z: the file's +Z is rotated to the renderer's +Y
  double scale = 1.0;             // uniform scale applied after the up-axis rotation
  std::uint64_t max_triangles = 50'000'000;  // a file claiming more is refused, not allocated
};

// Loads any supported format, chosen by extension (case-insensitive).
Mesh load_mesh(const std::filesystem::path& path, const ImportOptions& options = {});

// The extensions load_mesh accepts, for --help and error messages: "obj, ply, stl, off, gltf, glb".
std::string supported_mesh_formats();

// Welds vertices with identical positions (after import) and drops unused ones; keeps every
// triangle, including degenerate ones (they are filtered where they matter, not here).
void weld_by_position(Mesh& mesh);

// Checks the invariants in mesh.h and throws InputError naming mesh.source if one fails:
// indices in range, finite coordinates, at least one triangle.
void validate_mesh(const Mesh& mesh);

}  // namespace lw
