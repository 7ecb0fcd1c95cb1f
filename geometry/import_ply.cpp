// Stanford PLY: ASCII, binary little endian and binary big endian. The header is checked
// against the file size before anything is allocated, so a header that claims more rows
// than the bytes can hold is refused instead of believed.
#include <algorithm>
#include <bit>
#include <limits>

#include "geometry/import_detail.h"

namespace lw::import_detail {

namespace {

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };
enum class PlyFormat { ascii, binary_le, binary_be };

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8: return 1;
    case PlyType::i16:
    case PlyType::u16: return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32: return 4;
    case PlyType::f64: return 8;
  }
  return 1;
}

bool parse_type(std::string_view name, PlyType& t) {
  static const std::pair<std::string_view, PlyType> kNames[] = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},   {"uint8", PlyType::u8},
      {"short", PlyType::i16},  {"int16", PlyType::i16},   {"ushort", PlyType::u16}, {"uint16", PlyType::u16},
      {"int", PlyType::i32},    {"int32", PlyType::i32},   {"uint", PlyType::u32},   {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64}, {"float64", PlyType::f64}};
  for (const auto& [n, type] : kNames)
    if (n == name) {
      t = type;
      return true;
    }
  return false;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::f32;
  bool list = false;
  PlyType count_type = PlyType::u8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;

  int find(std::initializer_list<std::string_view> names) const {
    for (std::string_view n : names)
      for (std::size_t i = 0; i < properties.size(); ++i)
        if (properties[i].name == n) return int(i);
    return -1;
  }
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;
};

PlyHeader parse_header(const std::filesystem::path& path, const FileBytes& bytes) {
  const std::string_view text = bytes.view();
  if (text.substr(0, 3) != "ply" || text.size() < 4 || (text[3] != '\n' && text[3] != '\r'))
    fail(path, "not a PLY file (no 'ply' magic line)");
  PlyHeader header;
  bool have_format = false;
  const char* p = bytes.begin();
  const char* end = bytes.end();
  std::size_t line = 0;
  while (true) {
    if (p >= end) fail(path, "PLY header has no end_header");
    const char* e = line_end(p, end);
    ++line;
    const char* q = p;
    const std::string_view key = next_word(q, e);
    p = next_line(e, end);
    auto bad = [&](const std::string& what) { fail(path, "PLY header line " + std::to_string(line) + ": " + what); };
    if (line == 1 || key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      header.data_offset = std::size_t(std::min(p, end) - bytes.begin());
      break;
    }
    if (key == "format") {
      const std::string_view f = next_word(q, e);
      if (f == "ascii")
        header.format = PlyFormat::ascii;
      else if (f == "binary_little_endian")
        header.format = PlyFormat::binary_le;
      else if (f == "binary_big_endian")
        header.format = PlyFormat::binary_be;
      else
        bad("unknown format " + quote(f));
      have_format = true;
    } else if (key == "element") {
      PlyElement element;
      element.name = std::string(next_word(q, e));
      const std::string_view count = next_word(q, e);
      const char* c = count.data();
      std::int64_t n = 0;
      if (element.name.empty() || !parse_int(c, count.data() + count.size(), n) || n < 0 ||
          c != count.data() + count.size())
        bad("bad element line");
      element.count = std::uint64_t(n);
      header.elements.push_back(std::move(element));
    } else if (key == "property") {
      if (header.elements.empty()) bad("property before any element");
      PlyProperty prop;
      std::string_view type = next_word(q, e);
      if (type == "list") {
        prop.list = true;
        if (!parse_type(next_word(q, e), prop.count_type)) bad("bad list count type");
        type = next_word(q, e);
      }
      if (!parse_type(type, prop.type)) bad("unknown property type " + quote(type));
      prop.name = std::string(next_word(q, e));
      if (prop.name.empty()) bad("property without a name");
      header.elements.back().properties.push_back(std::move(prop));
    } else {
      bad("unknown keyword " + quote(key));
    }
  }
  if (!have_format) fail(path, "PLY header has no format line");
  return header;
}

// Reads binary values of any PLY type, swapping bytes when the file's endianness differs.
class BinaryCursor {
 public:
  BinaryCursor(const char* p, const char* end, bool big_endian)
      : p_(p), end_(end), swap_(big_endian != (std::endian::native == std::endian::big)) {}

  std::size_t remaining() const { return std::size_t(end_ - p_); }
  bool skip(std::size_t bytes) {
    if (remaining() < bytes) return false;
    p_ += bytes;
    return true;
  }

  bool scalar(PlyType t, double& out) {
    const std::size_t n = type_size(t);
    if (remaining() < n) return false;
    unsigned char b[8];
    std::memcpy(b, p_, n);
    if (swap_) std::reverse(b, b + n);
    p_ += n;
    switch (t) {
      case PlyType::i8: out = double(load<std::int8_t>(b)); break;
      case PlyType::u8: out = double(load<std::uint8_t>(b)); break;
      case PlyType::i16: out = double(load<std::int16_t>(b)); break;
      case PlyType::u16: out = double(load<std::uint16_t>(b)); break;
      case PlyType::i32: out = double(load<std::int32_t>(b)); break;
      case PlyType::u32: out = double(load<std::uint32_t>(b)); break;
      case PlyType::f32: out = double(load<float>(b)); break;
      case PlyType::f64: out = load<double>(b); break;
    }
    return true;
  }

  const char* bad_token() const { return "binary"; }
  bool at_end() const { return p_ >= end_; }

 private:
  template <typename T>
  static T load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  const char* p_;
  const char* end_;
  bool swap_;
};

// Reads whitespace-separated ASCII values; rows may wrap lines, as the format allows.
class AsciiCursor {
 public:
  AsciiCursor(const char* p, const char* end) : p_(p), end_(end) {}

  std::size_t remaining() const { return std::size_t(end_ - p_); }
  bool skip(std::size_t) { return true; }

  bool scalar(PlyType, double& out) {
    while (p_ < end_ && is_space(*p_)) ++p_;
    if (p_ >= end_) return false;
    const char* start = p_;
    if (!parse_double(p_, end_, out) || !ends_token(p_, end_)) {
      p_ = start;
      bad_ = std::string(next_word(p_, end_));
      return false;
    }
    return true;
  }

  std::string bad_token() const { return bad_; }
  bool at_end() const { return p_ >= end_ && bad_.empty(); }

 private:
  const char* p_;
  const char* end_;
  std::string bad_;
};

// Values of one row, read through a cursor; list properties read their count first.
template <typename Cursor>
class RowReader {
 public:
  RowReader(const std::filesystem::path& path, Cursor& cursor, bool binary)
      : path_(path), cursor_(cursor), binary_(binary) {}

  [[noreturn]] void truncated(const PlyElement& element, std::uint64_t row) const {
    const std::string where = element.name + " " + std::to_string(row) + " of " + std::to_string(element.count);
    if (binary_) fail(path_, "truncated binary data at " + where);
    const std::string token = cursor_.bad_token();
    if (token.empty()) fail(path_, "unexpected end of file at " + where);
    fail(path_, "bad number " + quote(token) + " at " + where);
  }

  double scalar(const PlyElement& element, std::uint64_t row, PlyType type) {
    double v = 0.0;
    if (!cursor_.scalar(type, v)) truncated(element, row);
    return v;
  }

  std::uint64_t list_count(const PlyElement& element, std::uint64_t row, const PlyProperty& prop) {
    const double n = scalar(element, row, prop.count_type);
    if (!(n >= 0.0) || n != std::floor(n) || n > 4294967295.0)
      fail(path_, "bad list length at " + element.name + " " + std::to_string(row));
    const auto count = std::uint64_t(n);
    // Binary lists must fit in what is left; ASCII lists need at least 2 bytes per item.
    const std::uint64_t bytes_needed = binary_ ? count * type_size(prop.type) : count;
    if (bytes_needed > cursor_.remaining()) truncated(element, row);
    return count;
  }

  void skip_property(const PlyElement& element, std::uint64_t row, const PlyProperty& prop) {
    const std::uint64_t n = prop.list ? list_count(element, row, prop) : 1;
    if (binary_) {
      if (!cursor_.skip(std::size_t(n * type_size(prop.type)))) truncated(element, row);
      return;
    }
    for (std::uint64_t i = 0; i < n; ++i) scalar(element, row, prop.type);
  }

 private:
  const std::filesystem::path& path_;
  Cursor& cursor_;
  bool binary_;
};

std::string number_text(double v) {
  if (v == std::floor(v) && std::abs(v) < 9e18) return std::to_string(std::int64_t(v));
  return std::to_string(v);
}

std::size_t min_row_bytes(const PlyElement& element, bool binary) {
  std::size_t bytes = 0;
  for (const PlyProperty& p : element.properties)
    bytes += binary ? type_size(p.list ? p.count_type : p.type) : 2;
  return bytes;
}

template <typename Cursor>
PolygonSoup read_body(const std::filesystem::path& path, const PlyHeader& header, Cursor cursor,
                      const ImportOptions& options) {
  const bool binary = header.format != PlyFormat::ascii;
  const PlyElement* vertex_element = nullptr;
  const PlyElement* face_element = nullptr;
  for (const PlyElement& e : header.elements) {
    if (e.name == "vertex" && !vertex_element) vertex_element = &e;
    if (e.name == "face" && !face_element) face_element = &e;
  }
  if (!vertex_element) fail(path, "no vertex element");
  if (!face_element || face_element->count == 0) fail(path, "no faces (a point cloud has no triangles)");
  check_triangle_limit(path, face_element->count, options, "faces");
  for (const PlyElement& e : header.elements) {
    const std::size_t row = min_row_bytes(e, binary);
    if (row > 0 && e.count > cursor.remaining() / row + 1) {
      if (binary)
        fail(path, "truncated binary data: the header claims " + std::to_string(e.count) + " " + e.name +
                       " rows of at least " + std::to_string(row) + " bytes, but only " +
                       std::to_string(cursor.remaining()) + " bytes follow the header");
      fail(path, "the header claims " + std::to_string(e.count) + " " + e.name + " rows, more than the file holds");
    }
  }

  const int ix = vertex_element->find({"x"}), iy = vertex_element->find({"y"}), iz = vertex_element->find({"z"});
  if (ix < 0 || iy < 0 || iz < 0) fail(path, "vertex element lacks x, y or z");
  const int inx = vertex_element->find({"nx"}), iny = vertex_element->find({"ny"}), inz = vertex_element->find({"nz"});
  const int iu = vertex_element->find({"u", "s", "texture_u", "texture_s"});
  const int iv = vertex_element->find({"v", "t", "texture_v", "texture_t"});
  const bool normals = inx >= 0 && iny >= 0 && inz >= 0, uvs = iu >= 0 && iv >= 0;
  const int indices = face_element->find({"vertex_indices", "vertex_index"});
  if (indices < 0 || !face_element->properties[std::size_t(indices)].list)
    fail(path, "face element has no vertex_indices list");
  const int texcoord = face_element->find({"texcoord"});
  const std::uint64_t vertex_count = vertex_element->count;

  PolygonSoup soup;
  bool texcoords_ok = texcoord >= 0 && face_element->properties[std::size_t(texcoord)].list;
  std::uint64_t triangles = 0;
  RowReader<Cursor> rows(path, cursor, binary);
  std::vector<double> values;
  for (const PlyElement& element : header.elements) {
    if (&element == vertex_element) {
      soup.positions.reserve(std::size_t(element.count));
      if (normals) soup.normals.reserve(std::size_t(element.count));
      if (uvs) soup.uvs.reserve(std::size_t(element.count));
      values.assign(element.properties.size(), 0.0);
      for (std::uint64_t row = 0; row < element.count; ++row) {
        for (std::size_t j = 0; j < element.properties.size(); ++j) {
          const PlyProperty& prop = element.properties[j];
          if (prop.list)
            rows.skip_property(element, row, prop);
          else
            values[j] = rows.scalar(element, row, prop.type);
        }
        const glm::vec3 p(to_float_saturated(values[std::size_t(ix)]), to_float_saturated(values[std::size_t(iy)]),
                          to_float_saturated(values[std::size_t(iz)]));
        if (!all_finite(p)) fail(path, "non-finite coordinate at vertex " + std::to_string(row));
        soup.positions.push_back(p);
        if (normals) {
          const glm::vec3 n(to_float_saturated(values[std::size_t(inx)]), to_float_saturated(values[std::size_t(iny)]),
                            to_float_saturated(values[std::size_t(inz)]));
          if (!all_finite(n)) fail(path, "non-finite normal at vertex " + std::to_string(row));
          soup.normals.push_back(n);
        }
        if (uvs) {
          const glm::vec2 t(to_float_saturated(values[std::size_t(iu)]), to_float_saturated(values[std::size_t(iv)]));
          if (!std::isfinite(t.x) || !std::isfinite(t.y))
            fail(path, "non-finite texture coordinate at vertex " + std::to_string(row));
          soup.uvs.push_back(t);
        }
      }
    } else if (&element == face_element) {
      // Reserve no more triangles than the remaining bytes can hold, whatever the header says.
      const PlyProperty& list = element.properties[std::size_t(indices)];
      const std::size_t triangle_bytes = binary ? type_size(list.count_type) + 3 * type_size(list.type) : 6;
      const auto expected = std::size_t(std::min<std::uint64_t>(element.count, cursor.remaining() / triangle_bytes + 1));
      soup.sizes.reserve(expected);
      soup.corners.reserve(expected * 3);
      for (std::uint64_t row = 0; row < element.count; ++row) {
        const std::size_t first = soup.corners.size();
        std::size_t uv_count = 0;
        for (std::size_t j = 0; j < element.properties.size(); ++j) {
          const PlyProperty& prop = element.properties[j];
          if (int(j) == indices) {
            const std::uint64_t n = rows.list_count(element, row, prop);
            for (std::uint64_t k = 0; k < n; ++k) {
              const double i = rows.scalar(element, row, prop.type);
              if (!(i >= 0.0) || i >= double(vertex_count) || i != std::floor(i))
                fail(path, "face " + std::to_string(row) + " refers to vertex " + number_text(i) +
                               ", but there are only " + std::to_string(vertex_count) + " vertices");
              soup.corners.push_back(std::uint32_t(i));
            }
          } else if (int(j) == texcoord && texcoords_ok) {
            const std::uint64_t n = rows.list_count(element, row, prop);
            for (std::uint64_t k = 0; k < n; ++k) {
              const float v = to_float_saturated(rows.scalar(element, row, prop.type));
              if (!std::isfinite(v)) fail(path, "non-finite texcoord at face " + std::to_string(row));
              if (k % 2 == 0)
                soup.corner_uvs.emplace_back(v, 0.0f);
              else
                soup.corner_uvs.back().y = v;
            }
            uv_count = std::size_t(n);
          } else {
            rows.skip_property(element, row, prop);
          }
        }
        const std::size_t n = soup.corners.size() - first;
        if (texcoords_ok && uv_count != 2 * n) {
          texcoords_ok = false;  // per-face uvs that do not match the corners are not usable
          soup.corner_uvs.clear();
        }
        if (n < 3) {  // points and edges stored as faces have nothing to draw
          soup.corners.resize(first);
          if (texcoords_ok) soup.corner_uvs.resize(first);
          continue;
        }
        triangles += n - 2;
        check_triangle_limit(path, triangles, options);
        soup.sizes.push_back(std::uint32_t(n));
      }
    } else if (!element.properties.empty()) {  // rows without properties take no bytes
      for (std::uint64_t row = 0; row < element.count; ++row)
        for (const PlyProperty& prop : element.properties) rows.skip_property(element, row, prop);
    }
  }
  if (!texcoords_ok) soup.corner_uvs.clear();
  if (soup.sizes.empty()) fail(path, "no triangles (no faces with 3 or more corners)");
  return soup;
}

}  // namespace

Mesh read_ply(const std::filesystem::path& path, const FileBytes& bytes, const ImportOptions& options) {
  const PlyHeader header = parse_header(path, bytes);
  const char* data = bytes.begin() + header.data_offset;
  PolygonSoup soup =
      header.format == PlyFormat::ascii
          ? read_body(path, header, AsciiCursor(data, bytes.end()), options)
          : read_body(path, header, BinaryCursor(data, bytes.end(), header.format == PlyFormat::binary_be), options);
  return mesh_from_polygons(std::move(soup));
}

}  // namespace lw::import_detail
