#pragma once
// A uniform grid of 2D points over their bounding box, about two points per cell, for nearest
// and k-nearest queries: the plotter's chain merging (ends near ends) and path ordering (the
// nearest path end to the pen, 2-opt candidates). Entries can die (the caller says which); dead
// ones are dropped from their cell when met.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace lw {

class PointGrid {
 public:
  PointGrid(const std::vector<glm::dvec2>& points, const std::vector<std::uint32_t>& ids) { build(points, ids); }

  void build(const std::vector<glm::dvec2>& points, const std::vector<std::uint32_t>& ids) {
    points_ = &points;
    glm::dvec2 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
    for (std::uint32_t id : ids) {
      lo = glm::min(lo, points[id]);
      hi = glm::max(hi, points[id]);
    }
    if (ids.empty()) lo = hi = glm::dvec2(0.0);
    const glm::dvec2 extent = glm::max(hi - lo, glm::dvec2(1e-9));
    const double target_cells = std::clamp(double(ids.size()) / 2.0, 1.0, 4.0e6);
    cell_ = std::max(std::sqrt(extent.x * extent.y / target_cells), 1e-6);
    cell_ = std::max(cell_, std::max(extent.x, extent.y) / 4096.0);
    origin_ = lo;
    nx_ = int(extent.x / cell_) + 1;
    ny_ = int(extent.y / cell_) + 1;
    cells_.assign(std::size_t(nx_) * std::size_t(ny_), {});
    for (std::uint32_t id : ids) cells_[index(cell_of(points[id]))].push_back(id);
    built_count_ = ids.size();
  }

  std::size_t built_count() const { return built_count_; }

  // The nearest live entry to q, or npos when none is left.
  template <class Alive>
  std::uint32_t nearest(glm::dvec2 q, Alive alive) {
    const glm::ivec2 c = cell_of(q);
    double best = std::numeric_limits<double>::max();
    std::uint32_t best_id = npos;
    const int max_ring = std::max(nx_, ny_);
    for (int r = 0; r <= max_ring; ++r) {
      if (best_id != npos && (r - 1) * cell_ > best) break;
      for_ring(c, r, [&](std::vector<std::uint32_t>& cell) {
        for (std::size_t k = 0; k < cell.size();) {
          const std::uint32_t id = cell[k];
          if (!alive(id)) {
            cell[k] = cell.back();
            cell.pop_back();
            continue;
          }
          const double d = glm::length((*points_)[id] - q);
          if (d < best) {
            best = d;
            best_id = id;
          }
          ++k;
        }
      });
    }
    return best_id;
  }

  // Up to k entries nearest q for which keep(id) holds, nearest first.
  template <class Keep>
  std::vector<std::uint32_t> k_nearest(glm::dvec2 q, std::size_t k, Keep keep) const {
    std::vector<std::pair<double, std::uint32_t>> found;
    const glm::ivec2 c = cell_of(q);
    const int max_ring = std::max(nx_, ny_);
    for (int r = 0; r <= max_ring; ++r) {
      if (found.size() >= k && (r - 1) * cell_ > found[k - 1].first) break;
      for_ring(c, r, [&](const std::vector<std::uint32_t>& cell) {
        for (std::uint32_t id : cell)
          if (keep(id)) found.emplace_back(glm::length((*points_)[id] - q), id);
      });
      std::sort(found.begin(), found.end());
      if (found.size() > k) found.resize(k);
    }
    std::vector<std::uint32_t> out;
    for (auto& f : found) out.push_back(f.second);
    return out;
  }

  static constexpr std::uint32_t npos = std::numeric_limits<std::uint32_t>::max();

 private:
  glm::ivec2 cell_of(glm::dvec2 p) const {
    const glm::dvec2 t = (p - origin_) / cell_;
    return {std::clamp(int(std::floor(t.x)), 0, nx_ - 1), std::clamp(int(std::floor(t.y)), 0, ny_ - 1)};
  }
  std::size_t index(glm::ivec2 c) const { return std::size_t(c.y) * std::size_t(nx_) + std::size_t(c.x); }

  // Calls f on every cell at Chebyshev distance r from c that lies in the grid.
  template <class F>
  void for_ring(glm::ivec2 c, int r, F f) const {
    auto* self = const_cast<PointGrid*>(this);
    auto visit = [&](int x, int y) {
      if (x >= 0 && y >= 0 && x < nx_ && y < ny_) f(self->cells_[index({x, y})]);
    };
    if (r == 0) return visit(c.x, c.y);
    for (int x = c.x - r; x <= c.x + r; ++x) {
      visit(x, c.y - r);
      visit(x, c.y + r);
    }
    for (int y = c.y - r + 1; y <= c.y + r - 1; ++y) {
      visit(c.x - r, y);
      visit(c.x + r, y);
    }
  }

  const std::vector<glm::dvec2>* points_ = nullptr;
  glm::dvec2 origin_{0.0};
  double cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::uint32_t>> cells_;
  std::size_t built_count_ = 0;
};

}  // namespace lw
