#pragma once
// A binary raster of line pixels, row 0 at the top (image space, geometry/camera.h), for
// measuring the GL outlines against the exact lines.
#include <cstdint>
#include <vector>

namespace lw {

struct LineMask {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> on;  // width*height, 1 = line pixel

  LineMask() = default;
  LineMask(int w, int h) : width(w), height(h), on(std::size_t(w) * std::size_t(h), 0) {}
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  bool at(int x, int y) const { return on[std::size_t(y) * std::size_t(width) + std::size_t(x)] != 0; }
  void set(int x, int y) { on[std::size_t(y) * std::size_t(width) + std::size_t(x)] = 1; }
  std::size_t count() const {
    std::size_t n = 0;
    for (const std::uint8_t v : on) n += v;
    return n;
  }
};

}  // namespace lw
