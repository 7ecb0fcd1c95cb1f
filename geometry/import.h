#pragma once
// Mesh import: OBJ (+MTL, groups), PLY (ASCII and binary), STL (ASCII and binary), OFF,
// glTF/GLB. Polygons are triangulated; coincident vertices are welded by exact position for
// topology while per-corner normals/uvs are kept. Errors throw InputError naming the file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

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

// A mesh read from standard input: "-" as the mesh path.
inline bool is_stdin_path(const std::filesystem::path& path) { return path == "-"; }

// The format of a mesh file from its first bytes and its size, as a supported extension
// without the dot ("obj", "glb", ...), or empty when the bytes do not say.
std::string sniff_mesh_format(std::string_view head, std::uint64_t size);

// The most bytes standard input may bring: 256 per triangle --max-triangles allows, plus
// 1 MiB (an OBJ takes 60-150 bytes a triangle, a binary STL 50).
std::uint64_t stdin_byte_limit(const ImportOptions& options);

// Reads all of `fd` (standard input), at most stdin_byte_limit bytes, and loads it as `format`
// (an extension of supported_mesh_formats without the dot; empty: sniffed) through the same
// readers and checks as a file. Messages name "<stdin>"; relative names in it (MTL libraries,
// textures, glTF buffers) resolve against the current folder. The mesh's source is
// "stdin.<format>".
Mesh load_mesh_from_stdin(const std::string& format, const ImportOptions& options = {}, int fd = 0);

// The extensions load_mesh accepts, for --help and error messages: "obj, ply, stl, off, gltf, glb".
std::string supported_mesh_formats();

// Welds vertices with identical positions (after import) and drops unused ones; keeps every
// triangle, including degenerate ones (they are filtered where they matter, not here).
void weld_by_position(Mesh& mesh);

// Checks the invariants in mesh.h and throws InputError naming mesh.source if one fails:
// indices in range, finite coordinates, at least one triangle.
void validate_mesh(const Mesh& mesh);

}  // namespace lw
