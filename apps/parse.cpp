#include "apps/parse.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "apps/numbers.h"
#include "geometry/error.h"
#include "shading/palette.h"
#include "shading/shade.h"

namespace lw {

namespace {

bool parse_double(const std::string& s, double& out) {
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  while (begin < end && *begin == ' ') ++begin;
  if (begin < end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i)
    if (i == s.size() || s[i] == sep) {
      parts.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  return parts;
}

}  // namespace

ImageSize parse_size(const std::string& option, const std::string& text) {
  std::string t = text;
  for (char& c : t)
    if (c == 'X') c = 'x';
  const auto parts = split(t, 'x');
  double w = 0, h = 0;
  if (parts.size() != 2 || !parse_double(parts[0], w) || !parse_double(parts[1], h) || w != std::floor(w) ||
      h != std::floor(h) || w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
    throw InputError(option + " " + text + ": expected WIDTHxHEIGHT in pixels, e.g. 2048x1536 (1 to " +
                     std::to_string(kMaxImageSide) + " each)");
  return {int(w), int(h)};
}

glm::dvec3 parse_vec3(const std::string& option, const std::string& text) {
  const auto parts = split(text, ',');
  glm::dvec3 v(0.0);
  if (parts.size() != 3 || !parse_double(parts[0], v.x) || !parse_double(parts[1], v.y) || !parse_double(parts[2], v.z))
    throw InputError(option + " " + text + ": expected three numbers x,y,z, e.g. 1,2.5,-3");
  for (int i = 0; i < 3; ++i) check_number(option + " " + text + ": coordinate", v[i], -kMaxCoordinate, kMaxCoordinate);
  return v;
}

void apply_palette(const std::string& text, PixelateParams& p) {
  if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos) {
    const long n = text.size() > 4 ? 100000 : std::stol(text);
    if (n < 1 || n > 256) throw InputError("--palette " + text + ": a colour count must be in 1..256 (or give a palette file)");
    p.palette_colors = int(n);
    return;
  }
  p.palette = read_palette_file(text);
}

}  // namespace lw
