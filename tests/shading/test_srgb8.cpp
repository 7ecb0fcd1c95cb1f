// The 8-bit sRGB encoder every raster and PDF image goes through: the exact level (the nearest
// to 255 x the sRGB curve, in double) for every input, without powf.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry/math.h"
#include "shading/srgb8.h"

namespace lw {
namespace {

int exact_level(float linear) {
  return int(std::floor(srgb_from_linear(double(linear)) * 255.0 + 0.5));
}

TEST(Srgb8, IsTheExactLevelEverywhere) {
  // A dense sweep, and both sides of every level's boundary, to the float.
  int wrong = 0;
  for (int i = 0; i <= 4'000'000; ++i) {
    const float v = float(i) / 4'000'000.0f;
    wrong += srgb8_from_linear(v) != exact_level(v);
  }
  for (int k = 1; k < 256; ++k) {
    const float boundary = float(linear_from_srgb((double(k) - 0.5) / 255.0));
    float v = boundary;
    for (int step = 0; step < 8; ++step) v = std::nextafter(v, 0.0f);
    for (int step = 0; step < 16; ++step, v = std::nextafter(v, 1.0f)) wrong += srgb8_from_linear(v) != exact_level(v);
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(srgb8_from_linear(0.2141f), 128);  // just over sRGB 0.5
  EXPECT_EQ(srgb8_from_linear(0.5f), 188);
}

TEST(Srgb8, ClampsOutOfRangeAndNan) {
  EXPECT_EQ(srgb8_from_linear(-1.0f), 0);
  EXPECT_EQ(srgb8_from_linear(0.0f), 0);
  EXPECT_EQ(srgb8_from_linear(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(srgb8_from_linear(1.0f), 255);
  EXPECT_EQ(srgb8_from_linear(7.0f), 255);
  EXPECT_EQ(srgb8_from_linear(std::numeric_limits<float>::infinity()), 255);
}

}  // namespace
}  // namespace lw
