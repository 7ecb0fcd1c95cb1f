#include "shading/palette.h"

#include <fstream>
#include <sstream>

#include "geometry/error.h"
#include "geometry/file_policy.h"
#include "geometry/math.h"

namespace lw {
namespace {

// More than any pixel-art palette holds; a larger list is a wrong file (an image, a log).
constexpr std::size_t kMaxPaletteColors = 256;

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

glm::vec3 from_bytes(int r, int g, int b) {
  return {linear_from_srgb(float(r) / 255.0f), linear_from_srgb(float(g) / 255.0f), linear_from_srgb(float(b) / 255.0f)};
}

bool parse_hex(const std::string& word, glm::vec3& out) {
  const std::string hex = !word.empty() && word[0] == '#' ? word.substr(1) : word;
  if (hex.size() != 6) return false;
  int v[3];
  for (int i = 0; i < 3; ++i) {
    const std::string pair = hex.substr(std::size_t(2 * i), 2);
    if (pair.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) return false;
    v[i] = std::stoi(pair, nullptr, 16);
  }
  out = from_bytes(v[0], v[1], v[2]);
  return true;
}

}  // namespace

std::vector<glm::vec3> parse_palette(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  std::vector<glm::vec3> colors;
  int number = 0;
  bool gpl = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    const std::string where = file + ":" + std::to_string(number) + ": ";
    if (number == 1 && t.rfind("GIMP Palette", 0) == 0) {
      gpl = true;
      continue;
    }
    if (t.empty()) continue;
    if (gpl) {
      if (t[0] == '#' || t.rfind("Name:", 0) == 0 || t.rfind("Columns:", 0) == 0) continue;
      std::istringstream words(t);
      int r = -1, g = -1, b = -1;
      if (!(words >> r >> g >> b) || r < 0 || r > 255 || g < 0 || g > 255 || b < 0 || b > 255)
        throw InputError(where + "expected a GIMP palette colour 'R G B [name]' with R, G, B in 0..255, got '" + t + "'");
      colors.push_back(from_bytes(r, g, b));
    } else {
      if (t[0] == ';' || t.rfind("//", 0) == 0) continue;
      glm::vec3 c;
      const std::string word = t.substr(0, t.find_first_of(" \t"));
      if (!parse_hex(word, c))
        throw InputError(where + "expected a hex colour 'rrggbb' or '#rrggbb' (or a GIMP palette, first line "
                                 "'GIMP Palette'), got '" + t + "'");
      colors.push_back(c);
    }
    if (colors.size() > kMaxPaletteColors)
      throw InputError(where + "over " + std::to_string(kMaxPaletteColors) + " colours: not a pixel-art palette");
  }
  if (colors.empty()) throw InputError(file + ": the palette holds no colours");
  return colors;
}

std::vector<glm::vec3> read_palette_file(const std::filesystem::path& path) {
  check_input_file(path, "--palette");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": --palette: cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_palette(text.str(), path.string());
}

}  // namespace lw
