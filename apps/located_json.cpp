#include "apps/located_json.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <iterator>

namespace lw::scene_json {

std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

namespace {

// Byte offset -> 1-based line, by binary search over the line starts.
class LineIndex {
 public:
  explicit LineIndex(const std::string& text) : text_(text) {
    starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') starts_.push_back(i + 1);
  }
  int line_of(std::size_t offset) const {
    const auto it = std::upper_bound(starts_.begin(), starts_.end(), offset);
    return int(it - starts_.begin());
  }
  // The line of the last character before `end` that is not white space: where the token the
  // parser just read ends (the lexer may have read one character past a number).
  int line_of_token_before(std::size_t end) const {
    std::size_t i = std::min(end, text_.size());
    while (i > 0 && std::isspace(static_cast<unsigned char>(text_[i - 1]))) --i;
    return line_of(i == 0 ? 0 : i - 1);
  }

 private:
  const std::string& text_;
  std::vector<std::size_t> starts_;
};

// A char iterator that remembers how far the parser has read, so SAX events know where they
// are (nlohmann's SAX interface passes no position except for errors).
struct TrackingIterator {
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;
  const char* at = nullptr;
  const char** furthest = nullptr;
  reference operator*() const { return *at; }
  TrackingIterator& operator++() {
    ++at;
    if (at > *furthest) *furthest = at;
    return *this;
  }
  TrackingIterator operator++(int) {
    TrackingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const TrackingIterator& other) const { return at == other.at; }
  bool operator!=(const TrackingIterator& other) const { return at != other.at; }
};


// Builds the document like nlohmann's own DOM parser, recording the line of every key and
// array element, and refusing duplicate keys (JSON allows them; a scene almost never means it).
class LocatingSax {
 public:
  LocatingSax(LocatedJson& out, const LineIndex& lines, const char* begin, const char** furthest,
              const std::string& file)
      : out_(out), lines_(lines), begin_(begin), furthest_(furthest), file_(file) {}

  bool null() { return value(Json(nullptr)); }
  bool boolean(bool v) { return value(Json(v)); }
  bool number_integer(Json::number_integer_t v) { return value(Json(v)); }
  bool number_unsigned(Json::number_unsigned_t v) { return value(Json(v)); }
  bool number_float(Json::number_float_t v, const std::string&) { return value(Json(v)); }
  bool string(std::string& v) { return value(Json(v)); }
  bool binary(Json::binary_t&) { return value(Json()); }
  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(std::string& k) {
    Json& object = *stack_.back();
    const std::string pointer = paths_.back() + "/" + pointer_token(k);
    if (object.contains(k))
      throw InputError(file_ + ":" + std::to_string(line_now()) + ": duplicate key '" + k + "'");
    key_ = k;
    out_.lines[pointer] = line_now();
    return true;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) {
    // nlohmann's message starts "[json.exception.parse_error.101] parse error at line L, column
    // C: "; keep what follows, with our own file:line in front.
    std::string message = e.what();
    const std::size_t column = message.find("column ");
    if (column != std::string::npos) {
      const std::size_t colon = message.find(": ", column);
      if (colon != std::string::npos) message = message.substr(colon + 2);
    }
    // The token the parser stopped at ends at `position`; at the end of the text that is the
    // last line with something on it.
    throw InputError(file_ + ":" + std::to_string(lines_.line_of_token_before(position)) + ": JSON syntax error: " +
                     message);
  }

 private:
  int line_now() const { return lines_.line_of_token_before(std::size_t(*furthest_ - begin_)); }

  // Places v in the open container (or as the root); returns its slot and pointer.
  std::pair<Json*, std::string> place(Json v) {
    if (stack_.empty()) {
      out_.root = std::move(v);
      out_.lines[""] = line_now();
      return {&out_.root, ""};
    }
    Json& parent = *stack_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      const std::string pointer = paths_.back() + "/" + std::to_string(parent.size() - 1);
      out_.lines[pointer] = line_now();
      return {&parent.back(), pointer};
    }
    parent[key_] = std::move(v);
    return {&parent[key_], paths_.back() + "/" + pointer_token(key_)};
  }
  bool value(Json v) {
    place(std::move(v));
    return true;
  }
  bool open(Json container) {
    // Scenes nest a few levels; each level keeps its JSON pointer, so 100,000 levels would
    // keep 100,000 pointers of up to 200,000 characters (gigabytes) before anything was read.
    if (stack_.size() >= kMaxNesting)
      throw InputError(file_ + ":" + std::to_string(line_now()) + ": lists and objects nested deeper than " +
                       std::to_string(kMaxNesting) + " levels");
    auto [slot, pointer] = place(std::move(container));
    stack_.push_back(slot);
    paths_.push_back(pointer);
    return true;
  }
  bool close() {
    stack_.pop_back();
    paths_.pop_back();
    return true;
  }

  static constexpr std::size_t kMaxNesting = 64;
  LocatedJson& out_;
  const LineIndex& lines_;
  const char* begin_;
  const char** furthest_;
  std::string file_;
  std::vector<Json*> stack_;
  std::vector<std::string> paths_;
  std::string key_;
};


std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}


}  // namespace

LocatedJson parse_located_json(const std::string& text, const std::string& file) {
  LocatedJson out;
  const LineIndex lines(text);
  const char* furthest = text.data();
  LocatingSax sax(out, lines, text.data(), &furthest, file);
  TrackingIterator first{text.data(), &furthest}, last{text.data() + text.size(), &furthest};
  Json::sax_parse(first, last, &sax, nlohmann::detail::input_format_t::json, true, /*ignore_comments=*/true);
  return out;
}

// "frame_margin" and "frame-margin" are one key.
std::string canonical_key(std::string key) {
  std::replace(key.begin(), key.end(), '_', '-');
  return key;
}

void SceneReader::check_keys(const Node& node, const std::vector<std::string>& known) const {
  for (const auto& item : node.value.items()) {
    const std::string key = canonical_key(item.key());
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string best;
    std::size_t best_distance = SIZE_MAX;
    for (const std::string& k : known) {
      const std::size_t d = edit_distance(key, k);
      if (d < best_distance) best = k, best_distance = d;
    }
    if (best_distance > 2 || best_distance >= key.size()) best.clear();  // only close matches
    std::string message = "unknown key '" + item.key() + "'";
    if (!node.path.empty()) message += " in " + node.path;
    if (!best.empty()) message += " (did you mean '" + best + "'?)";
    fail(child(node, item.key()), message);
  }
}

}  // namespace lw::scene_json
