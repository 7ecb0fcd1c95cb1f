#pragma once
// Parsers for option values; each throws InputError naming the option and the bad value.
#include <string>

#include <glm/glm.hpp>

namespace lw {

struct PixelateParams;  // shading/shade.h

struct ImageSize {
  int width = 0, height = 0;
};

// "2048x1536" (also "2048X1536"); both sides 1..kMaxImageSide (apps/numbers.h).
ImageSize parse_size(const std::string& option, const std::string& text);
// "x,y,z" with finite numbers, each within +-kMaxCoordinate.
glm::dvec3 parse_vec3(const std::string& option, const std::string& text);

// --palette N (a colour count for median cut, 1..256) or FILE (a GIMP .gpl or hex list), into
// p.palette_colors or p.palette; render and preview share it.
void apply_palette(const std::string& text, PixelateParams& p);

}  // namespace lw
