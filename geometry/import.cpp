// load_mesh: reads the file, dispatches on the extension, then finishes every format the same
// way (defaults, validation, up axis and scale, missing normals, welding). Also the helpers
// the readers share: file reading, number parsing fallbacks, triangulation.
#include "geometry/import.h"

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <set>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "geometry/file_policy.h"
#include "geometry/import_detail.h"
#include "geometry/math.h"
#include "geometry/triangulate_polygon.h"

namespace lw {

namespace import_detail {

void fail(const std::filesystem::path& path, const std::string& message) {
  throw InputError(path.string() + ": " + message);
}

void warn(const std::filesystem::path& path, const std::string& message) {
  std::fprintf(stderr, "linework: warning: %s: %s\n", path.string().c_str(), message.c_str());
}

void check_triangle_limit(const std::filesystem::path& path, std::uint64_t triangles,
                          const ImportOptions& options, const char* what) {
  if (triangles > options.max_triangles)
    fail(path, "claims " + std::to_string(triangles) + " " + what + ", more than the limit of " +
                   std::to_string(options.max_triangles) + " triangles (max_triangles)");
}

FileBytes& FileBytes::operator=(FileBytes&& o) noexcept {
  if (this != &o) {
    unmap_guarded(mapping_);
    size = std::exchange(o.size, 0);
    data_ = std::exchange(o.data_, "");
    mapping_ = std::exchange(o.mapping_, GuardedMapping{});
    storage_ = std::move(o.storage_);
  }
  return *this;
}

FileBytes::~FileBytes() { unmap_guarded(mapping_); }

FileBytes file_bytes_in_memory(std::unique_ptr<char[]> bytes, std::size_t size) {
  FileBytes out;
  out.storage_ = std::move(bytes);
  out.data_ = size > 0 ? out.storage_.get() : "";
  out.size = size;
  return out;
}

FileBytes read_file_bytes(const std::filesystem::path& path) {
  FileBytes bytes;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    fail(path, "not a regular file");
  }
  const auto size = std::uintmax_t(st.st_size);
  if (size == 0) {
    ::close(fd);
    return bytes;
  }
  // Mapping avoids copying tens of megabytes; MAP_POPULATE maps the cached pages in one go
  // instead of one fault per page, but only for a file without holes: a sparse 20 GB file
  // whose header names 12 triangles is read lazily, the pages the parser touches.
  const bool sparse = std::uintmax_t(st.st_blocks) * 512u < size;
  GuardedMapping mapping = map_guarded(fd, std::size_t(size), !sparse);
  if (mapping.data != nullptr) {
    ::close(fd);
    bytes.data_ = static_cast<const char*>(mapping.data);
    bytes.size = mapping.size;
    bytes.mapping_ = mapping;
    return bytes;
  }
  try {
    bytes.storage_.reset(new char[std::size_t(size)]);
  } catch (const std::bad_alloc&) {
    ::close(fd);
    fail(path, "file too large to read into memory (" + std::to_string(size) + " bytes)");
  }
  std::size_t done = 0;
  while (done < size) {
    const ::ssize_t n = ::read(fd, bytes.storage_.get() + done, std::size_t(size) - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += std::size_t(n);
  }
  ::close(fd);
  bytes.data_ = bytes.storage_.get();
  bytes.size = done;
  return bytes;
}

std::string quote(std::string_view token) {
  std::string s = "'";
  for (char c : token.substr(0, 24)) s += (c >= 32 && c < 127) ? c : '?';
  if (token.size() > 24) s += "...";
  return s + "'";
}

bool parse_out_of_range(const char*& p, const char* end, double& out) {
  // from_chars refuses values it cannot represent; strtod saturates (HUGE_VAL or 0), which
  // is what we want: the caller then rejects infinities and keeps underflows as zero.
  const char* q = p;
  while (q < end && !is_space(*q) && *q != '/') ++q;
  const std::string token(p, q);
  char* stop = nullptr;
  out = std::strtod(token.c_str(), &stop);
  if (stop == token.c_str()) return false;
  p += stop - token.c_str();
  return true;
}

float to_float_saturated(double d) {
  if (d > double(FLT_MAX)) return HUGE_VALF;
  if (d < -double(FLT_MAX)) return -HUGE_VALF;
  return float(d);
}

namespace {

// Above this many corners a concave polygon goes to the constrained Delaunay triangulation
// (O(n log n)) instead: ear clipping is quadratic or worse, and hostile files must not make it
// hang. A fan there would be wrong (triangles outside the polygon, flipped slivers).
constexpr std::size_t kMaxEarClipCorners = 64;

double cross2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

void fan(std::span<const std::uint32_t> ring, std::vector<glm::uvec3>& out) {
  for (std::size_t k = 1; k + 1 < ring.size(); ++k) out.push_back({ring[0], ring[k], ring[k + 1]});
}

// Ear clipping in the polygon's best-fit plane, oriented so the polygon winds positively.
// The work is capped; if no ear is found (self-intersecting or numerically flat input) or the
// cap is hit, the rest is fanned, so there are always n-2 triangles.
void ear_clip(const std::vector<glm::dvec2>& p, std::vector<glm::uvec3>& out) {
  std::vector<std::uint32_t> ring(p.size());
  for (std::uint32_t i = 0; i < ring.size(); ++i) ring[i] = i;
  std::size_t budget = 4 * p.size() * p.size();
  std::size_t k = 0, since_clip = 0;
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    if (since_clip >= m || budget == 0) break;
    const std::uint32_t a = ring[(k + m - 1) % m], b = ring[k % m], c = ring[(k + 1) % m];
    bool ear = cross2(p[a], p[b], p[c]) > 0.0;
    for (std::size_t j = 0; ear && j < m; ++j) {
      const std::uint32_t q = ring[j];
      if (q == a || q == b || q == c) continue;
      --budget;
      ear = !(cross2(p[a], p[b], p[q]) > 0.0 && cross2(p[b], p[c], p[q]) > 0.0 &&
              cross2(p[c], p[a], p[q]) > 0.0);
    }
    if (ear) {
      out.push_back({a, b, c});
      ring.erase(ring.begin() + std::ptrdiff_t(k % m));
      k = (k % m) == 0 ? 0 : (k % m) - 1;
      since_clip = 0;
    } else {
      k = (k + 1) % m;
      ++since_clip;
    }
  }
  fan(ring, out);
}

}  // namespace

void triangulate_polygon(std::span<const glm::vec3> points, std::vector<glm::uvec3>& out) {
  const std::size_t n = points.size();
  if (n < 3) return;
  if (n == 3) {
    out.push_back({0, 1, 2});
    return;
  }
  // Newell's normal is robust for non-planar and partly collinear polygons.
  glm::dvec3 normal(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 a(points[i]), b(points[(i + 1) % n]);
    normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  const glm::dvec3 mag = glm::abs(normal);
  const int axis = mag.x >= mag.y && mag.x >= mag.z ? 0 : (mag.y >= mag.z ? 1 : 2);
  std::vector<std::uint32_t> ring(n);
  for (std::uint32_t i = 0; i < n; ++i) ring[i] = i;
  if (normal[axis] == 0.0) return fan(ring, out);  // degenerate: any split is as good

  // Drop the dominant axis cyclically so the projected polygon winds positively.
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double sign = normal[axis] > 0.0 ? 1.0 : -1.0;
  std::vector<glm::dvec2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = {double(points[i][u]), sign * double(points[i][v])};
  bool convex = true;
  for (std::size_t i = 0; i < n && convex; ++i)
    convex = cross2(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) >= 0.0;
  if (convex) return fan(ring, out);
  if (n <= kMaxEarClipCorners) return ear_clip(p, out);
  // Not a simple polygon (self-intersecting, repeated corners): no triangulation is right, and
  // a fan at least keeps every corner and n-2 triangles.
  if (!triangulate_simple_polygon(p, out)) fan(ring, out);
}

Mesh mesh_from_polygons(PolygonSoup soup) {
  Mesh mesh;
  mesh.positions = std::move(soup.positions);
  std::size_t triangle_count = 0;
  for (std::uint32_t s : soup.sizes) triangle_count += s >= 3 ? s - 2 : 0;
  mesh.triangles.reserve(triangle_count);
  const bool normals = !soup.normals.empty();
  const bool uvs = !soup.uvs.empty() || !soup.corner_uvs.empty();
  if (normals) mesh.corner_normals.reserve(3 * triangle_count);
  if (uvs) mesh.corner_uvs.reserve(3 * triangle_count);

  std::vector<glm::vec3> points;
  std::vector<glm::uvec3> local;
  std::size_t first = 0;
  for (std::uint32_t size : soup.sizes) {
    const std::uint32_t* ring = soup.corners.data() + first;
    local.clear();
    if (size == 3) {
      local.push_back({0, 1, 2});
    } else {
      points.resize(size);
      for (std::uint32_t k = 0; k < size; ++k) points[k] = mesh.positions[ring[k]];
      triangulate_polygon(points, local);
    }
    for (const glm::uvec3& t : local) {
      mesh.triangles.push_back({ring[t[0]], ring[t[1]], ring[t[2]]});
      for (int k = 0; k < 3; ++k) {
        if (normals) mesh.corner_normals.push_back(soup.normals[ring[t[k]]]);
        if (!soup.corner_uvs.empty())
          mesh.corner_uvs.push_back(soup.corner_uvs[first + t[k]]);
        else if (uvs)
          mesh.corner_uvs.push_back(soup.uvs[ring[t[k]]]);
      }
    }
    first += size;
  }
  return mesh;
}

}  // namespace import_detail

namespace {

using namespace import_detail;

void fill_defaults(Mesh& mesh) {
  if (mesh.materials.empty()) mesh.materials.push_back(Material{});
  if (mesh.object_names.empty()) {
    const std::string stem = mesh.source.stem().string();
    mesh.object_names.push_back(stem.empty() ? "mesh" : stem);
  }
  if (mesh.object_ids.empty()) mesh.object_ids.assign(mesh.triangles.size(), 0);
  if (mesh.material_ids.empty()) mesh.material_ids.assign(mesh.triangles.size(), 0);
}

// UpAxis::z rotates +Z to +Y, (x, y, z) -> (x, z, -y): a proper rotation, so windings stay.
void apply_axis_and_scale(Mesh& mesh, const ImportOptions& options) {
  const bool rotate = options.up == UpAxis::z;
  const auto scale = float(options.scale);
  if (!rotate && options.scale == 1.0) return;
  // The cameras go with the geometry: (x, y, z) -> (x, z, -y), then the scale.
  const glm::dmat4 turn = rotate ? glm::dmat4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1) : glm::dmat4(1.0);
  for (FileCamera& c : mesh.cameras) {
    glm::dmat4 m = turn * c.world_from_camera;
    m[3] = glm::dvec4(glm::dvec3(m[3]) * options.scale, 1.0);
    c.world_from_camera = m;
    c.ortho_height *= options.scale;
  }
  tbb::parallel_for(std::size_t(0), mesh.positions.size(), [&](std::size_t i) {
    glm::vec3& p = mesh.positions[i];
    if (rotate) p = {p.x, p.z, -p.y};
    p *= scale;
  });
  if (rotate)
    tbb::parallel_for(std::size_t(0), mesh.corner_normals.size(), [&](std::size_t i) {
      glm::vec3& n = mesh.corner_normals[i];
      n = {n.x, n.z, -n.y};
    });
}

// Corner normals are unit length; a corner the file gave no (or a zero) normal gets its face
// normal, or +Z on a degenerate face.
void repair_corner_normals(Mesh& mesh) {
  if (mesh.corner_normals.empty()) return;
  tbb::parallel_for(std::size_t(0), mesh.triangles.size(), [&](std::size_t f) {
    for (std::size_t k = 0; k < 3; ++k) {
      glm::vec3& n = mesh.corner_normals[3 * f + k];
      const double len = glm::length(glm::dvec3(n));
      if (len > 0.0 && std::isfinite(len)) {
        n = glm::vec3(glm::dvec3(n) / len);
        continue;
      }
      const glm::dvec3 face = face_normal(mesh, std::uint32_t(f));
      n = face == glm::dvec3(0.0) ? glm::vec3(0.0f, 0.0f, 1.0f) : glm::vec3(face);
    }
  });
}

Mesh read_by_extension(const std::filesystem::path& path, const std::string& ext,
                       const ImportOptions& options) {
  if (ext == ".gltf" || ext == ".glb") return read_gltf(path, options);
  const FileBytes bytes = read_file_bytes(path);
  if (bytes.size == 0) fail(path, "empty file");
  const auto parse = [&] {
    if (ext == ".obj") return read_obj(path, bytes, options);
    if (ext == ".ply") return read_ply(path, bytes, options);
    if (ext == ".stl") return read_stl(path, bytes, options);
    return read_off(path, bytes, options);
  };
  // A file truncated while read gives zeros past its new end: whatever the parser made of
  // them (or complained about) is not the file's content.
  const auto refuse_if_shrank = [&] {
    if (bytes.shrank()) fail(path, "the file shrank while it was read (another program is writing it?)");
  };
  try {
    Mesh mesh = parse();
    refuse_if_shrank();
    return mesh;
  } catch (const InputError&) {
    refuse_if_shrank();
    throw;
  }
}

// A texture that cannot be read does not stop the drawing: the material keeps its colour, as
// Blender and assimp's viewers do, and the user is told which file it was.
void drop_unreadable_textures(const std::filesystem::path& path, Mesh& mesh) {
  std::set<std::filesystem::path> warned;  // one warning per file, five at most
  for (Material& m : mesh.materials) {
    if (m.diffuse_texture.empty()) continue;
    const std::string problem = input_file_problem(m.diffuse_texture);
    if (problem.empty()) continue;
    if (warned.size() < 5 && warned.insert(m.diffuse_texture).second)
      warn(path, "material '" + m.name + "': texture " + m.diffuse_texture.string() + ": " + problem +
                     "; drawn with the material colour");
    m.diffuse_texture.clear();
  }
}

}  // namespace

std::string supported_mesh_formats() { return "obj, ply, stl, off, gltf, glb"; }

namespace {

// What every format shares once its reader is done: defaults, checks, axis and scale, normals,
// welding. `path` names the mesh in messages.
Mesh finish_mesh(Mesh mesh, const std::filesystem::path& path, const ImportOptions& options) {
  drop_unreadable_textures(path, mesh);
  if (mesh.triangles.empty()) fail(path, "no triangles");
  check_triangle_limit(path, mesh.triangles.size(), options);
  fill_defaults(mesh);
  apply_axis_and_scale(mesh, options);
  validate_mesh(mesh);
  repair_corner_normals(mesh);
  weld_by_position(mesh);
  return mesh;
}

void check_scale(const std::filesystem::path& path, const ImportOptions& options) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    fail(path, "scale must be a positive finite number, got " + std::to_string(options.scale));
}

bool known_extension(const std::string& ext) {
  return ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".off" || ext == ".gltf" || ext == ".glb";
}

// Reads all of fd, refusing more than `limit` bytes.
std::string read_all(int fd, std::uint64_t limit, const std::filesystem::path& name) {
  std::string bytes;
  char buffer[1 << 16];
  for (;;) {
    const ::ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(name, std::string("cannot read standard input (") + std::strerror(errno) + ")");
    if (n == 0) break;
    if (bytes.size() + std::size_t(n) > limit)
      fail(name, "more than " + std::to_string(limit) + " bytes on standard input, over what --max-triangles allows "
                 "(256 bytes per triangle and 1 MiB)");
    bytes.append(buffer, std::size_t(n));
  }
  return bytes;
}

// A private folder holding one file, removed with it: glTF goes through assimp, which reads
// files only.
class SpoolFile {
 public:
  SpoolFile(const std::string& bytes, const std::string& ext, const std::filesystem::path& name) {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/linework-stdin-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr)
      fail(name, "cannot make a temporary folder for standard input in " + pattern.substr(0, pattern.size() - 21) +
                     " (" + std::strerror(errno) + ")");
    folder_ = pattern;
    path_ = folder_ / ("stdin" + ext);
    FILE* f = std::fopen(path_.c_str(), "wb");
    const bool ok = f && std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    if (f && std::fclose(f) != 0) remove_all();
    if (!ok || !std::filesystem::exists(path_)) {
      remove_all();
      fail(name, "cannot spool standard input into " + folder_.string());
    }
  }
  ~SpoolFile() { remove_all(); }
  SpoolFile(const SpoolFile&) = delete;
  SpoolFile& operator=(const SpoolFile&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  void remove_all() {
    std::error_code ec;
    if (!folder_.empty()) std::filesystem::remove_all(folder_, ec);
  }
  std::filesystem::path folder_, path_;
};

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); !from.empty() && at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

bool starts_with_word(std::string_view text, std::string_view word) {
  return text.substr(0, word.size()) == word && (text.size() == word.size() || is_space(text[word.size()]));
}

}  // namespace

std::string sniff_mesh_format(std::string_view head, std::uint64_t size) {
  if (head.size() >= 12 && head.substr(0, 4) == "glTF") return "glb";
  // Binary STL: an 80-byte header, a count, 50 bytes a triangle, whatever the header says
  // (many begin with "solid" as ASCII files do).
  if (size >= 84 && head.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, head.data() + 80, 4);
    if (84 + 50 * std::uint64_t(count) == size) return "stl";
  }
  std::size_t i = 0;
  while (i < head.size() && is_space(head[i])) ++i;
  const std::string_view text = head.substr(i);
  if (text.empty()) return "";
  if (text[0] == '{') return "gltf";
  if (starts_with_word(text, "ply")) return "ply";
  if (starts_with_word(text, "solid")) return "stl";
  const std::string_view first = text.substr(0, std::min(text.find_first_of(" \t\r\n"), text.size()));
  if (first.size() >= 3 && first.size() <= 8 && first.substr(first.size() - 3) == "OFF") return "off";
  // OBJ: the first statement that is not a comment is one of its keywords.
  std::size_t at = i;
  while (at < head.size()) {
    const std::size_t end = std::min(head.find('\n', at), head.size());
    std::string_view line = head.substr(at, end - at);
    while (!line.empty() && is_blank(line.front())) line.remove_prefix(1);
    at = end + 1;
    if (line.empty() || line.front() == '#') continue;
    for (const std::string_view keyword : {"v", "vn", "vt", "f", "o", "g", "s", "mtllib", "usemtl", "l", "p"})
      if (starts_with_word(line, keyword)) return "obj";
    return "";
  }
  return "";
}

std::uint64_t stdin_byte_limit(const ImportOptions& options) {
  const std::uint64_t per_triangle = 256, base = 1u << 20;
  if (options.max_triangles > (std::numeric_limits<std::uint64_t>::max() - base) / per_triangle)
    return std::numeric_limits<std::uint64_t>::max();
  return base + per_triangle * options.max_triangles;
}

Mesh load_mesh_from_stdin(const std::string& format, const ImportOptions& options, int fd) {
  const std::filesystem::path name = "<stdin>";
  check_scale(name, options);
  if (!format.empty() && !known_extension("." + format))
    fail(name, "unknown --input-format '" + format + "' (supported: " + supported_mesh_formats() + ")");
  std::string bytes = read_all(fd, stdin_byte_limit(options), name);
  if (bytes.empty()) fail(name, "empty input (nothing came on standard input)");
  const std::string sniffed = format.empty() ? sniff_mesh_format(std::string_view(bytes).substr(0, 4096), bytes.size()) : format;
  if (sniffed.empty())
    fail(name, "cannot tell the mesh format from its first bytes (not " + supported_mesh_formats() +
                   "?); give --input-format");
  const std::string ext = "." + sniffed;
  Mesh mesh;
  if (ext == ".gltf" || ext == ".glb") {
    const SpoolFile spool(bytes, ext, name);
    try {
      mesh = read_gltf(spool.path(), options);
    } catch (const InputError& e) {
      throw InputError(replace_all(e.what(), spool.path().string(), name.string()));
    }
  } else {
    const std::size_t size = bytes.size();
    std::unique_ptr<char[]> storage(new char[size]);
    std::memcpy(storage.get(), bytes.data(), size);
    std::string().swap(bytes);
    const FileBytes file = file_bytes_in_memory(std::move(storage), size);
    if (ext == ".obj") mesh = read_obj(name, file, options);
    else if (ext == ".ply") mesh = read_ply(name, file, options);
    else if (ext == ".stl") mesh = read_stl(name, file, options);
    else mesh = read_off(name, file, options);
  }
  mesh.source = "stdin" + ext;
  return finish_mesh(std::move(mesh), name, options);
}

Mesh load_mesh(const std::filesystem::path& path, const ImportOptions& options) {
  check_scale(path, options);
  if (const std::string problem = input_file_problem(path); !problem.empty()) fail(path, problem);
  std::error_code ec;
  const std::string ext = lower_extension(path);
  if (!known_extension(ext))
    fail(path, "unknown mesh format '" + ext + "' (supported: " + supported_mesh_formats() + ")");
  if (std::filesystem::file_size(path, ec) == 0 && !ec) fail(path, "empty file");

  Mesh mesh = read_by_extension(path, ext, options);
  mesh.source = path;
  return finish_mesh(std::move(mesh), path, options);
}

namespace {

std::uint32_t float_bits(float f) {
  f += 0.0f;  // -0 -> +0, so the two zeros weld
  std::uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

// Calls visit(begin, end) for every run [begin, end) of equal keys (same(i, j)) in sorted
// order, runs spread over threads; each run is visited once, by the thread owning its start.
template <typename Same, typename Visit>
void for_each_run(std::size_t n, const Same& same, const Visit& visit) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& range) {
    std::size_t j = range.begin();
    while (j > 0 && j < n && same(j - 1, j)) ++j;  // this run belongs to the previous range
    while (j < range.end()) {
      std::size_t k = j + 1;
      while (k < n && same(j, k)) ++k;
      visit(j, k);
      j = k;
    }
  });
}

// For every vertex, the first vertex (lowest index) at exactly the same position. Sorting
// (bit pattern, index) keys gives a total order even for NaN; equal bits mean equal floats
// once -0 is folded into +0; the index breaks ties, so each run starts with its leader.
std::vector<std::uint32_t> position_leaders(const std::vector<glm::vec3>& positions) {
  struct Key {
    std::uint64_t xy, z_index;
    bool operator<(const Key& o) const { return xy != o.xy ? xy < o.xy : z_index < o.z_index; }
  };
  const std::size_t n = positions.size();
  std::vector<Key> keys(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    const glm::vec3& p = positions[i];
    keys[i] = {std::uint64_t(float_bits(p.x)) << 32 | float_bits(p.y), std::uint64_t(float_bits(p.z)) << 32 | i};
  });
  tbb::parallel_sort(keys.begin(), keys.end());
  std::vector<std::uint32_t> leader(n);
  for_each_run(
      n,
      [&](std::size_t a, std::size_t b) {
        return keys[a].xy == keys[b].xy && (keys[a].z_index >> 32) == (keys[b].z_index >> 32);
      },
      [&](std::size_t begin, std::size_t end) {
        const auto first = std::uint32_t(keys[begin].z_index);
        for (std::size_t j = begin; j < end; ++j) leader[std::uint32_t(keys[j].z_index)] = first;
      });
  return leader;
}

}  // namespace

void weld_by_position(Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  LW_CHECK(n <= std::size_t(0xffffffffu));
  for (const glm::uvec3& t : mesh.triangles) LW_CHECK(t.x < n && t.y < n && t.z < n);
  const std::vector<std::uint32_t> leader = position_leaders(mesh.positions);

  // Keep only leaders that some triangle uses, numbered in file order, so an already welded
  // mesh comes out unchanged.
  std::vector<std::uint8_t> used(n, 0);
  tbb::parallel_for(std::size_t(0), mesh.triangles.size(), [&](std::size_t f) {
    for (int k = 0; k < 3; ++k) std::atomic_ref<std::uint8_t>(used[leader[mesh.triangles[f][k]]]).store(1, std::memory_order_relaxed);
  });
  std::vector<std::uint32_t> new_index(n);
  std::uint32_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    new_index[i] = count;
    count += used[i];
  }
  std::vector<glm::vec3> positions(count);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    if (used[i]) positions[new_index[i]] = mesh.positions[i];
  });
  tbb::parallel_for(std::size_t(0), mesh.triangles.size(), [&](std::size_t f) {
    glm::uvec3& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) t[k] = new_index[leader[t[k]]];
  });
  mesh.positions = std::move(positions);
}

void validate_mesh(const Mesh& mesh) {
  const std::filesystem::path& path = mesh.source;
  const std::size_t faces = mesh.triangles.size(), vertices = mesh.positions.size();
  if (faces == 0) fail(path, "no triangles");
  for (std::size_t f = 0; f < faces; ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[f][k] >= vertices)
        fail(path, "triangle " + std::to_string(f) + " uses vertex " + std::to_string(mesh.triangles[f][k]) +
                       ", but there are only " + std::to_string(vertices) + " vertices");
  for (std::size_t v = 0; v < vertices; ++v)
    if (!all_finite(mesh.positions[v]))
      fail(path, "vertex " + std::to_string(v) + " has a non-finite coordinate");
  if (!mesh.corner_normals.empty() && mesh.corner_normals.size() != 3 * faces)
    fail(path, "corner normals are not 3 per triangle");
  if (!mesh.corner_uvs.empty() && mesh.corner_uvs.size() != 3 * faces)
    fail(path, "corner uvs are not 3 per triangle");
  for (const glm::vec2& uv : mesh.corner_uvs)
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) fail(path, "non-finite texture coordinate");
  if (mesh.materials.empty()) fail(path, "no materials");
  if (mesh.object_names.empty()) fail(path, "no object names");
  if (mesh.object_ids.size() != faces || mesh.material_ids.size() != faces)
    fail(path, "object or material ids are not one per triangle");
  for (std::size_t f = 0; f < faces; ++f) {
    if (mesh.object_ids[f] >= mesh.object_names.size())
      fail(path, "triangle " + std::to_string(f) + " has object id " + std::to_string(mesh.object_ids[f]) +
                     " out of range");
    if (mesh.material_ids[f] >= mesh.materials.size())
      fail(path, "triangle " + std::to_string(f) + " has material id " + std::to_string(mesh.material_ids[f]) +
                     " out of range");
  }
}

}  // namespace lw
