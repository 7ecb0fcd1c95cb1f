#include "shading/srgb8.h"

#include <array>
#include <cmath>
#include <limits>

#include "geometry/math.h"

namespace lw {

namespace {

// 4096 buckets over [0, 1]; a bucket (1/4096 = 2.4e-4 wide) is narrower than the closest two
// level boundaries are in linear light (1 / (255 x 12.92) = 3.0e-4, on the curve's steepest,
// linear part), so it holds at most one boundary: the bucket's first level, plus one past it.
constexpr int kBuckets = 4096;

struct Srgb8Tables {
  std::array<float, 257> lowest{};                  // lowest[k]: the least linear value of level k
  std::array<std::uint8_t, kBuckets + 1> first{};   // the level at each bucket's start
};

Srgb8Tables make_tables() {
  Srgb8Tables t;
  t.lowest[0] = -std::numeric_limits<float>::infinity();
  for (int k = 1; k < 256; ++k) {
    // The smallest float whose level is k: where 255 x srgb crosses k - 0.5 (rounding up).
    float x = float(linear_from_srgb((double(k) - 0.5) / 255.0));
    const auto level = [](float v) { return int(std::floor(srgb_from_linear(double(v)) * 255.0 + 0.5)); };
    while (level(x) >= k) x = std::nextafter(x, 0.0f);
    while (level(x) < k) x = std::nextafter(x, 2.0f);
    t.lowest[std::size_t(k)] = x;
  }
  t.lowest[256] = std::numeric_limits<float>::infinity();
  int k = 0;
  for (int i = 0; i <= kBuckets; ++i) {
    const float start = float(i) / float(kBuckets);
    while (start >= t.lowest[std::size_t(k + 1)]) ++k;
    t.first[std::size_t(i)] = std::uint8_t(k);
  }
  return t;
}

// Made at start-up (a few thousand steps), so the encoder has no guard to check per channel.
const Srgb8Tables kTables = make_tables();

}  // namespace

std::uint8_t srgb8_from_linear(float linear) {
  if (!(linear > 0.0f)) return 0;
  if (linear >= 1.0f) return 255;
  const Srgb8Tables& t = kTables;
  const std::uint8_t k = t.first[std::size_t(linear * float(kBuckets))];
  return std::uint8_t(k + (linear >= t.lowest[std::size_t(k) + 1] ? 1 : 0));
}

}  // namespace lw
