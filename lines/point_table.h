#pragma once
// Finding bitwise-equal 3D points among many in one pass (segment ends that meet, repeated
// segments): an open-addressing table of ids, keyed by what the caller compares. Cheaper than
// sorting the points (tens of thousands of segment ends in the suggestive contours' extraction
// and in visibility's runs), and the answers do not depend on any order but the ids'.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include <glm/glm.hpp>

namespace lw::detail {

// Points equal under == on each coordinate (so 0.0 and -0.0 are one) hash alike.
inline std::uint64_t point_hash(const glm::dvec3& p) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull;
  for (int k = 0; k < 3; ++k) {
    const double c = p[k] + 0.0;  // -0.0 + 0.0 is +0.0
    std::uint64_t bits;
    std::memcpy(&bits, &c, sizeof bits);
    h = (h ^ bits) * 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  }
  return h;
}

// Ids (below 2^32 - 1) by a key the caller hashes and compares: find_or_insert returns the id
// first inserted with a key equal to the given one's, inserting that one when there is none.
class IdTable {
 public:
  explicit IdTable(std::size_t count) {
    std::size_t capacity = 16;
    while (capacity < 2 * count) capacity *= 2;
    slots_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
  }
  // At most `count` (the constructor's) distinct keys. same_key(a, b): ids a and b have one key.
  template <typename SameKey>
  std::uint32_t find_or_insert(std::uint64_t hash, std::uint32_t id, const SameKey& same_key) {
    for (std::size_t i = hash & mask_;; i = (i + 1) & mask_) {
      if (slots_[i] == kEmpty) {
        slots_[i] = id;
        return id;
      }
      if (same_key(slots_[i], id)) return slots_[i];
    }
  }

 private:
  static constexpr std::uint32_t kEmpty = ~0u;
  std::vector<std::uint32_t> slots_;
  std::size_t mask_ = 0;
};

}  // namespace lw::detail
