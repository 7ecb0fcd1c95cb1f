#pragma once
// Parsers for option values; each throws InputError naming the option and the bad value.
#include <string>

#include <glm/glm.hpp>

namespace lw {

struct ImageSize {
  int width = 0, height = 0;
};

// "2048x1536" (also "2048X1536"); both sides 1..kMaxImageSide (apps/numbers.h).
ImageSize parse_size(const std::string& option, const std::string& text);
// "x,y,z" with finite numbers, each within +-kMaxCoordinate.
glm::dvec3 parse_vec3(const std::string& option, const std::string& text);

}  // namespace lw
