// STL, binary and ASCII. Every facet carries its own three vertex copies; load_mesh welds
// them. The facet normals are not kept as corner normals: exporters often write zeros or
// stale values, and compute_corner_normals does better with creases.
#include <algorithm>
#include <atomic>
#include <bit>

#include <tbb/parallel_for.h>

#include "geometry/import_detail.h"

namespace lw::import_detail {

namespace {

constexpr std::size_t kHeaderBytes = 84, kFacetBytes = 50;

std::uint32_t load_u32_le(const char* p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
}

float load_f32_le(const char* p) {
  const std::uint32_t bits = load_u32_le(p);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

bool looks_ascii(const FileBytes& bytes) {
  const char* p = bytes.begin();
  while (p < bytes.end() && is_space(*p)) ++p;
  return std::size_t(bytes.end() - p) >= 5 && std::memcmp(p, "solid", 5) == 0 &&
         std::memchr(bytes.begin(), '\0', bytes.size) == nullptr;
}

Mesh read_binary(const std::filesystem::path& path, const FileBytes& bytes, const ImportOptions& options) {
  const std::uint64_t count = load_u32_le(bytes.begin() + 80);
  check_triangle_limit(path, count, options);
  const std::uint64_t available = (bytes.size - kHeaderBytes) / kFacetBytes;
  if (count > available)
    fail(path, "truncated binary data at triangle " + std::to_string(available) + " of " + std::to_string(count));
  if (count == 0) fail(path, "no triangles (binary STL with a facet count of 0)");
  if (kHeaderBytes + count * kFacetBytes != bytes.size)
    warn(path, std::to_string(bytes.size - kHeaderBytes - count * kFacetBytes) + " bytes after the last facet ignored");

  Mesh mesh;
  const auto n = std::size_t(count);
  mesh.positions.resize(3 * n);
  mesh.triangles.resize(n);
  std::atomic<std::size_t> first_bad{n};
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t f) {
    const char* facet = bytes.begin() + kHeaderBytes + f * kFacetBytes + 12;  // skip the normal
    for (std::size_t k = 0; k < 3; ++k) {
      glm::vec3& p = mesh.positions[3 * f + k];
      for (std::size_t c = 0; c < 3; ++c) p[int(c)] = load_f32_le(facet + 12 * k + 4 * c);
      if (!all_finite(p)) {
        std::size_t seen = first_bad.load();
        while (f < seen && !first_bad.compare_exchange_weak(seen, f)) {
        }
      }
    }
    const auto v = std::uint32_t(3 * f);
    mesh.triangles[f] = {v, v + 1, v + 2};
  });
  if (first_bad.load() < n) fail(path, "non-finite coordinate in triangle " + std::to_string(first_bad.load()));
  return mesh;
}

Mesh read_ascii(const std::filesystem::path& path, const FileBytes& bytes, const ImportOptions& options) {
  Mesh mesh;
  const std::string stem = path.stem().string().empty() ? "mesh" : path.stem().string();
  std::uint32_t object = 0;
  bool in_facet = false;
  std::size_t facet_first = 0, line = 0;
  auto bad = [&](const std::string& what) { fail(path, "line " + std::to_string(line) + ": " + what); };
  const char* end = bytes.end();
  for (const char* p = bytes.begin(); p < end; p = next_line(line_end(p, end), end)) {
    const char* e = line_end(p, end);
    ++line;
    const char* q = p;
    const std::string_view word = next_word(q, e);
    if (word.empty() || word == "outer" || word == "endloop" || word == "endsolid") continue;
    if (word == "solid") {
      std::string name(skip_blanks(q, e), e);
      while (!name.empty() && is_blank(name.back())) name.pop_back();
      object = std::uint32_t(mesh.object_names.size());
      mesh.object_names.push_back(name.empty() ? stem : name);
    } else if (word == "facet") {
      if (in_facet) bad("facet without endfacet");
      in_facet = true;
      facet_first = mesh.positions.size();
    } else if (word == "vertex") {
      if (!in_facet) bad("vertex outside a facet");
      glm::vec3 v;
      for (int k = 0; k < 3; ++k) {
        q = skip_blanks(q, e);
        if (!parse_float(q, e, v[k]) || !ends_token(q, e)) bad("bad vertex coordinate " + quote(next_word(q, e)));
      }
      if (!all_finite(v)) bad("non-finite vertex coordinate");
      mesh.positions.push_back(v);
    } else if (word == "endfacet") {
      if (!in_facet) bad("endfacet without facet");
      in_facet = false;
      const std::size_t corners = mesh.positions.size() - facet_first;
      if (corners < 3) bad("facet with " + std::to_string(corners) + " vertices");
      if (mesh.object_names.empty()) mesh.object_names.push_back(stem);
      check_triangle_limit(path, mesh.triangles.size() + corners - 2, options);
      for (std::size_t k = 1; k + 1 < corners; ++k) {  // exporters that write polygons: fan
        const auto a = std::uint32_t(facet_first);
        mesh.triangles.push_back({a, a + std::uint32_t(k), a + std::uint32_t(k + 1)});
        mesh.object_ids.push_back(object);
      }
    } else {
      bad("unexpected " + quote(word) + " in ASCII STL");
    }
  }
  if (in_facet) fail(path, "unexpected end of file inside a facet");
  if (mesh.triangles.empty()) fail(path, "no triangles (ASCII STL without facets)");
  return mesh;
}

}  // namespace

Mesh read_stl(const std::filesystem::path& path, const FileBytes& bytes, const ImportOptions& options) {
  // A binary file whose size matches its facet count is binary even if its header says
  // "solid" (many exporters write that); otherwise "solid" and no NUL bytes means ASCII.
  if (bytes.size >= kHeaderBytes &&
      kHeaderBytes + std::uint64_t(load_u32_le(bytes.begin() + 80)) * kFacetBytes == bytes.size)
    return read_binary(path, bytes, options);
  if (looks_ascii(bytes)) return read_ascii(path, bytes, options);
  if (bytes.size < kHeaderBytes) fail(path, "not an STL file (too short for binary, no 'solid' header)");
  return read_binary(path, bytes, options);
}

}  // namespace lw::import_detail
