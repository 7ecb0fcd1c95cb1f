#pragma once
// Image: a float RGBA buffer in linear colour with premultiplied alpha, row 0 at the top.
// 8-bit files get the sRGB transfer curve on write; EXR keeps the linear floats.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/math.h"

namespace lw {

// The largest image side any output can take: cairo's surfaces (strokes on PNG, PDF, the SVG
// underlay) stop at 32767 pixels, so the options and page sizes stop there too.
inline constexpr int kMaxImageSide = 32767;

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

// Writes PNG, TIFF, EXR or JPEG (by extension) atomically; throws InputError on failure.
// PNG is written natively; the other formats load the OpenImageIO plugin on first use.
void write_image(const Image& image, const std::filesystem::path& path,
                 const ImageWriteOptions& options = {});

// A raster file written a band of rows at a time, top to bottom, so a print-size image never
// has to be held whole: PNG by PngRowWriter (png_io.h), TIFF, EXR and JPEG through the
// OpenImageIO plugin's scanline output. The file is the one write_image makes of the whole
// image. Writes `path` directly (the format by its extension): callers wrap it in
// write_atomically. Throws InputError on failure.
class ImageRowWriter {
 public:
  ImageRowWriter(const std::filesystem::path& path, int width, int height, const ImageWriteOptions& options);
  ~ImageRowWriter();
  ImageRowWriter(const ImageRowWriter&) = delete;
  ImageRowWriter& operator=(const ImageRowWriter&) = delete;
  // The next rows.height rows (rows.width must be the image's).
  void write(const Image& rows);
  // After the last row: completes the file.
  void finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};
// The PNG file write_image would write for a .png path, in memory (for standard output).
std::string encode_png_file(const Image& image, const ImageWriteOptions& options = {});

// Reads PNG (natively) or any image OpenImageIO knows (through its plugin, loaded on first
// use) into linear premultiplied RGBA; integer files are taken as sRGB. Throws InputError
// naming the file.
Image read_image(const std::filesystem::path& path);
// A texture: as read_image, but reduced by a whole factor (box filter, while decoding) until
// neither side passes max_side, and at most 4 channels decoded, so memory follows what the
// render can use rather than what the file claims.
Image read_texture(const std::filesystem::path& path, int max_side);

// What an image file stores, without colour conversion, scaled to 8 bits: for tools and tests
// that compare files.
struct StoredImage {
  int width = 0;
  int height = 0;
  int channels = 0;  // 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
  int bits = 8;      // the file's sample size
  double dpi = 0;    // 0 when the file does not say
  std::vector<std::uint8_t> samples;  // width*height*channels, row-major from the top
};
StoredImage read_image_samples8(const std::filesystem::path& path);

}  // namespace lw
