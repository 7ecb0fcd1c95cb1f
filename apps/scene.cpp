// Scene files: the located JSON document (apps/located_json.h) read section by section
// (meshes, cameras, light, lines, outputs, render options), each checked against what it may
// hold and turned into a Scene.
#include "apps/scene.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "apps/located_json.h"
#include "geometry/error.h"
#include "geometry/file_policy.h"
#include "geometry/suggest.h"
#include "lines/line_types.h"
#include "shading/image.h"

namespace lw {
namespace fs = std::filesystem;

namespace {

using scene_json::canonical_key;
using scene_json::Json;
using scene_json::Node;
using scene_json::SceneReader;

// ---- values ----

std::string number_text(const Json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  const double d = v.get<double>();
  if (d == std::floor(d) && std::abs(d) < 1e15) return std::to_string(static_cast<long long>(d));
  return v.dump();
}

std::string scalar_text(const SceneReader& r, const Node& node) {
  if (node.value.is_string()) return node.value.get<std::string>();
  if (node.value.is_number()) return number_text(node.value);
  if (node.value.is_boolean()) return node.value.get<bool>() ? "true" : "false";
  r.wrong_type(node, "a string, a number or true/false");
}

const std::vector<RenderOptionInfo>& option_table() {
  static const std::vector<RenderOptionInfo> table = render_options();
  return table;
}

const RenderOptionInfo* find_option(const std::string& key) {
  for (const RenderOptionInfo& o : option_table())
    if (o.name == key) return &o;
  return nullptr;
}

std::vector<std::string> option_names() {
  std::vector<std::string> names;
  for (const RenderOptionInfo& o : option_table()) names.push_back(o.name);
  return names;
}

// A scene value as the command line's words for option `info`: flags take true/false; lists
// become one word per value for options given several times (-o), else "a,b,c" (vectors,
// line types) or "WxH" for size; "ortho": true means --ortho 0 (fit), false perspective.
std::optional<SceneOption> option_from_json(const SceneReader& r, const Node& node, const RenderOptionInfo& info) {
  SceneOption option{info.name, {}, r.where(node)};
  const Json& v = node.value;
  if (info.flag) {
    option.values.push_back(r.boolean(node) ? "true" : "false");
    return option;
  }
  if (info.name == "ortho" && v.is_boolean()) {
    if (v.get<bool>()) option.values.push_back("0");  // false: no value, but still beats layers below
    return option;
  }
  if (v.is_array()) {
    if (info.multiple) {
      for (std::size_t i = 0; i < v.size(); ++i) option.values.push_back(scalar_text(r, r.element(node, i)));
    } else {
      std::string joined;
      const char* separator = info.name == "size" ? "x" : ",";
      for (std::size_t i = 0; i < v.size(); ++i) joined += (i ? separator : "") + scalar_text(r, r.element(node, i));
      option.values.push_back(joined);
    }
    return option;
  }
  if (v.is_boolean()) r.wrong_type(node, "a value for --" + info.name);
  option.values.push_back(scalar_text(r, node));
  return option;
}

// Reads every key of `node` that is a render option into `out` (the caller checked the keys).
void read_options(const SceneReader& r, const Node& node, const std::vector<std::string>& skip,
                  std::vector<SceneOption>& out) {
  for (const auto& item : node.value.items()) {
    const std::string key = canonical_key(item.key());
    if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
    const RenderOptionInfo* info = find_option(key);
    if (info == nullptr) continue;
    if (auto option = option_from_json(r, r.child(node, item.key()), *info)) out.push_back(std::move(*option));
  }
}

fs::path resolve(const fs::path& base, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() || base.empty() ? p : base / p;
}

glm::vec4 color_from_json(const SceneReader& r, const Node& node) {
  if (node.value.is_string()) return parse_scene_color(node.value.get<std::string>(), r.where(node) + ": " + node.path);
  if (!node.value.is_array() || (node.value.size() != 3 && node.value.size() != 4))
    r.wrong_type(node, "a colour \"#rrggbb\" or [r, g, b] in 0..1");
  glm::vec4 c(1.0f);
  for (std::size_t i = 0; i < node.value.size(); ++i) {
    const double x = r.number(r.element(node, i));
    if (!(x >= 0.0 && x <= 1.0)) r.fail(r.element(node, i), node.path + ": colour components must be in 0..1");
    c[int(i)] = i < 3 ? linear_from_srgb(float(x)) : float(x);
  }
  return c;
}

ShadeStyle style_from_json(const SceneReader& r, const Node& node) {
  const std::string name = r.string(node);
  try {
    return parse_shade_style(name.c_str());
  } catch (const InputError&) {
    const std::vector<std::string_view> styles{"toon", "gooch", "hatch", "pixel", "flat", "diffuse"};
    r.fail(node, node.path + ": unknown style '" + name + "' (expected toon, gooch, hatch, pixel, flat or diffuse)" +
                     did_you_mean(name, styles));
  }
}

// ---- sections ----

const std::vector<std::string> kLookKeys = {"style", "color", "levels"};

SceneLook read_look(const SceneReader& r, const Node& node, std::string object) {
  SceneLook look;
  look.object = std::move(object);
  look.where = r.where(node) + ": " + node.path;
  if (node.value.contains("style")) look.style = style_from_json(r, r.child(node, "style"));
  if (node.value.contains("color")) look.color = glm::vec3(color_from_json(r, r.child(node, "color")));
  if (node.value.contains("levels")) {
    const Node levels = r.child(node, "levels");
    const double n = r.number(levels);
    if (n != std::floor(n) || n < 2 || n > 64) r.fail(levels, levels.path + ": expected a whole number from 2 to 64");
    look.levels = int(n);
  }
  return look;
}

glm::dmat4 transform_from_json(const SceneReader& r, const Node& node) {
  glm::dmat4 m(1.0);
  if (node.value.contains("translate")) m = glm::translate(m, r.vec3(r.child(node, "translate")));
  if (node.value.contains("rotate")) {
    const glm::dvec3 degrees = r.vec3(r.child(node, "rotate"), 1e6);
    // Rotate about X first, then Y, then Z: world_from_file = T * Rz * Ry * Rx * S.
    m = glm::rotate(m, glm::radians(degrees.z), glm::dvec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(degrees.y), glm::dvec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(degrees.x), glm::dvec3(1, 0, 0));
  }
  if (node.value.contains("scale")) {
    const Node scale = r.child(node, "scale");
    const glm::dvec3 s = scale.value.is_number() ? glm::dvec3(r.number(scale, -1e9, 1e9)) : r.vec3(scale, 1e9);
    if (!(s.x != 0 && s.y != 0 && s.z != 0)) r.fail(scale, scale.path + ": scale must not be zero");
    m = glm::scale(m, s);
  }
  return m;
}

// "objects": {"name": {"style": ..., "color": ..., "levels": ...}, ...}
void read_object_looks(const SceneReader& r, const Node& objects, std::vector<SceneLook>& out) {
  r.expect_object(objects);
  for (const auto& item : objects.value.items()) {
    const Node object = r.child(objects, item.key());
    r.expect_object(object);
    r.check_keys(object, kLookKeys);
    out.push_back(read_look(r, object, item.key()));
  }
}

SceneMesh read_mesh(const SceneReader& r, const Node& node, const fs::path& base) {
  SceneMesh mesh;
  mesh.where = r.where(node) + ": " + node.path;
  if (node.value.is_string()) {
    mesh.file = resolve(base, node.value.get<std::string>());
  } else {
    r.expect_object(node);
    r.check_keys(node, {"file", "translate", "rotate", "scale", "style", "color", "levels", "objects"});
    if (!node.value.contains("file")) r.fail(node, node.path + ": missing key 'file'");
    mesh.file = resolve(base, r.string(r.child(node, "file")));
    mesh.world_from_file = transform_from_json(r, node);
    if (node.value.contains("style") || node.value.contains("color") || node.value.contains("levels"))
      mesh.looks.push_back(read_look(r, node, ""));
    if (node.value.contains("objects")) read_object_looks(r, r.child(node, "objects"), mesh.looks);
  }
  if (!fs::is_regular_file(mesh.file)) r.fail(node, node.path + ": no such mesh file " + mesh.file.string());
  return mesh;
}

const std::vector<std::string> kCameraKeys = {"name", "view", "azimuth", "elevation", "fov", "ortho", "eye",
                                              "target", "up", "frame-margin", "camera", "focal-length", "sensor"};

SceneCamera read_camera(const SceneReader& r, const Node& node, std::string name) {
  r.expect_object(node);
  r.check_keys(node, kCameraKeys);
  SceneCamera camera;
  camera.where = r.where(node);
  camera.name = std::move(name);
  if (node.value.contains("name")) camera.name = r.string(r.child(node, "name"));
  if (camera.name.empty() || camera.name.find_first_of("/\\{}") != std::string::npos)
    r.fail(node, node.path + ": a camera needs a name without / \\ { } (it goes into file names)");
  read_options(r, node, {"name"}, camera.options);
  return camera;
}

SceneOutput read_output(const SceneReader& r, const Node& node) {
  SceneOutput output;
  output.where = r.where(node) + ": " + node.path;
  const auto add_files = [&](const Node& files) {
    for (const std::string& f : r.strings(files)) output.files.push_back(f);
  };
  if (node.value.is_string()) {
    add_files(node);
    return output;
  }
  r.expect_object(node);
  std::vector<std::string> known = option_names();
  known.erase(std::remove(known.begin(), known.end(), "output"), known.end());
  known.insert(known.end(), {"file", "files", "objects"});
  r.check_keys(node, known);
  if (node.value.contains("objects")) read_object_looks(r, r.child(node, "objects"), output.looks);
  if (node.value.contains("file")) add_files(r.child(node, "file"));
  if (node.value.contains("files")) add_files(r.child(node, "files"));
  if (output.files.empty()) r.fail(node, node.path + ": an output needs 'file' (or 'files')");
  if (node.value.contains("style")) {
    const Node style = r.child(node, "style");
    output.styles = r.strings(style);
    for (const std::string& s : output.styles)
      if (s != "none") style_from_json(r, Node{Json(s), style.pointer, style.path});
  }
  read_options(r, node, {"style"}, output.options);
  return output;
}

// What a line set's range is called, and what the words mean as ranges.
struct Visibility {
  const char* word;
  int qi_min, qi_max;
};
constexpr Visibility kVisibilities[] = {{"visible", 0, 0}, {"hidden", 1, kAllHiddenQi}, {"all", 0, kAllHiddenQi}};

std::optional<Visibility> visibility_named(const std::string& word) {
  for (const Visibility& v : kVisibilities)
    if (word == v.word) return v;
  return std::nullopt;
}

LineSetRequest read_line_set(const SceneReader& r, const Node& node) {
  r.expect_object(node);
  r.check_keys(node, {"name", "types", "visibility", "qi", "objects", "color", "width", "dash", "taper",
                      "depth-width", "hidden"});
  LineSetRequest request;
  LineSet& set = request.set;
  request.where = r.where(node) + ": " + node.path;
  std::string list;
  if (node.value.contains("types")) {
    const Node types = r.child(node, "types");
    for (const std::string& t : r.strings(types)) list += (list.empty() ? "" : ",") + t;
    try {
      set.types = parse_line_types(list);
    } catch (const InputError& e) {
      r.fail(types, types.path + ": " + e.what());
    }
    request.types_given = true;
  }
  // The range: "visibility", or "qi" [min, max] (or one level), or the old "hidden": true.
  const int ranges = int(node.value.contains("visibility")) + int(node.value.contains("qi")) +
                     int(node.value.contains("hidden"));
  if (ranges > 1)
    r.fail(node, node.path + ": give one of 'visibility', 'qi' and 'hidden' (they all choose the hidden levels)");
  if (node.value.contains("visibility")) {
    const Node visibility = r.child(node, "visibility");
    const std::string word = r.string(visibility);
    const std::optional<Visibility> v = visibility_named(word);
    if (!v)
      r.fail(visibility, visibility.path + ": unknown visibility '" + word + "' (expected visible, hidden or all)" +
                             did_you_mean(word, std::vector<std::string_view>{"visible", "hidden", "all"}));
    set.qi_min = v->qi_min, set.qi_max = v->qi_max;
  }
  if (node.value.contains("qi")) {
    const Node qi = r.child(node, "qi");
    const auto level = [&](const Node& n) {
      const double v = r.number(n, 0, kAllHiddenQi);
      if (v != std::floor(v)) r.fail(n, n.path + ": a QI level is a whole number of surfaces");
      return int(v);
    };
    if (qi.value.is_number()) {
      set.qi_min = set.qi_max = level(qi);
    } else {
      if (!qi.value.is_array() || qi.value.size() != 2) r.wrong_type(qi, "[min, max] (surfaces in front, 0 = visible) or one level");
      set.qi_min = level(r.element(qi, 0));
      set.qi_max = level(r.element(qi, 1));
      if (set.qi_min > set.qi_max)
        r.fail(qi, qi.path + ": min " + std::to_string(set.qi_min) + " is over max " + std::to_string(set.qi_max));
    }
  }
  if (node.value.contains("hidden") && r.boolean(r.child(node, "hidden"))) set.qi_min = 1, set.qi_max = kAllHiddenQi;
  if (node.value.contains("objects")) {
    const Node objects = r.child(node, "objects");
    request.objects = r.strings(objects);
    if (request.objects.empty()) r.fail(objects, objects.path + ": name at least one object (leave it out for every object)");
  }
  if (node.value.contains("color")) set.color = color_from_json(r, r.child(node, "color"));
  if (node.value.contains("width")) {
    const Node width = r.child(node, "width");
    set.width_px = r.number(width);
    if (!(*set.width_px > 0 && *set.width_px < 1000)) r.fail(width, width.path + ": width must be in (0, 1000) px");
  }
  if (node.value.contains("dash")) {
    const Node dash = r.child(node, "dash");
    if (!dash.value.is_array()) r.wrong_type(dash, "a list of lengths [on, off, ...] in px");
    std::vector<double> lengths;
    for (std::size_t i = 0; i < dash.value.size(); ++i) {
      // Dashes shorter than 0.01 px would split a stroke into billions of pieces.
      lengths.push_back(r.number(r.element(dash, i), 0.01, 10000.0));
    }
    set.dash_px = lengths;
  }
  if (node.value.contains("taper")) set.taper_px = r.number(r.child(node, "taper"), 0.0, 10000.0);
  for (const char* key : {"depth-width", "depth_width"})  // one key, as every option's two spellings
    if (node.value.contains(key)) set.far_factor = r.number(r.child(node, key), 0.01, 10.0);
  set.name = node.value.contains("name") ? r.string(r.child(node, "name"))
                                         : default_line_set_name(list, set.qi_min, set.qi_max);
  if (set.name.empty()) r.fail(r.child(node, "name"), node.path + ".name: must not be empty");
  return request;
}


}  // namespace

std::string default_line_set_name(const std::string& types, int qi_min, int qi_max) {
  std::string range = "qi " + std::to_string(qi_min) + ".." + std::to_string(qi_max);
  for (const Visibility& v : kVisibilities)
    if (qi_min == v.qi_min && qi_max == v.qi_max) range = v.word;
  return (types.empty() ? std::string("lines") : types) + " " + range;
}

LineSetRequest parse_line_set(const std::string& text) {
  const std::string what = "--line-set '" + text + "'";
  LineSetRequest request;
  request.where = what;
  LineSet& set = request.set;
  const auto fail = [&](const std::string& message) -> void { throw InputError(what + ": " + message); };
  const auto number = [&](const std::string& key, const std::string& value, double lo, double hi) {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size()) fail(key + "=" + value + ": expected a number");
    const std::string problem = number_problem(v, lo, hi);
    if (!problem.empty()) fail(key + "=" + value + ": " + problem);
    return v;
  };
  const auto level = [&](const std::string& value) {
    const double v = number("qi", value, 0, kAllHiddenQi);
    if (v != std::floor(v)) fail("qi=" + value + ": a QI level is a whole number of surfaces");
    return int(v);
  };
  const auto split = [](const std::string& list, char separator) {
    std::vector<std::string> parts;
    std::size_t at = 0;
    while (true) {
      const std::size_t next = list.find(separator, at);
      parts.push_back(list.substr(at, next == std::string::npos ? std::string::npos : next - at));
      if (next == std::string::npos) return parts;
      at = next + 1;
    }
  };
  static const std::vector<std::string_view> keys{"name",  "types", "visibility", "qi",    "objects",
                                                  "color", "width", "dash",       "taper", "depth-width"};
  std::string types, range_key;
  std::vector<std::string> seen;
  for (const std::string& field : split(text, ';')) {
    if (field.empty()) continue;  // "a=1;;b=2" and a trailing ';'
    const std::size_t eq = field.find('=');
    if (eq == std::string::npos) fail("'" + field + "': expected key=value (keys: name, types, visibility, qi, objects, color, width, dash, taper, depth-width)");
    std::string key = field.substr(0, eq);
    const std::string value = field.substr(eq + 1);
    if (key == "colour") key = "color";
    if (std::find(keys.begin(), keys.end(), key) == keys.end())
      fail("unknown key '" + key + "'" + did_you_mean(key, keys) +
           " (keys: name, types, visibility, qi, objects, color, width, dash, taper, depth-width)");
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) fail("'" + key + "' is given twice");
    seen.push_back(key);
    if (key == "name") {
      if (value.empty()) fail("name=: must not be empty");
      set.name = value;
    } else if (key == "types") {
      try {
        set.types = parse_line_types(value);
      } catch (const InputError& e) {
        fail(std::string("types=") + value + ": " + e.what());
      }
      types = value;
      request.types_given = true;
    } else if (key == "visibility" || key == "qi") {
      if (!range_key.empty()) fail("give visibility or qi, not both (visibility is a name for a qi range)");
      range_key = key;
      if (key == "visibility") {
        const std::optional<Visibility> v = visibility_named(value);
        if (!v)
          fail("visibility=" + value + ": expected visible, hidden or all" +
               did_you_mean(value, std::vector<std::string_view>{"visible", "hidden", "all"}));
        set.qi_min = v->qi_min, set.qi_max = v->qi_max;
      } else {
        const std::size_t dots = value.find("..");
        if (dots == std::string::npos) {
          set.qi_min = set.qi_max = level(value);
        } else {
          set.qi_min = level(value.substr(0, dots));
          const std::string max = value.substr(dots + 2);
          set.qi_max = max.empty() ? kAllHiddenQi : level(max);
          if (set.qi_min > set.qi_max)
            fail("qi=" + value + ": min " + std::to_string(set.qi_min) + " is over max " + std::to_string(set.qi_max));
        }
      }
    } else if (key == "objects") {
      for (const std::string& name : split(value, ','))
        if (!name.empty()) request.objects.push_back(name);
      if (request.objects.empty()) fail("objects=: name at least one object (leave it out for every object)");
    } else if (key == "color") {
      std::string hex = value;
      if (hex.size() == 4 && hex[0] == '#') hex = std::string("#") + hex[1] + hex[1] + hex[2] + hex[2] + hex[3] + hex[3];
      set.color = parse_scene_color(hex, what + ": color");
    } else if (key == "width") {
      set.width_px = number(key, value, 0.01, 999.0);
    } else if (key == "dash") {
      std::vector<double> lengths;
      if (value != "none")
        for (const std::string& d : split(value, ',')) lengths.push_back(number(key, d, 0.01, 10000.0));
      set.dash_px = lengths;
    } else if (key == "taper") {
      set.taper_px = number(key, value, 0.0, 10000.0);
    } else if (key == "depth-width") {
      set.far_factor = number(key, value, 0.01, 10.0);
    }
  }
  if (set.name.empty()) set.name = default_line_set_name(types, set.qi_min, set.qi_max);
  return request;
}

glm::vec4 parse_scene_color(const std::string& text, const std::string& where) {
  const auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  if ((text.size() == 7 || text.size() == 9) && text[0] == '#') {
    glm::vec4 c(1.0f);
    bool ok = true;
    for (std::size_t i = 0; i + 1 < text.size(); i += 2) {
      const int hi = hex(text[i + 1]), lo = hex(text[i + 2]);
      ok = ok && hi >= 0 && lo >= 0;
      const float v = float(hi * 16 + lo) / 255.0f;
      c[int(i / 2)] = i / 2 < 3 ? linear_from_srgb(v) : v;
    }
    if (ok) return c;
  }
  throw InputError(where + ": bad colour '" + text + "' (use \"#rrggbb\" or [r, g, b] in 0..1)");
}

Scene parse_scene(const std::string& text, const fs::path& file) {
  const std::string name = file.string();
  const scene_json::LocatedJson doc = scene_json::parse_located_json(text, name);
  const SceneReader r(doc, name);
  const Node root{doc.root, "", ""};
  r.expect_object(root);
  const fs::path base = file.parent_path();

  std::vector<std::string> known = option_names();
  known.insert(known.end(), {"meshes", "cameras", "light", "outputs", "turntable", "objects"});
  r.check_keys(root, known);

  Scene scene;
  scene.file = file;
  if (root.value.contains("meshes")) {
    const Node meshes = r.child(root, "meshes");
    if (meshes.value.is_string() || meshes.value.is_object()) {
      scene.meshes.push_back(read_mesh(r, meshes, base));
    } else {
      if (!meshes.value.is_array()) r.wrong_type(meshes, "a list of mesh files or {\"file\": ...} objects");
      for (std::size_t i = 0; i < meshes.value.size(); ++i) scene.meshes.push_back(read_mesh(r, r.element(meshes, i), base));
    }
  }
  if (root.value.contains("objects")) read_object_looks(r, r.child(root, "objects"), scene.looks);
  if (root.value.contains("cameras")) {
    const Node cameras = r.child(root, "cameras");
    if (cameras.value.is_object()) {
      for (const auto& item : cameras.value.items()) scene.cameras.push_back(read_camera(r, r.child(cameras, item.key()), item.key()));
    } else {
      if (!cameras.value.is_array()) r.wrong_type(cameras, "a list of cameras or an object {name: camera}");
      for (std::size_t i = 0; i < cameras.value.size(); ++i)
        scene.cameras.push_back(read_camera(r, r.element(cameras, i), "camera" + std::to_string(i)));
    }
    std::set<std::string> names;  // O(n log n): a scene may hold 100,000 cameras
    for (const SceneCamera& camera : scene.cameras)
      if (!names.insert(camera.name).second)
        throw InputError(camera.where + ": two cameras are named '" + camera.name + "'");
  }
  // "light": {direction, ambient, shadows} is the options light, ambient and shadows (so the
  // command line beats them as it beats every key); "light": [x, y, z] is --light itself.
  if (root.value.contains("light") && root.value.at("light").is_object()) {
    const Node light = r.child(root, "light");
    r.check_keys(light, {"direction", "ambient", "shadows"});
    if (light.value.contains("direction")) {
      const Node direction = r.child(light, "direction");
      const glm::dvec3 d = r.vec3(direction);
      if (!(glm::length(d) > 0)) r.fail(direction, direction.path + ": must not be zero");
      char value[96];
      std::snprintf(value, sizeof value, "%.9g,%.9g,%.9g", d.x, d.y, d.z);
      scene.options.push_back({"light", {value}, r.where(direction)});
    }
    if (light.value.contains("ambient")) {
      const Node ambient = r.child(light, "ambient");
      const double a = r.number(ambient);
      if (!(a >= 0 && a <= 1)) r.fail(ambient, ambient.path + ": must be in 0..1");
      scene.options.push_back({"ambient", {scalar_text(r, ambient)}, r.where(ambient)});
    }
    if (light.value.contains("shadows"))
      scene.options.push_back({"shadows", {r.boolean(r.child(light, "shadows")) ? "true" : "false"}, r.where(r.child(light, "shadows"))});
  }
  // Line sets draw what they select (apply_line_sets makes extraction and visibility find it);
  // --lines or --line-set on the command line replaces them.
  if (root.value.contains("lines") && root.value.at("lines").is_array()) {
    const Node lines = r.child(root, "lines");
    for (const char* key : {"line-set", "line_set"})
      if (root.value.contains(key))
        r.fail(r.child(root, key), std::string(key) + ": give the line sets once, as \"lines\": [...] or as \"line-set\"");
    for (std::size_t i = 0; i < lines.value.size(); ++i) scene.line_sets.push_back(read_line_set(r, r.element(lines, i)));
  }
  for (const char* key : {"outputs", "output"}) {
    if (!root.value.contains(key)) continue;
    if (!scene.outputs.empty()) r.fail(r.child(root, key), "give either 'outputs' or 'output', not both");
    const Node outputs = r.child(root, key);
    if (outputs.value.is_array()) {
      for (std::size_t i = 0; i < outputs.value.size(); ++i) scene.outputs.push_back(read_output(r, r.element(outputs, i)));
    } else {
      scene.outputs.push_back(read_output(r, outputs));
    }
  }
  if (root.value.contains("turntable")) {
    const Node turntable = r.child(root, "turntable");
    const double n = r.number(turntable);
    if (n != std::floor(n) || n < 1 || n > 100000) r.fail(turntable, "turntable: expected a whole number of frames, 1 or more");
    scene.turntable = int(n);
    scene.turntable_where = r.where(turntable);
  }
  // Every other top-level key is a render option; paths in them resolve against the file.
  std::vector<SceneOption> options;
  read_options(r, root, {"lines", "output", "outputs", "light"}, options);
  if (root.value.contains("light") && !root.value.at("light").is_object())
    if (const RenderOptionInfo* info = find_option("light"))
      if (auto option = option_from_json(r, r.child(root, "light"), *info)) options.push_back(*option);
  if (root.value.contains("lines") && !root.value.at("lines").is_array()) {
    const RenderOptionInfo* info = find_option("lines");
    if (info != nullptr)
      if (auto option = option_from_json(r, r.child(root, "lines"), *info)) options.push_back(*option);
  }
  for (SceneOption& option : options) {
    if (option.name == "texture")
      for (std::string& v : option.values) v = resolve(base, v).string();
    // A palette file (not a colour count) is found beside the scene, as a texture.
    if (option.name == "palette")
      for (std::string& v : option.values)
        if (v.find_first_not_of("0123456789") != std::string::npos) v = resolve(base, v).string();
  }
  scene.options.insert(scene.options.begin(), options.begin(), options.end());
  return scene;
}

Scene read_scene(const fs::path& file) {
  check_input_file(file, "scene file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot read the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), file);
}

}  // namespace lw
