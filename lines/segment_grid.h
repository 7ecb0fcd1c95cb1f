#pragma once
// A spatial hash of 2D segments for "which segments pass near this point": chain tidying's
// cover test (lines/chain_tidy.cpp) and the plotter's overlap removal (lines/plot_paths.cpp).
// The caller keeps the segments and gives each an id; the grid keeps only ids, by cell.
//
// Invariant: a segment is registered in the cell of each of its samples no farther apart than
// one cell (and of both ends), so every point within cell / 2 of a segment lies in one of the
// 3x3 cells around a registered one, and for_each_near(q) meets every segment within cell / 2
// of q. Every segment it meets is within 2 sqrt(2) cells of q (a registered cell holds a point
// of the segment). A segment that later shrinks (a trimmed end) stays where it is: the cells
// then over-cover it, never under-cover.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace lw {

class SegmentGrid {
 public:
  // cell: the side of a cell, at least twice the farthest distance a query will ask about.
  explicit SegmentGrid(double cell) : cell_(cell) {}

  double cell() const { return cell_; }

  void insert(std::uint32_t id, glm::dvec2 a, glm::dvec2 b) {
    const int steps = int(std::ceil(glm::length(b - a) / cell_));
    std::uint64_t last = ~0ull;  // a straight segment never comes back to a cell it has left
    for (int k = 0; k <= steps; ++k) {
      const glm::dvec2 p = steps ? a + (b - a) * (double(k) / steps) : a;
      const std::uint64_t key = key_of(p);
      if (key == last) continue;
      last = key;
      cells_[key].push_back(id);
    }
  }

  // Calls fn(id) for the segments registered in the 3x3 cells around q, row by row and in
  // insertion order within a cell, until fn returns true (a segment may come more than once,
  // from several cells). Returns false, calling nothing, where more than max_nearby
  // registrations are there (a point where thousands of strands meet, when the caller would
  // rather skip it than do quadratic work); else true.
  template <class Fn>
  bool for_each_near(glm::dvec2 q, Fn&& fn, std::size_t max_nearby = std::numeric_limits<std::size_t>::max()) const {
    std::array<const std::vector<std::uint32_t>*, 9> near{};
    std::size_t count = 0, k = 0;
    const std::int64_t cx = cell_index(q.x), cy = cell_index(q.y);
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const auto it = cells_.find(pack(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        near[k++] = &it->second;
        count += it->second.size();
      }
    if (count > max_nearby) return false;
    for (std::size_t i = 0; i < k; ++i)
      for (const std::uint32_t id : *near[i])
        if (fn(id)) return true;
    return true;
  }

 private:
  std::int64_t cell_index(double x) const { return std::int64_t(std::floor(x / cell_)); }
  static std::uint64_t pack(std::int64_t x, std::int64_t y) {
    return (std::uint64_t(x) << 32) ^ (std::uint64_t(y) & 0xffffffffull);
  }
  std::uint64_t key_of(glm::dvec2 p) const { return pack(cell_index(p.x), cell_index(p.y)); }

  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

// The same cells and the same for_each_near as SegmentGrid, for segments all known before the
// first query (chain tidying registers every segment of a round, then asks): the ids sit in
// one array, cell by cell in insertion order, found through an open-addressing table of the
// cells, instead of a vector per cell in a node-based map (whose allocations and lookups were
// most of tidying's time on a drawing with 18k segments). ends(id) gives segment id's (a, b).
class StaticSegmentGrid {
 public:
  template <class Ends>
  StaticSegmentGrid(double cell, std::size_t count, const Ends& ends) : cell_(cell) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> entries;  // (cell slot, id) in insertion order
    entries.reserve(2 * count);
    std::size_t capacity = 16;
    while (capacity < 4 * count) capacity *= 2;
    keys_.assign(capacity, 0);
    cell_of_slot_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
    std::vector<std::uint32_t> sizes;
    for (std::size_t id = 0; id < count; ++id) {
      const auto [a, b] = ends(std::uint32_t(id));
      const int steps = int(std::ceil(glm::length(b - a) / cell_));
      std::uint64_t last = ~0ull;  // a straight segment never comes back to a cell it has left
      for (int k = 0; k <= steps; ++k) {
        const glm::dvec2 p = steps ? a + (b - a) * (double(k) / steps) : a;
        const std::uint64_t key = pack(cell_index(p.x), cell_index(p.y));
        if (key == last) continue;
        last = key;
        std::size_t slot = slot_of(key);
        if (cell_of_slot_[slot] == kEmpty) {
          if (2 * (sizes.size() + 1) > keys_.size()) {  // keep the table at most half full
            grow();
            slot = slot_of(key);
          }
          keys_[slot] = key;
          cell_of_slot_[slot] = std::uint32_t(sizes.size());
          sizes.push_back(0);
        }
        ++sizes[cell_of_slot_[slot]];
        entries.emplace_back(cell_of_slot_[slot], std::uint32_t(id));
      }
    }
    offsets_.assign(sizes.size() + 1, 0);
    for (std::size_t c = 0; c < sizes.size(); ++c) offsets_[c + 1] = offsets_[c] + sizes[c];
    ids_.resize(entries.size());
    std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
    for (const auto& [c, id] : entries) ids_[fill[c]++] = id;
  }

  double cell() const { return cell_; }

  // As SegmentGrid::for_each_near: the 3x3 cells around q row by row, insertion order within a
  // cell, until fn returns true; false, calling nothing, past max_nearby registrations.
  template <class Fn>
  bool for_each_near(glm::dvec2 q, Fn&& fn, std::size_t max_nearby = std::numeric_limits<std::size_t>::max()) const {
    std::array<std::uint32_t, 9> near{};
    std::size_t count = 0, k = 0;
    const std::int64_t cx = cell_index(q.x), cy = cell_index(q.y);
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const std::uint32_t c = cell_of_slot_[slot_of(pack(cx + dx, cy + dy))];
        if (c == kEmpty) continue;
        near[k++] = c;
        count += offsets_[c + 1] - offsets_[c];
      }
    if (count > max_nearby) return false;
    for (std::size_t i = 0; i < k; ++i)
      for (std::uint32_t j = offsets_[near[i]]; j < offsets_[near[i] + 1]; ++j)
        if (fn(ids_[j])) return true;
    return true;
  }

 private:
  static constexpr std::uint32_t kEmpty = ~0u;
  std::int64_t cell_index(double x) const { return std::int64_t(std::floor(x / cell_)); }
  static std::uint64_t pack(std::int64_t x, std::int64_t y) {
    return (std::uint64_t(x) << 32) ^ (std::uint64_t(y) & 0xffffffffull);
  }
  // The slot holding key, or the empty slot where it would go.
  std::size_t slot_of(std::uint64_t key) const {
    std::size_t i = std::size_t((key * 0x9e3779b97f4a7c15ull) >> 20) & mask_;
    while (cell_of_slot_[i] != kEmpty && keys_[i] != key) i = (i + 1) & mask_;
    return i;
  }
  void grow() {
    std::vector<std::uint64_t> keys(2 * keys_.size(), 0);
    std::vector<std::uint32_t> cells(2 * keys_.size(), kEmpty);
    keys_.swap(keys);
    cell_of_slot_.swap(cells);
    mask_ = keys_.size() - 1;
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (cells[i] != kEmpty) {
        const std::size_t slot = slot_of(keys[i]);
        keys_[slot] = keys[i];
        cell_of_slot_[slot] = cells[i];
      }
  }

  double cell_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> cell_of_slot_;  // per slot: the cell's index, or kEmpty
  std::size_t mask_ = 0;
  std::vector<std::uint32_t> offsets_, ids_;  // cell c's ids: ids_[offsets_[c], offsets_[c + 1])
};

}  // namespace lw
