// Wavefront OBJ (+ MTL). The file is cut into chunks at line breaks and the chunks are parsed
// in parallel; each chunk keeps its own vertex lists, corner indices and state changes
// (usemtl, o, g), which are stitched together afterwards. Negative (relative) indices are
// resolved against the chunk's own count at parse time and shifted by the chunk's global
// offset when merging, so one pass over the text suffices.
#include <algorithm>
#include <climits>
#include <optional>
#include <unordered_map>

#include <tbb/parallel_for.h>

#include "geometry/file_policy.h"
#include "geometry/import_detail.h"

namespace lw::import_detail {

namespace {

constexpr std::int32_t kNone = INT32_MIN;  // corner without this attribute
constexpr std::size_t kChunkBytes = std::size_t(1) << 20;
constexpr std::size_t kMaxLibraries = 64;

struct ObjEvent {
  std::uint32_t polygon;  // chunk-local polygon index at which the state changes
  bool is_object;         // o/g, else usemtl
  std::string name;
};

struct ObjError {
  std::size_t line = 0;  // chunk-local, 1-based
  std::string message;
};

// One chunk's worth of parsed OBJ. Corner columns hold 0-based indices: absolute ones as
// parsed, relative ones resolved against this chunk's counts (listed in rel_* for shifting).
struct ObjChunk {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uvs;
  std::vector<std::int32_t> cv, ct, cn;  // ct/cn stay empty until a corner has vt/vn
  std::vector<std::size_t> rel_v, rel_t, rel_n;
  std::size_t polygons = 0;
  bool mixed = false;                // false: every polygon is a triangle and `sizes` is empty
  std::vector<std::uint32_t> sizes;  // corners per polygon (>= 3) when mixed
  std::vector<ObjEvent> events;
  std::vector<std::string> mtllibs;
  std::size_t lines = 0;
  std::uint64_t triangles = 0;
  std::size_t short_faces = 0;  // faces with fewer than 3 corners, skipped
  std::optional<ObjError> error;
};

std::string_view trimmed_rest(const char* p, const char* e) {
  p = skip_blanks(p, e);
  while (e > p && is_blank(e[-1])) --e;
  return {p, std::size_t(e - p)};
}

class ChunkParser {
 public:
  explicit ChunkParser(ObjChunk& chunk) : c_(chunk) {}

  void parse(const char* begin, const char* end) {
    if (const void* nul = std::memchr(begin, '\0', std::size_t(end - begin))) {
      const char* at = static_cast<const char*>(nul);
      c_.lines = std::size_t(std::count(begin, at, '\n')) + 1;  // the line holding it
      return error("binary data (a NUL byte) in a text file");
    }
    // Generous reservations cost only address space: pages are touched as they fill.
    const auto bytes = std::size_t(end - begin);
    c_.positions.reserve(bytes / 8);
    c_.cv.reserve(bytes / 2);
    const char* p = begin;
    while (p < end && !c_.error) {
      const char* e = line_end(p, end);
      ++c_.lines;
      parse_line(skip_blanks(p, e), e);
      p = next_line(e, end);
    }
    finish_column(c_.ct);
    finish_column(c_.cn);
  }

 private:
  void error(std::string message) { c_.error = ObjError{c_.lines, std::move(message)}; }

  static bool is_word(const char* p, const char* e, std::string_view word) {
    const auto n = std::size_t(e - p);
    return n >= word.size() && std::memcmp(p, word.data(), word.size()) == 0 &&
           (n == word.size() || is_blank(p[word.size()]));
  }

  void parse_line(const char* p, const char* e) {
    if (p == e) return;
    const char second = p + 1 < e ? p[1] : '\0';
    switch (*p) {
      case 'v':
        if (is_blank(second)) return vertex(p + 1, e);
        if (second == 't' && (p + 2 == e || is_blank(p[2]))) return uv(p + 2, e);
        if (second == 'n' && (p + 2 == e || is_blank(p[2]))) return normal(p + 2, e);
        return;
      case 'f':
        if (is_blank(second)) return face(p + 1, e);
        return;
      case 'o':
      case 'g':
        if (p + 1 == e || is_blank(second))
          c_.events.push_back({std::uint32_t(c_.polygons), true, std::string(trimmed_rest(p + 1, e))});
        return;
      case 'u':
        if (is_word(p, e, "usemtl"))
          c_.events.push_back({std::uint32_t(c_.polygons), false, std::string(trimmed_rest(p + 6, e))});
        return;
      case 'm':
        if (is_word(p, e, "mtllib")) c_.mtllibs.emplace_back(trimmed_rest(p + 6, e));
        return;
      default:
        return;  // comments, l, p, s, vp and the rest carry nothing we draw
    }
  }

  bool number(const char*& p, const char* e, float& out, const char* what) {
    p = skip_blanks(p, e);
    const char* start = p;
    if (!parse_float(p, e, out) || !ends_token(p, e)) {
      error(std::string("bad ") + what + " " + quote(next_word(start, e)));
      return false;
    }
    if (!std::isfinite(out)) {
      error(std::string("non-finite ") + what);
      return false;
    }
    return true;
  }

  void vertex(const char* p, const char* e) {
    glm::vec3 v;
    for (int k = 0; k < 3; ++k)
      if (!number(p, e, v[k], "vertex coordinate")) return;
    c_.positions.push_back(v);  // an optional w or vertex colour may follow; unused
  }

  void uv(const char* p, const char* e) {
    glm::vec2 t(0.0f);
    if (!number(p, e, t.x, "texture coordinate")) return;
    p = skip_blanks(p, e);
    if (p < e && *p != '#' && !number(p, e, t.y, "texture coordinate")) return;
    c_.uvs.push_back(t);
  }

  void normal(const char* p, const char* e) {
    glm::vec3 n;
    for (int k = 0; k < 3; ++k)
      if (!number(p, e, n[k], "normal")) return;
    c_.normals.push_back(n);
  }

  // Resolves a 1-based (or negative, relative) OBJ index to 0-based: absolute when
  // positive; relative to this chunk's `count` so far when negative (shifted on merge).
  bool resolve(std::int64_t i, std::size_t count, std::int32_t& out, std::vector<std::size_t>& rel,
               std::size_t corner) {
    if (i > 0 && i <= INT32_MAX) {
      out = std::int32_t(i - 1);
      return true;
    }
    if (i < 0) {
      const std::int64_t r = std::int64_t(count) + i;
      if (r < -std::int64_t(INT32_MAX)) return false;
      out = std::int32_t(r);
      rel.push_back(corner);
      return true;
    }
    return false;
  }

  static void put(std::vector<std::int32_t>& column, std::size_t corner, std::int32_t value) {
    if (value == kNone && column.empty()) return;
    if (column.size() < corner) column.resize(corner, kNone);
    column.push_back(value);
  }

  void finish_column(std::vector<std::int32_t>& column) const {
    if (!column.empty()) column.resize(c_.cv.size(), kNone);
  }

  bool index(const char*& p, const char* e, std::size_t count, std::int32_t& out,
             std::vector<std::size_t>& rel, std::size_t corner) {
    std::int64_t i = 0;
    const char* start = p;
    if (!parse_int(p, e, i)) {
      error("bad face index " + quote(next_word(start, e)));
      return false;
    }
    if (i == 0) {
      error("face index 0 (OBJ indices start at 1)");
      return false;
    }
    if (!resolve(i, count, out, rel, corner)) {
      error("face index " + std::to_string(i) + " out of range");
      return false;
    }
    return true;
  }

  void face(const char* p, const char* e) {
    const std::size_t first = c_.cv.size();
    while (true) {
      p = skip_blanks(p, e);
      if (p == e || *p == '#') break;
      const std::size_t corner = c_.cv.size();
      std::int32_t v = 0, t = kNone, n = kNone;
      if (!index(p, e, c_.positions.size(), v, c_.rel_v, corner)) return;
      if (p < e && *p == '/') {
        ++p;
        if (p < e && *p != '/' && !ends_token(p, e) && !index(p, e, c_.uvs.size(), t, c_.rel_t, corner)) return;
        if (p < e && *p == '/') {
          ++p;
          if (!ends_token(p, e) && !index(p, e, c_.normals.size(), n, c_.rel_n, corner)) return;
        }
      }
      if (!ends_token(p, e)) return error("bad face corner " + quote(next_word(p, e)));
      c_.cv.push_back(v);
      put(c_.ct, corner, t);
      put(c_.cn, corner, n);
    }
    const std::size_t n = c_.cv.size() - first;
    if (n >= 3) {
      if (n > UINT32_MAX || c_.polygons >= UINT32_MAX) return error("face has too many corners");
      if (n != 3 && !c_.mixed) {  // the first non-triangle: from now on, sizes are listed
        c_.sizes.assign(c_.polygons, 3);
        c_.mixed = true;
      }
      if (c_.mixed) c_.sizes.push_back(std::uint32_t(n));
      ++c_.polygons;
      c_.triangles += n - 2;
      return;
    }
    // Points and edges written as faces: nothing to draw; forget their corners.
    ++c_.short_faces;
    c_.cv.resize(first);
    if (c_.ct.size() > first) c_.ct.resize(first);
    if (c_.cn.size() > first) c_.cn.resize(first);
    for (auto* rel : {&c_.rel_v, &c_.rel_t, &c_.rel_n})
      while (!rel->empty() && rel->back() >= first) rel->pop_back();
  }

  ObjChunk& c_;
};

// Cuts [begin, end) into about `count` pieces that each end at a line break.
std::vector<std::pair<const char*, const char*>> split_lines(const char* begin, const char* end,
                                                             std::size_t count) {
  std::vector<std::pair<const char*, const char*>> pieces;
  const char* p = begin;
  const auto size = std::size_t(end - begin);
  for (std::size_t i = 1; i <= count && p < end; ++i) {
    const char* q = i == count ? end : begin + size / count * i;
    if (q < p) q = p;
    q = q < end ? line_end(q, end) : end;
    if (q < end) ++q;  // include the '\n'
    pieces.emplace_back(p, q);
    p = q;
  }
  return pieces;
}

// ---- MTL ------------------------------------------------------------------------------

// map_Kd may carry options before the file name (-s 1 1 1, -clamp on, ...); skip them.
std::string texture_file_name(const char* p, const char* e) {
  while (true) {
    p = skip_blanks(p, e);
    if (p >= e || *p != '-') break;
    const std::string_view option = next_word(p, e);
    int max_args = 1;
    if (option == "-o" || option == "-s" || option == "-t") max_args = 3;
    if (option == "-mm") max_args = 2;
    for (int k = 0; k < max_args; ++k) {
      const char* q = skip_blanks(p, e);
      const std::string_view arg = next_word(q, e);
      if (arg.empty()) break;
      const bool numeric = (arg[0] >= '0' && arg[0] <= '9') || arg[0] == '-' || arg[0] == '.' || arg[0] == '+';
      const bool flag = arg == "on" || arg == "off" || (option == "-imfchan" && arg.size() == 1);
      if (k > 0 && !numeric) break;
      if (k == 0 && !numeric && !flag) break;
      p = q;
    }
  }
  std::string name(trimmed_rest(p, e));
  std::replace(name.begin(), name.end(), '\\', '/');  // files written on Windows
  return name;
}

void read_mtl(const std::filesystem::path& mtl_path, std::vector<Material>& materials,
              std::unordered_map<std::string, std::uint32_t>& by_name) {
  const FileBytes bytes = read_file_bytes(mtl_path);
  const std::filesystem::path folder = mtl_path.parent_path();
  std::vector<Material> defined;  // properties apply to the last newmtl
  const char* p = bytes.begin();
  const char* end = bytes.end();
  std::size_t line = 0;
  for (; p < end; p = next_line(line_end(p, end), end)) {
    const char* e = line_end(p, end);
    ++line;
    const char* q = skip_blanks(p, e);
    const std::string_view key = next_word(q, e);
    if (key == "newmtl") {
      defined.push_back(Material{});
      defined.back().name = std::string(trimmed_rest(q, e));
    } else if (!defined.empty() && key == "Kd") {
      glm::vec3 kd(0.0f);
      int count = 0;
      for (; count < 3; ++count) {
        q = skip_blanks(q, e);
        if (q == e || !parse_float(q, e, kd[count]) || !std::isfinite(kd[count])) break;
      }
      if (count == 1) kd = glm::vec3(kd.x);
      if (count == 1 || count == 3) {
        defined.back().diffuse = kd;
        defined.back().has_diffuse = true;
      } else {
        warn(mtl_path, "line " + std::to_string(line) + ": unreadable Kd, ignored");
      }
    } else if (!defined.empty() && key == "map_Kd") {
      const std::string name = texture_file_name(q, e);
      if (!name.empty()) {
        const std::filesystem::path file(name);
        defined.back().diffuse_texture = (file.is_absolute() ? file : folder / file).lexically_normal();
      }
    }
  }
  for (Material& m : defined) {
    if (by_name.count(m.name)) continue;  // the first definition wins
    by_name.emplace(m.name, std::uint32_t(materials.size()));
    materials.push_back(std::move(m));
  }
}

// "mtllib a.mtl b.mtl": several names, unless the whole rest is one name with spaces.
std::vector<std::string> library_names(const std::string& rest, const std::filesystem::path& folder) {
  std::string whole = rest;
  std::replace(whole.begin(), whole.end(), '\\', '/');
  std::error_code ec;
  if (whole.find(' ') == std::string::npos || std::filesystem::exists(folder / whole, ec)) return {whole};
  std::vector<std::string> names;
  const char* p = whole.data();
  const char* e = p + whole.size();
  for (std::string_view w = next_word(p, e); !w.empty(); w = next_word(p, e)) names.emplace_back(w);
  return names;
}

// ---- merging --------------------------------------------------------------------------

struct Run {
  std::uint32_t first_polygon;  // chunk-local
  std::uint32_t object, material;
};

struct Offsets {
  std::size_t v = 0, t = 0, n = 0, polygons = 0;
  std::uint64_t triangles = 0;
};

class IdAssigner {
 public:
  IdAssigner(Mesh& mesh, std::unordered_map<std::string, std::uint32_t> material_ids,
             const std::filesystem::path& path, bool libraries_loaded)
      : mesh_(mesh), material_ids_(std::move(material_ids)), path_(path), libraries_loaded_(libraries_loaded) {}

  std::uint32_t object(const std::string& name) {
    const auto [it, added] = object_ids_.emplace(name, std::uint32_t(mesh_.object_names.size()));
    if (added) mesh_.object_names.push_back(name);
    return it->second;
  }

  std::uint32_t material(const std::string& name) {
    const auto [it, added] = material_ids_.emplace(name, std::uint32_t(mesh_.materials.size()));
    if (added) {
      Material m;
      m.name = name;
      mesh_.materials.push_back(m);
      // A few warnings say enough; a hostile file could name a million materials.
      if (libraries_loaded_ && name != "default" && ++undefined_ <= kMaxWarnings)
        warn(path_, "material '" + name + "' is not defined in its material libraries" +
                        (undefined_ == kMaxWarnings ? " (further such warnings suppressed)" : ""));
    }
    return it->second;
  }

 private:
  Mesh& mesh_;
  std::unordered_map<std::string, std::uint32_t> object_ids_, material_ids_;
  const std::filesystem::path& path_;
  bool libraries_loaded_;
  static constexpr int kMaxWarnings = 5;
  int undefined_ = 0;
};

std::vector<std::vector<Run>> assign_runs(const std::vector<ObjChunk>& chunks, IdAssigner& ids,
                                          const std::string& default_object) {
  std::vector<std::vector<Run>> runs(chunks.size());
  std::string object = default_object, material = "default";
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    std::uint32_t at = 0;
    auto close_run = [&](std::uint32_t until) {
      if (until > at) runs[c].push_back({at, ids.object(object), ids.material(material)});
      at = std::max(at, until);
    };
    for (const ObjEvent& event : chunks[c].events) {
      close_run(event.polygon);
      if (event.is_object)
        object = event.name.empty() ? default_object : event.name;
      else
        material = event.name.empty() ? "default" : event.name;
    }
    close_run(std::uint32_t(chunks[c].polygons));
  }
  return runs;
}

struct EmitError {
  std::size_t face;  // global polygon index
  std::string message;
};

class ChunkEmitter {
 public:
  ChunkEmitter(Mesh& mesh, const std::vector<glm::vec3>& normals, const std::vector<glm::vec2>& uvs)
      : mesh_(mesh), normals_(normals), uvs_(uvs) {}

  std::optional<EmitError> emit(ObjChunk& chunk, const std::vector<Run>& runs, const Offsets& at) {
    shift(chunk.cv, chunk.rel_v, at.v);
    shift(chunk.ct, chunk.rel_t, at.t);
    shift(chunk.cn, chunk.rel_n, at.n);
    const bool has_t = !chunk.ct.empty(), has_n = !chunk.cn.empty();
    std::size_t triangle = at.triangles, corner = 0, run = 0;
    std::vector<glm::vec3> points;
    std::vector<glm::uvec3> local;
    for (std::size_t poly = 0; poly < chunk.polygons; ++poly) {
      const std::uint32_t size = chunk.mixed ? chunk.sizes[poly] : 3;
      const std::int32_t* v = chunk.cv.data() + corner;
      const std::int32_t* t = has_t ? chunk.ct.data() + corner : nullptr;
      const std::int32_t* n = has_n ? chunk.cn.data() + corner : nullptr;
      if (auto bad = check(v, t, n, size)) return EmitError{at.polygons + poly, *bad};
      while (run + 1 < runs.size() && runs[run + 1].first_polygon <= poly) ++run;
      local.clear();
      if (size == 3) {
        local.push_back({0, 1, 2});
      } else {
        points.resize(size);
        for (std::uint32_t k = 0; k < size; ++k) points[k] = mesh_.positions[std::size_t(v[k])];
        triangulate_polygon(points, local);
      }
      for (const glm::uvec3& tri : local) {
        mesh_.object_ids[triangle] = runs[run].object;
        mesh_.material_ids[triangle] = runs[run].material;
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t i = tri[k];
          mesh_.triangles[triangle][k] = std::uint32_t(v[i]);
          if (!mesh_.corner_normals.empty())
            mesh_.corner_normals[3 * triangle + k] = n && n[i] != kNone ? normals_[std::size_t(n[i])] : glm::vec3(0.0f);
          if (!mesh_.corner_uvs.empty())
            mesh_.corner_uvs[3 * triangle + k] = t && t[i] != kNone ? uvs_[std::size_t(t[i])] : glm::vec2(0.0f);
        }
        ++triangle;
      }
      corner += size;
    }
    return std::nullopt;
  }

 private:
  static void shift(std::vector<std::int32_t>& column, const std::vector<std::size_t>& rel, std::size_t offset) {
    for (std::size_t c : rel) column[c] = std::int32_t(std::int64_t(column[c]) + std::int64_t(offset));
  }

  static std::optional<std::string> check_index(std::int32_t i, std::size_t count, const char* what) {
    if (i >= 0 && std::size_t(i) < count) return std::nullopt;
    if (i < 0) return std::string("relative ") + what + " index reaches before the first " + what;
    return std::string(what) + " index " + std::to_string(std::int64_t(i) + 1) + " out of range (" +
           std::to_string(count) + " defined)";
  }

  std::optional<std::string> check(const std::int32_t* v, const std::int32_t* t, const std::int32_t* n,
                                   std::uint32_t size) const {
    for (std::uint32_t k = 0; k < size; ++k) {
      if (auto bad = check_index(v[k], mesh_.positions.size(), "vertex")) return bad;
      if (t && t[k] != kNone)
        if (auto bad = check_index(t[k], uvs_.size(), "texture coordinate")) return bad;
      if (n && n[k] != kNone)
        if (auto bad = check_index(n[k], normals_.size(), "normal")) return bad;
    }
    return std::nullopt;
  }

  Mesh& mesh_;
  const std::vector<glm::vec3>& normals_;
  const std::vector<glm::vec2>& uvs_;
};

// Concatenates one per-chunk list (one memcpy per chunk; no zero-filling first).
template <typename T>
std::vector<T> concatenate(std::vector<ObjChunk>& chunks, std::vector<T> ObjChunk::*member, std::size_t total) {
  std::vector<T> out;
  out.reserve(total);
  for (ObjChunk& chunk : chunks) {
    std::vector<T>& part = chunk.*member;
    out.insert(out.end(), part.begin(), part.end());
    std::vector<T>().swap(part);  // give the memory back early
  }
  return out;
}

}  // namespace

Mesh read_obj(const std::filesystem::path& path, const FileBytes& bytes, const ImportOptions& options) {
  const auto pieces = split_lines(bytes.begin(), bytes.end(), std::max<std::size_t>(1, bytes.size / kChunkBytes));
  std::vector<ObjChunk> chunks(pieces.size());
  tbb::parallel_for(std::size_t(0), pieces.size(), [&](std::size_t c) {
    ChunkParser(chunks[c]).parse(pieces[c].first, pieces[c].second);
  }, tbb::simple_partitioner());

  // Offsets of each chunk in the merged arrays; the first parse error wins.
  std::vector<Offsets> offsets(chunks.size() + 1);
  std::size_t lines = 0, short_faces = 0;
  bool any_t = false, any_n = false;
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    const ObjChunk& chunk = chunks[c];
    if (chunk.error) fail(path, "line " + std::to_string(lines + chunk.error->line) + ": " + chunk.error->message);
    lines += chunk.lines;
    short_faces += chunk.short_faces;
    any_t = any_t || !chunk.ct.empty();
    any_n = any_n || !chunk.cn.empty();
    Offsets next = offsets[c];
    next.v += chunk.positions.size();
    next.t += chunk.uvs.size();
    next.n += chunk.normals.size();
    next.polygons += chunk.polygons;
    next.triangles += chunk.triangles;
    offsets[c + 1] = next;
  }
  const Offsets& total = offsets.back();
  check_triangle_limit(path, total.triangles, options);
  if (total.v > std::size_t(INT32_MAX) || total.t > std::size_t(INT32_MAX) || total.n > std::size_t(INT32_MAX))
    fail(path, "too many vertices");
  if (short_faces > 0)
    warn(path, "skipped " + std::to_string(short_faces) + " faces with fewer than 3 corners");
  if (total.triangles == 0) fail(path, "no triangles (no faces with 3 or more corners)");

  Mesh mesh;
  mesh.source = path;
  std::unordered_map<std::string, std::uint32_t> material_ids;
  bool libraries_loaded = false;
  const std::filesystem::path folder = path.parent_path();
  std::vector<std::string> seen;
  bool too_many = false;
  for (const ObjChunk& chunk : chunks)
    for (const std::string& rest : chunk.mtllibs)
      for (const std::string& name : library_names(rest, folder)) {
        if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
        if (seen.size() == kMaxLibraries) {  // real files name one or a few
          if (!too_many) warn(path, "more than 64 material libraries; the rest are ignored");
          too_many = true;
          continue;
        }
        seen.push_back(name);
        const std::filesystem::path file =
            std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : folder / name;
        if (const std::string problem = input_file_problem(file); !problem.empty()) {
          warn(path, "material library '" + name + "': " + problem + "; using default materials");
          continue;
        }
        read_mtl(file, mesh.materials, material_ids);
        libraries_loaded = true;
      }

  IdAssigner ids(mesh, std::move(material_ids), path, libraries_loaded);
  const std::string stem = path.stem().string().empty() ? "mesh" : path.stem().string();
  const auto runs = assign_runs(chunks, ids, stem);

  mesh.positions = concatenate(chunks, &ObjChunk::positions, total.v);
  const std::vector<glm::vec3> normals = concatenate(chunks, &ObjChunk::normals, total.n);
  const std::vector<glm::vec2> uvs = concatenate(chunks, &ObjChunk::uvs, total.t);
  const auto triangles = std::size_t(total.triangles);
  mesh.triangles.resize(triangles);
  mesh.object_ids.resize(triangles);
  mesh.material_ids.resize(triangles);
  if (any_n) mesh.corner_normals.resize(3 * triangles);
  if (any_t) mesh.corner_uvs.resize(3 * triangles);

  std::vector<std::optional<EmitError>> errors(chunks.size());
  ChunkEmitter emitter(mesh, normals, uvs);
  tbb::parallel_for(std::size_t(0), chunks.size(), [&](std::size_t c) {
    errors[c] = emitter.emit(chunks[c], runs[c], offsets[c]);
  }, tbb::simple_partitioner());
  for (const auto& e : errors)
    if (e) fail(path, "face " + std::to_string(e->face + 1) + ": " + e->message);
  return mesh;
}

}  // namespace lw::import_detail
