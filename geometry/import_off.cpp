// Object File Format: OFF and its prefixed variants (C colours, N normals, ST texture
// coordinates: COFF, NOFF, STOFF, CNOFF, ...), '#' comments anywhere. Vertex rows are read a
// line at a time because colours may or may not carry an alpha; face rows read their count
// and indices as tokens and ignore the rest of the line (face colours).
#include <algorithm>
#include <climits>
#include <cstdint>

#include "geometry/import_detail.h"

namespace lw::import_detail {

namespace {

struct OffFlags {
  bool colors = false, normals = false, uvs = false;
};

class OffReader {
 public:
  OffReader(const std::filesystem::path& path, const FileBytes& bytes)
      : path_(path), p_(bytes.begin()), end_(bytes.end()) {}

  [[noreturn]] void bad(const std::string& what) const {
    fail(path_, "line " + std::to_string(line_) + ": " + what);
  }

  // Next token, skipping whitespace, newlines and comments; empty at the end of the file.
  std::string_view token() {
    while (p_ < end_) {
      if (*p_ == '\n') {
        ++line_;
        ++p_;
      } else if (is_blank(*p_)) {
        ++p_;
      } else if (*p_ == '#') {
        p_ = line_end(p_, end_);
      } else {
        break;
      }
    }
    const char* start = p_;
    while (p_ < end_ && !is_space(*p_) && *p_ != '#') ++p_;
    return {start, std::size_t(p_ - start)};
  }

  std::int64_t integer(const char* what) {
    const std::string_view t = token();
    if (t.empty()) bad(std::string("unexpected end of file reading ") + what);
    const char* q = t.data();
    std::int64_t v = 0;
    if (!parse_int(q, t.data() + t.size(), v) || q != t.data() + t.size()) bad(std::string("bad ") + what + " " + quote(t));
    return v;
  }

  void skip_rest_of_line() {
    p_ = line_end(p_, end_);
  }

  // The numbers on the next non-empty line (at most `max`).
  std::size_t line_numbers(double* out, std::size_t max, const char* what) {
    while (true) {
      while (p_ < end_ && is_space(*p_)) {
        if (*p_ == '\n') ++line_;
        ++p_;
      }
      if (p_ >= end_) bad(std::string("unexpected end of file reading ") + what);
      if (*p_ == '#') {
        skip_rest_of_line();
        continue;
      }
      break;
    }
    const char* e = line_end(p_, end_);
    std::size_t n = 0;
    const char* q = p_;
    while (true) {
      q = skip_blanks(q, e);
      if (q >= e || *q == '#') break;
      double v = 0.0;
      if (!parse_double(q, e, v) || !ends_token(q, e)) bad(std::string("bad number in ") + what + " " + quote(next_word(q, e)));
      if (n < max) out[n++] = v;
    }
    p_ = e;
    return n;
  }

  std::size_t remaining() const { return std::size_t(end_ - p_); }

 private:
  const std::filesystem::path& path_;
  const char* p_;
  const char* end_;
  std::size_t line_ = 1;
};

bool parse_keyword(std::string_view word, OffFlags& flags) {
  if (word.size() < 3 || word.substr(word.size() - 3) != "OFF") return false;
  std::string_view prefix = word.substr(0, word.size() - 3);
  if (prefix.substr(0, 2) == "ST") {
    flags.uvs = true;
    prefix.remove_prefix(2);
  }
  if (!prefix.empty() && prefix[0] == 'C') {
    flags.colors = true;
    prefix.remove_prefix(1);
  }
  if (!prefix.empty() && prefix[0] == 'N') {
    flags.normals = true;
    prefix.remove_prefix(1);
  }
  return prefix.empty();
}

}  // namespace

Mesh read_off(const std::filesystem::path& path, const FileBytes& bytes, const ImportOptions& options) {
  if (std::memchr(bytes.begin(), '\0', bytes.size)) fail(path, "not an OFF file (binary data)");
  OffReader in(path, bytes);
  OffFlags flags;
  const std::string_view keyword = in.token();
  if (!parse_keyword(keyword, flags)) {
    if (keyword.find("OFF") != std::string_view::npos)
      fail(path, "unsupported OFF variant " + quote(keyword) + " (supported: OFF, COFF, NOFF, STOFF and combinations)");
    fail(path, "not an OFF file (no OFF header)");
  }
  const std::int64_t vertex_count = in.integer("vertex count");
  const std::int64_t face_count = in.integer("face count");
  in.skip_rest_of_line();  // the edge count, unused
  if (vertex_count < 0 || face_count < 0) fail(path, "negative vertex or face count");
  if (vertex_count > std::int64_t(UINT32_MAX)) fail(path, "too many vertices");
  // A vertex needs at least "0 0 0\n" and a face "3 0 1 2\n"; refuse counts the bytes cannot hold.
  if (std::uint64_t(vertex_count) > in.remaining() / 6 + 1)
    fail(path, "the header claims " + std::to_string(vertex_count) + " vertices, more than the file holds");
  check_triangle_limit(path, std::uint64_t(face_count), options, "faces");
  if (std::uint64_t(face_count) > in.remaining() / 2 + 1)
    fail(path, "the header claims " + std::to_string(face_count) + " faces, more than the file holds");
  if (face_count == 0) fail(path, "no faces");

  PolygonSoup soup;
  soup.positions.reserve(std::size_t(vertex_count));
  if (flags.normals) soup.normals.reserve(std::size_t(vertex_count));
  if (flags.uvs) soup.uvs.reserve(std::size_t(vertex_count));
  const std::size_t needed = 3 + (flags.normals ? 3 : 0) + (flags.uvs ? 2 : 0);
  double row[16];
  for (std::int64_t v = 0; v < vertex_count; ++v) {
    const std::size_t n = in.line_numbers(row, 16, "vertex");
    if (n < needed) in.bad("vertex " + std::to_string(v) + " has " + std::to_string(n) + " numbers, expected " + std::to_string(needed));
    const glm::vec3 p(to_float_saturated(row[0]), to_float_saturated(row[1]), to_float_saturated(row[2]));
    if (!all_finite(p)) in.bad("non-finite coordinate at vertex " + std::to_string(v));
    soup.positions.push_back(p);
    if (flags.normals) {
      const glm::vec3 nrm(to_float_saturated(row[3]), to_float_saturated(row[4]), to_float_saturated(row[5]));
      if (!all_finite(nrm)) in.bad("non-finite normal at vertex " + std::to_string(v));
      soup.normals.push_back(nrm);
    }
    if (flags.uvs) {  // texture coordinates come last, after any colour
      const glm::vec2 t(to_float_saturated(row[n - 2]), to_float_saturated(row[n - 1]));
      if (!std::isfinite(t.x) || !std::isfinite(t.y)) in.bad("non-finite texture coordinate");
      soup.uvs.push_back(t);
    }
  }

  std::uint64_t triangles = 0;
  soup.sizes.reserve(std::size_t(std::min<std::int64_t>(face_count, std::int64_t(in.remaining() / 8 + 1))));
  for (std::int64_t f = 0; f < face_count; ++f) {
    const std::int64_t n = in.integer("face size");
    if (n < 0 || std::uint64_t(n) > in.remaining() || n > std::int64_t(UINT32_MAX)) in.bad("bad face size " + std::to_string(n));
    for (std::int64_t k = 0; k < n; ++k) {
      const std::int64_t i = in.integer("face index");
      if (i < 0 || i >= vertex_count)
        in.bad("face " + std::to_string(f) + " refers to vertex " + std::to_string(i) + ", but there are only " +
               std::to_string(vertex_count) + " vertices");
      if (n >= 3) soup.corners.push_back(std::uint32_t(i));
    }
    in.skip_rest_of_line();  // face colour
    if (n < 3) continue;
    triangles += std::uint64_t(n - 2);
    check_triangle_limit(path, triangles, options);
    soup.sizes.push_back(std::uint32_t(n));
  }
  if (soup.sizes.empty()) fail(path, "no triangles (no faces with 3 or more corners)");
  return mesh_from_polygons(std::move(soup));
}

}  // namespace lw::import_detail
