#pragma once
// Image: a float RGBA buffer in linear colour with premultiplied alpha, row 0 at the top.
// 8-bit files get the sRGB transfer curve on write; EXR keeps the linear floats.
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

namespace lw {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<glm::vec4> pixels;  // width*height, row-major from the top

  Image() = default;
  Image(int w, int h, glm::vec4 fill = glm::vec4(0.0f))
      : width(w), height(h), pixels(std::size_t(w) * std::size_t(h), fill) {}
  glm::vec4& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  const glm::vec4& at(int x, int y) const {
    return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
  }
};

struct ImageWriteOptions {
  double dpi = 0;       // 0: leave unset; otherwise written as the file's resolution
  int bits = 8;         // 8 or 16 for PNG/TIFF; EXR is always half/float linear
  bool alpha = true;    // false: composite over white and write RGB
};

float srgb_from_linear(float linear);
float linear_from_srgb(float srgb);

// Writes PNG, TIFF, EXR or JPEG (by extension) atomically; throws InputError on failure.
void write_image(const Image& image, const std::filesystem::path& path,
                 const ImageWriteOptions& options = {});

// Reads any image OpenImageIO knows into linear premultiplied RGBA (8-bit files are taken as
// sRGB). Throws InputError naming the file.
Image read_image(const std::filesystem::path& path);

}  // namespace lw
