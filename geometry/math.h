#pragma once
// Small facts used all over the tree, each written once: pi and angle units, the sRGB transfer
// curve, 2D cross products, and file-name extensions.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include <glm/glm.hpp>

namespace lw {

inline constexpr double kPi = std::numbers::pi;

// Written as degrees * pi / 180 (not degrees * (pi / 180)): the rounding every drawing was made with.
constexpr double radians(double degrees) { return degrees * kPi / 180.0; }
constexpr double degrees(double radians) { return radians * 180.0 / kPi; }

// The sRGB transfer curve (IEC 61966-2-1), in the precision of the caller: images encode in
// float, SVG colours in double. Inputs are clamped to [0, 1].
template <typename T>
T srgb_from_linear(T linear) {
  const T c = std::clamp(linear, T(0), T(1));
  return c <= T(0.0031308) ? T(12.92) * c : T(1.055) * std::pow(c, T(1) / T(2.4)) - T(0.055);
}
template <typename T>
T linear_from_srgb(T srgb) {
  const T c = std::clamp(srgb, T(0), T(1));
  return c <= T(0.04045) ? c / T(12.92) : std::pow((c + T(0.055)) / T(1.055), T(2.4));
}

// z of the 3D cross product of two image-plane vectors: > 0 when b turns anticlockwise from a
// (in y-up axes; clockwise on screen, where y points down).
inline double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// ".OBJ" -> ".obj": formats are chosen by extension, whatever its case.
inline std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace lw
