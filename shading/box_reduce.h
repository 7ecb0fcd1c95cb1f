#pragma once
// Shrinking an image by a whole factor while it is decoded row by row, so memory follows the
// size the render can use, not the size the file claims (a 2 MB PNG of 16384^2 RGBA16 pixels
// would otherwise take 4 GB as floats). Each output pixel is the mean of its factor x factor
// block (fewer at the right and bottom edges). Header-only: the OpenImageIO plugin uses it too.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace lw {

// The smallest whole factor that brings both sides within max_side.
inline int reduction_factor(long long width, long long height, int max_side) {
  const long long side = std::max(width, height);
  return int(std::max<long long>(1, (side + max_side - 1) / max_side));
}

class BoxReducer {
 public:
  BoxReducer(int width, int height, int channels, int factor)
      : width_(width), channels_(channels), factor_(factor), out_width_((width + factor - 1) / factor),
        out_height_((height + factor - 1) / factor),
        sums_(std::size_t(out_width_) * std::size_t(out_height_) * std::size_t(channels), 0.0f),
        counts_(std::size_t(out_width_) * std::size_t(out_height_), 0) {}

  // Row y of the source: width x channels samples.
  void add_row(int y, const float* row) {
    const std::size_t out_row = std::size_t(y / factor_) * std::size_t(out_width_);
    for (int x = 0; x < width_; ++x) {
      const std::size_t o = out_row + std::size_t(x / factor_);
      ++counts_[o];
      for (int c = 0; c < channels_; ++c)
        sums_[o * std::size_t(channels_) + std::size_t(c)] += row[std::size_t(x) * std::size_t(channels_) + std::size_t(c)];
    }
  }

  // The means, out_width x out_height x channels; the reducer is spent.
  std::vector<float> take() {
    for (std::size_t o = 0; o < counts_.size(); ++o)
      for (int c = 0; c < channels_; ++c)
        sums_[o * std::size_t(channels_) + std::size_t(c)] /= float(std::max(1, counts_[o]));
    return std::move(sums_);
  }
  int out_width() const { return out_width_; }
  int out_height() const { return out_height_; }

 private:
  int width_, channels_, factor_, out_width_, out_height_;
  std::vector<float> sums_;
  std::vector<int> counts_;
};

}  // namespace lw
