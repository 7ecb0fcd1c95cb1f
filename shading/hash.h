#pragma once
// Integer hashing for the sample jitter (gbuffer.cpp) and the hatch strokes' placement
// (hatch_field.cpp): the same numbers on every machine and thread count, so images repeat.
#include <cstdint>

namespace lw {

// Wellons' "lowbias32" integer mixer: every input bit affects every output bit.
inline std::uint32_t mix32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// The top 24 bits of a hash as a number in [0, 1): exact in float and double alike.
inline double unit_interval(std::uint32_t h) { return double(h >> 8) * (1.0 / 16777216.0); }

}  // namespace lw
