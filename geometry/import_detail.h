#pragma once
// Internal to the mesh importers (geometry/import*.cpp): whole-file reading, number parsing,
// error helpers, polygon triangulation and the per-format readers. Not a public contract.
//
// Each reader returns a raw Mesh: positions as the file lists them (not yet welded),
// triangles with in-range indices, per-corner normals (zero where a corner has none) and uvs,
// ids, and whatever materials/object names the file names. load_mesh then fills defaults,
// validates, applies the up axis and scale, repairs missing normals and welds.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "geometry/error.h"
#include "geometry/import.h"
#include "geometry/mapped_file.h"
#include "geometry/mesh.h"

namespace lw::import_detail {

// The whole file, read-only: memory-mapped (no copy) where possible, else read into memory.
// Parsers must stay within [begin(), end()).
class FileBytes {
 public:
  FileBytes() = default;
  FileBytes(FileBytes&& o) noexcept { *this = std::move(o); }
  FileBytes& operator=(FileBytes&& o) noexcept;
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  ~FileBytes();

  const char* begin() const { return data_; }
  const char* end() const { return data_ + size; }
  std::string_view view() const { return {data_, size}; }

  std::size_t size = 0;

  // The file was truncated while it was read (what was read past its new end is zeros):
  // whatever the parser made of it must be refused.
  bool shrank() const { return mapping_shrank(mapping_); }

 private:
  friend FileBytes read_file_bytes(const std::filesystem::path& path);
// Bytes already in memory (standard input), for the same readers.
FileBytes file_bytes_in_memory(std::unique_ptr<char[]> bytes, std::size_t size);
  friend FileBytes file_bytes_in_memory(std::unique_ptr<char[]> bytes, std::size_t size);
  const char* data_ = "";
  GuardedMapping mapping_;  // unmapped on destruction
  std::unique_ptr<char[]> storage_;
};

FileBytes read_file_bytes(const std::filesystem::path& path);
// Bytes already in memory (standard input), for the same readers.
FileBytes file_bytes_in_memory(std::unique_ptr<char[]> bytes, std::size_t size);

// Throws InputError("<path>: <message>").
[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message);
void warn(const std::filesystem::path& path, const std::string& message);

// Refuses a declared or counted triangle total above options.max_triangles.
void check_triangle_limit(const std::filesystem::path& path, std::uint64_t triangles,
                          const ImportOptions& options, const char* what = "triangles");

// ---- text scanning --------------------------------------------------------------------

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool is_space(char c) { return is_blank(c) || c == '\n'; }

inline const char* skip_blanks(const char* p, const char* end) {
  while (p < end && is_blank(*p)) ++p;
  return p;
}

inline const char* line_end(const char* p, const char* end) {
  const void* nl = std::memchr(p, '\n', std::size_t(end - p));
  return nl ? static_cast<const char*>(nl) : end;
}

// The start of the line after the one ending at e (e from line_end), or end.
inline const char* next_line(const char* e, const char* end) { return e < end ? e + 1 : end; }

// A number must be followed by a separator (blank, newline, end, or `extra`), so "1.5x" is
// an error rather than 1.5.
inline bool ends_token(const char* p, const char* end, char extra = ' ') {
  return p == end || is_space(*p) || *p == extra || *p == '#';
}

// Parses a float at p (optional '+'); on success advances p. Values beyond float range parse
// (as +-inf or 0) so the caller reports a non-finite coordinate rather than a syntax error.
// The slow path handles only what from_chars calls out of range.
bool parse_out_of_range(const char*& p, const char* end, double& out);
inline bool parse_double(const char*& p, const char* end, double& out) {
  const char* q = p;
  if (q < end && *q == '+') ++q;
  const auto [ptr, ec] = std::from_chars(q, end, out);
  if (ec == std::errc()) {
    p = ptr;
    return true;
  }
  return ec == std::errc::result_out_of_range && parse_out_of_range(p, end, out);
}

float to_float_saturated(double d);  // beyond float range: +-inf (never UB)

inline bool parse_float(const char*& p, const char* end, float& out) {
  const char* q = p;
  if (q < end && *q == '+') ++q;
  const auto [ptr, ec] = std::from_chars(q, end, out);
  if (ec == std::errc()) {
    p = ptr;
    return true;
  }
  double d = 0.0;
  if (ec != std::errc::result_out_of_range || !parse_out_of_range(p, end, d)) return false;
  out = to_float_saturated(d);
  return true;
}

inline bool parse_int(const char*& p, const char* end, std::int64_t& out) {
  const char* q = p;
  if (q < end && *q == '+') ++q;
  const auto [ptr, ec] = std::from_chars(q, end, out);
  if (ec != std::errc()) return false;
  p = ptr;
  return true;
}

// The token starting at p (after blanks), up to the next blank/newline; empty at line end.
inline std::string_view next_word(const char*& p, const char* end) {
  p = skip_blanks(p, end);
  const char* start = p;
  while (p < end && !is_space(*p)) ++p;
  return {start, std::size_t(p - start)};
}

// A short, printable excerpt of a token for error messages.
std::string quote(std::string_view token);

inline bool all_finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// ---- polygons -------------------------------------------------------------------------

// Triangulates the polygon points[0..n) (n >= 3) into n-2 triangles of local corner indices,
// appended to `out`: a fan when convex, ear clipping when concave up to 64 corners, a
// constrained Delaunay triangulation above (geometry/triangulate_polygon.h); a polygon that
// crosses itself or repeats a point is fanned.
void triangulate_polygon(std::span<const glm::vec3> points, std::vector<glm::uvec3>& out);

// Polygons over indexed vertices, as PLY and OFF store them.
struct PolygonSoup {
  std::vector<glm::vec3> positions;    // #V
  std::vector<glm::vec3> normals;      // #V or empty
  std::vector<glm::vec2> uvs;          // #V or empty
  std::vector<std::uint32_t> corners;  // vertex indices, polygon after polygon (in range)
  std::vector<std::uint32_t> sizes;    // corners per polygon (>= 3)
  std::vector<glm::vec2> corner_uvs;   // one per entry of `corners`, or empty
};
Mesh mesh_from_polygons(PolygonSoup soup);

// ---- readers --------------------------------------------------------------------------

Mesh read_obj(const std::filesystem::path& path, const FileBytes& bytes, const ImportOptions& options);
Mesh read_ply(const std::filesystem::path& path, const FileBytes& bytes, const ImportOptions& options);
Mesh read_stl(const std::filesystem::path& path, const FileBytes& bytes, const ImportOptions& options);
Mesh read_off(const std::filesystem::path& path, const FileBytes& bytes, const ImportOptions& options);
Mesh read_gltf(const std::filesystem::path& path, const ImportOptions& options);
// Refuses, before assimp reads it, a glTF whose node graph is deeper than assimp's recursion
// survives, has a cycle, or instances more nodes or triangles than the limits (26 nodes each
// listing the next twice are 2^26 instances); and one whose buffers name a file that is not a
// regular file (geometry/file_policy.h). gltf_check.cpp.
// Returns the cameras of the default scene (cameras on nodes, with the node transforms), in node
// order; cameras whose lens is not a valid glTF lens are left out with a warning.
std::vector<FileCamera> check_gltf_document(const std::filesystem::path& path, const ImportOptions& options);

}  // namespace lw::import_detail
