// The glTF document read before assimp is given it: assimp builds its node tree recursively
// (a 100,000-deep chain overflows the stack) and copies a node once for every path to it (26
// nodes each listing the next twice become 2^26 nodes, 7.9 GB, before any triangle is
// counted), and opens every buffer URI it is given. Here the node graph is walked once, in
// topological order, counting paths instead of expanding them.
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "geometry/file_policy.h"
#include "geometry/import_detail.h"

namespace lw::import_detail {

namespace {

using Json = nlohmann::json;

constexpr std::size_t kMaxNodeDepth = 256;             // real scenes: tens
constexpr std::uint64_t kMaxNodeInstances = 1'000'000;  // nodes after instancing
constexpr int kMaxJsonNesting = 64;

std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b ? std::numeric_limits<std::uint64_t>::max() : a + b;
}
std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) return std::numeric_limits<std::uint64_t>::max();
  return a * b;
}

std::string read_json_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open file");
  std::ostringstream all;
  all << in.rdbuf();
  std::string bytes = all.str();
  if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {  // .glb: header, then the JSON chunk
    std::uint32_t length = 0, type = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    std::memcpy(&type, bytes.data() + 16, 4);
    if (type != 0x4E4F534Au || length > bytes.size() - 20) fail(path, "GLB: the first chunk is not a whole JSON chunk");
    return bytes.substr(20, length);
  }
  return bytes;
}

// A non-negative integer below `limit`, or -1.
long long index_in(const Json& v, std::size_t limit) {
  if (!v.is_number_integer() && !v.is_number_unsigned()) return -1;
  const long long i = v.get<long long>();
  return i >= 0 && std::uint64_t(i) < limit ? i : -1;
}

const Json& array_at(const Json& doc, const char* key) {
  static const Json empty = Json::array();
  const auto it = doc.find(key);
  return it != doc.end() && it->is_array() ? *it : empty;
}

// Triangles one mesh draws: per primitive, from the index count (or the vertex count).
std::uint64_t mesh_triangles(const Json& doc, const Json& mesh) {
  const Json& accessors = array_at(doc, "accessors");
  std::uint64_t triangles = 0;
  const auto primitives = mesh.find("primitives");
  if (primitives == mesh.end() || !primitives->is_array()) return 0;
  for (const Json& p : *primitives) {
    if (!p.is_object()) continue;
    const int mode = p.contains("mode") && p["mode"].is_number_integer() ? p["mode"].get<int>() : 4;
    long long accessor = -1;
    if (p.contains("indices")) accessor = index_in(p["indices"], accessors.size());
    else if (p.contains("attributes") && p["attributes"].is_object() && p["attributes"].contains("POSITION"))
      accessor = index_in(p["attributes"]["POSITION"], accessors.size());
    if (accessor < 0 || !accessors[std::size_t(accessor)].is_object()) continue;
    const Json& count = accessors[std::size_t(accessor)]["count"];
    const std::uint64_t n = count.is_number_unsigned() || count.is_number_integer() ? count.get<std::uint64_t>() : 0;
    if (mode == 4) triangles = saturating_add(triangles, n / 3);
    else if (mode == 5 || mode == 6) triangles = saturating_add(triangles, n > 2 ? n - 2 : 0);
  }
  return triangles;
}

// "a%20b.bin" -> "a b.bin"
std::string decode_uri(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// A node's own transform: "matrix" (column-major), else translation * rotation * scale.
glm::dmat4 local_transform(const Json& node) {
  const auto numbers = [&](const char* key, std::size_t count, std::vector<double> fallback) {
    const auto it = node.find(key);
    if (it == node.end() || !it->is_array() || it->size() != count) return fallback;
    std::vector<double> out;
    for (const Json& v : *it) out.push_back(v.is_number() ? v.get<double>() : 0.0);
    return out;
  };
  glm::dmat4 m(1.0);
  if (node.contains("matrix")) {
    const std::vector<double> a = numbers("matrix", 16, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = a[std::size_t(4 * c + r)];
    return m;
  }
  const std::vector<double> t = numbers("translation", 3, {0, 0, 0});
  const std::vector<double> q = numbers("rotation", 4, {0, 0, 0, 1});  // x, y, z, w
  const std::vector<double> s = numbers("scale", 3, {1, 1, 1});
  const glm::dquat rotation = glm::normalize(glm::dquat(q[3], q[0], q[1], q[2]));
  m = glm::mat4_cast(rotation);
  for (int c = 0; c < 3; ++c) m[c] *= s[std::size_t(c)];
  m[3] = glm::dvec4(t[0], t[1], t[2], 1.0);
  return m;
}

double number_or(const Json& object, const char* key, double fallback) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : fallback;
}

// The lens of glTF camera `index` on a node; false (with a warning) when it is not one glTF
// allows: yfov in (0, pi), ymag and xmag non-zero.
bool read_lens(const std::filesystem::path& path, const Json& camera, std::size_t index, FileCamera& out) {
  const std::string type = camera.contains("type") && camera["type"].is_string() ? camera["type"].get<std::string>() : "";
  const std::string where = "glTF camera " + std::to_string(index) + ": ";
  if (type == "perspective" && camera.contains("perspective") && camera["perspective"].is_object()) {
    const Json& p = camera["perspective"];
    const double yfov = number_or(p, "yfov", 0.0), aspect = number_or(p, "aspectRatio", 0.0);
    if (!(yfov > 0.0 && yfov < 3.14159) || !std::isfinite(aspect) || aspect < 0.0) {
      warn(path, where + "yfov must lie between 0 and pi (and aspectRatio be positive); camera left out");
      return false;
    }
    out.yfov_degrees = yfov * 180.0 / 3.14159265358979323846;
    out.aspect = aspect;
    return true;
  }
  if (type == "orthographic" && camera.contains("orthographic") && camera["orthographic"].is_object()) {
    const Json& o = camera["orthographic"];
    const double xmag = std::abs(number_or(o, "xmag", 0.0)), ymag = std::abs(number_or(o, "ymag", 0.0));
    if (!(ymag > 0.0 && xmag > 0.0) || !std::isfinite(xmag) || !std::isfinite(ymag)) {
      warn(path, where + "xmag and ymag must be non-zero numbers; camera left out");
      return false;
    }
    out.orthographic = true;
    out.ortho_height = 2.0 * ymag;  // ymag is half the view's height
    out.aspect = xmag / ymag;
    return true;
  }
  warn(path, where + "type must be perspective or orthographic, with its object; camera left out");
  return false;
}

}  // namespace

std::vector<FileCamera> check_gltf_document(const std::filesystem::path& path, const ImportOptions& options) {
  const std::string text = read_json_text(path);
  bool too_deep = false;
  const Json doc = Json::parse(
      text,
      [&](int depth, Json::parse_event_t, Json&) {
        if (depth > kMaxJsonNesting) too_deep = true;
        return !too_deep;  // drop the rest: it is refused anyway
      },
      /*allow_exceptions=*/false);
  if (too_deep) fail(path, "glTF: JSON nested deeper than " + std::to_string(kMaxJsonNesting) + " levels");
  if (doc.is_discarded() || !doc.is_object()) return {};  // not JSON: assimp says what is wrong

  for (const Json& buffer : array_at(doc, "buffers")) {
    if (!buffer.is_object() || !buffer.contains("uri") || !buffer["uri"].is_string()) continue;
    const std::string uri = buffer["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) continue;
    const std::filesystem::path file = path.parent_path() / decode_uri(uri);
    if (const std::string problem = input_file_problem(file); !problem.empty())
      fail(path, "glTF buffer " + file.string() + ": " + problem);
  }

  const Json& nodes = array_at(doc, "nodes");
  const Json& meshes = array_at(doc, "meshes");
  const std::size_t n = nodes.size();
  std::vector<std::vector<std::size_t>> children(n);
  std::vector<std::size_t> parents(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!nodes[i].is_object() || !nodes[i].contains("children")) continue;
    const Json& list = nodes[i]["children"];
    if (!list.is_array()) continue;
    for (const Json& c : list) {
      const long long child = index_in(c, n);
      if (child < 0) fail(path, "glTF: node " + std::to_string(i) + " lists a child that does not exist");
      children[i].push_back(std::size_t(child));
      ++parents[std::size_t(child)];
    }
  }
  // Paths from the scene's roots to each node; roots as assimp takes them: the default
  // scene's nodes, else every node without a parent.
  std::vector<std::uint64_t> paths(n, 0);
  const Json& scenes = array_at(doc, "scenes");
  const long long chosen = doc.contains("scene") ? index_in(doc["scene"], scenes.size()) : (scenes.empty() ? -1 : 0);
  if (chosen >= 0 && scenes[std::size_t(chosen)].is_object() && scenes[std::size_t(chosen)].contains("nodes")) {
    const Json& roots = scenes[std::size_t(chosen)]["nodes"];
    if (roots.is_array())
      for (const Json& r : roots)
        if (const long long root = index_in(r, n); root >= 0) paths[std::size_t(root)] = saturating_add(paths[std::size_t(root)], 1);
  } else {
    for (std::size_t i = 0; i < n; ++i)
      if (parents[i] == 0) paths[i] = 1;
  }
  // Kahn's order: a node is finished once all its parents are; nodes never finished lie on a cycle.
  std::vector<std::size_t> waiting = parents, ready, depth(n, 0);
  // Each node's world transform along the first path that reaches it (instanced cameras are
  // taken once).
  std::vector<glm::dmat4> world(n, glm::dmat4(1.0));
  std::vector<std::uint8_t> placed(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (paths[i] > 0 && nodes[i].is_object()) {
      world[i] = local_transform(nodes[i]);
      placed[i] = 1;
    }
  for (std::size_t i = 0; i < n; ++i)
    if (waiting[i] == 0) ready.push_back(i);
  std::size_t finished = 0;
  std::uint64_t instances = 0, triangles = 0;
  while (!ready.empty()) {
    const std::size_t i = ready.back();
    ready.pop_back();
    ++finished;
    if (depth[i] > kMaxNodeDepth)
      fail(path, "glTF: the node hierarchy is deeper than " + std::to_string(kMaxNodeDepth) + " levels");
    instances = saturating_add(instances, paths[i]);
    if (nodes[i].is_object() && nodes[i].contains("mesh"))
      if (const long long m = index_in(nodes[i]["mesh"], meshes.size()); m >= 0 && meshes[std::size_t(m)].is_object())
        triangles = saturating_add(triangles, saturating_mul(paths[i], mesh_triangles(doc, meshes[std::size_t(m)])));
    for (const std::size_t c : children[i]) {
      if (placed[i] && !placed[c] && nodes[c].is_object()) {
        world[c] = world[i] * local_transform(nodes[c]);
        placed[c] = 1;
      }
      paths[c] = saturating_add(paths[c], paths[i]);
      depth[c] = std::max(depth[c], depth[i] + 1);
      if (--waiting[c] == 0) ready.push_back(c);
    }
  }
  if (finished < n) fail(path, "glTF: the node hierarchy has a cycle (a node is its own ancestor)");
  if (instances > kMaxNodeInstances)
    fail(path, "glTF: nodes instanced through the hierarchy number " +
                   (instances == std::numeric_limits<std::uint64_t>::max() ? std::string("over 2^64")
                                                                           : std::to_string(instances)) +
                   ", more than the limit of " + std::to_string(kMaxNodeInstances));
  check_triangle_limit(path, triangles, options, "instanced triangles");

  std::vector<FileCamera> cameras;
  const Json& lenses = array_at(doc, "cameras");
  for (std::size_t i = 0; i < n; ++i) {
    if (!placed[i] || !nodes[i].contains("camera")) continue;
    const long long c = index_in(nodes[i]["camera"], lenses.size());
    if (c < 0 || !lenses[std::size_t(c)].is_object()) continue;
    const Json& lens = lenses[std::size_t(c)];
    FileCamera camera;
    if (!read_lens(path, lens, std::size_t(c), camera)) continue;
    camera.world_from_camera = rigid_part(world[i]);
    bool finite = true;
    for (int column = 0; column < 4; ++column)
      for (int row = 0; row < 3; ++row) finite = finite && std::isfinite(camera.world_from_camera[column][row]);
    if (!finite) {  // a zero scale or a NaN on the node path: no orientation to take
      warn(path, "glTF camera on node " + std::to_string(i) + ": its node transform is degenerate; camera left out");
      continue;
    }
    if (lens.contains("name") && lens["name"].is_string()) camera.camera_name = lens["name"].get<std::string>();
    camera.name = nodes[i].contains("name") && nodes[i]["name"].is_string() ? nodes[i]["name"].get<std::string>()
                                                                            : camera.camera_name;
    if (camera.name.empty()) camera.name = "camera" + std::to_string(cameras.size());
    cameras.push_back(std::move(camera));
  }
  return cameras;
}

}  // namespace lw::import_detail
