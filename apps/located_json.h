#pragma once
// JSON read with the line of every key kept, so a reader of the document can name file, line
// and key in each error ("scene.json:12: unknown key 'colour' in lines[0]"); and the walker
// that checks types and keys against what a section may hold. Scene files use it (apps/scene.cpp).
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "apps/numbers.h"
#include "geometry/error.h"

namespace lw::scene_json {

using Json = nlohmann::ordered_json;

// A key as one JSON-pointer token ("~" -> "~0", "/" -> "~1").
std::string pointer_token(const std::string& key);

struct LocatedJson {
  Json root;
  std::map<std::string, int> lines;  // JSON pointer ("/lines/0/color") -> line of its key or value
};

// Parses `text` (comments allowed); throws InputError "FILE:LINE: ..." for syntax errors and
// duplicate keys.
LocatedJson parse_located_json(const std::string& text, const std::string& file);

// A value in the document with its place: JSON pointer (for the line), and the path as a
// reader writes it ("lines[0].color").
struct Node {
  const Json& value;
  std::string pointer;
  std::string path;
};

class SceneReader {
 public:
  SceneReader(const LocatedJson& doc, std::string file) : doc_(doc), file_(std::move(file)) {}

  std::string where(const Node& node) const {
    // An element's own line, else the nearest enclosing one that has a line.
    std::string pointer = node.pointer;
    while (true) {
      const auto it = doc_.lines.find(pointer);
      if (it != doc_.lines.end()) return file_ + ":" + std::to_string(it->second);
      const std::size_t slash = pointer.rfind('/');
      if (slash == std::string::npos) return file_;
      pointer = pointer.substr(0, slash);
    }
  }
  [[noreturn]] void fail(const Node& node, const std::string& message) const {
    throw InputError(where(node) + ": " + message);
  }

  Node child(const Node& node, const std::string& key) const {
    return {node.value.at(key), node.pointer + "/" + pointer_token(key),
            node.path.empty() ? key : node.path + "." + key};
  }
  Node element(const Node& node, std::size_t i) const {
    return {node.value.at(i), node.pointer + "/" + std::to_string(i), node.path + "[" + std::to_string(i) + "]"};
  }

  static const char* type_name(const Json& v) {
    if (v.is_null()) return "null";
    if (v.is_boolean()) return "true/false";
    if (v.is_number()) return "a number";
    if (v.is_string()) return "a string";
    if (v.is_array()) return "a list";
    return "an object";
  }
  [[noreturn]] void wrong_type(const Node& node, const std::string& expected) const {
    fail(node, label(node) + ": expected " + expected + ", got " + type_name(node.value));
  }
  static std::string label(const Node& node) { return node.path.empty() ? "the scene" : node.path; }

  void expect_object(const Node& node) const {
    if (!node.value.is_object()) wrong_type(node, "an object {...}");
  }
  // A number in [lo, hi], finite (JSON has no NaN, but 1e999 reads as infinity).
  double number(const Node& node, double lo = -std::numeric_limits<double>::max(),
                double hi = std::numeric_limits<double>::max()) const {
    if (!node.value.is_number()) wrong_type(node, "a number");
    const double v = node.value.get<double>();
    const std::string problem = number_problem(v, lo, hi);
    if (!problem.empty()) fail(node, label(node) + ": " + problem);
    return v;
  }
  std::string string(const Node& node) const {
    if (!node.value.is_string()) wrong_type(node, "a string");
    return node.value.get<std::string>();
  }
  bool boolean(const Node& node) const {
    if (!node.value.is_boolean()) wrong_type(node, "true or false");
    return node.value.get<bool>();
  }
  glm::dvec3 vec3(const Node& node, double limit = kMaxCoordinate) const {
    if (!node.value.is_array() || node.value.size() != 3) wrong_type(node, "a list of three numbers [x, y, z]");
    glm::dvec3 v;
    for (std::size_t i = 0; i < 3; ++i) v[int(i)] = number(element(node, i), -limit, limit);
    return v;
  }
  std::vector<std::string> strings(const Node& node) const {  // "a" or ["a", "b"]
    if (node.value.is_string()) return {node.value.get<std::string>()};
    if (!node.value.is_array()) wrong_type(node, "a string or a list of strings");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < node.value.size(); ++i) out.push_back(string(element(node, i)));
    return out;
  }

  // Refuses keys outside `known`, suggesting the nearest known key.
  void check_keys(const Node& node, const std::vector<std::string>& known) const;

  const std::string& file() const { return file_; }

 private:
  const LocatedJson& doc_;
  std::string file_;
};

// "frame_margin" and "frame-margin" are one key.
std::string canonical_key(std::string key);

}  // namespace lw::scene_json
