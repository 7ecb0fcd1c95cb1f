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

}  // namespace lw
