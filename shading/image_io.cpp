#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <OpenImageIO/imageio.h>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "shading/image.h"

namespace lw {
namespace fs = std::filesystem;

float srgb_from_linear(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

float linear_from_srgb(float srgb) {
  const float c = std::clamp(srgb, 0.0f, 1.0f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// Straight (not premultiplied) display values for integer files: sRGB-encoded colour, linear
// alpha, optionally flattened over white for RGB-only output.
glm::vec4 display_value(const glm::vec4& premultiplied, bool keep_alpha) {
  glm::vec3 rgb(premultiplied);
  float a = premultiplied.a;
  if (!keep_alpha) {
    rgb += glm::vec3(1.0f - a);
    a = 1.0f;
  } else if (a > 0.0f) {
    rgb /= a;
  }
  return {srgb_from_linear(rgb.r), srgb_from_linear(rgb.g), srgb_from_linear(rgb.b), std::clamp(a, 0.0f, 1.0f)};
}

template <typename T>
std::vector<T> quantize(const Image& image, bool keep_alpha, float max_value) {
  const int channels = keep_alpha ? 4 : 3;
  std::vector<T> data(image.pixels.size() * std::size_t(channels));
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const glm::vec4 v = display_value(image.pixels[i], keep_alpha);
    for (int c = 0; c < channels; ++c) data[i * std::size_t(channels) + std::size_t(c)] = T(std::lround(v[c] * max_value));
  }
  return data;
}

}  // namespace

void write_image(const Image& image, const fs::path& path, const ImageWriteOptions& options) {
  const std::string ext = lower_extension(path);
  const bool exr = ext == ".exr";
  const bool jpeg = ext == ".jpg" || ext == ".jpeg";
  if (ext != ".png" && ext != ".tif" && ext != ".tiff" && !exr && !jpeg)
    throw InputError(path.string() + ": unknown image format '" + ext + "' (use .png, .tif, .exr or .jpg)");
  if (image.width <= 0 || image.height <= 0) throw InputError(path.string() + ": cannot write an empty image");
  const bool keep_alpha = options.alpha && !jpeg;
  const int bits = (options.bits == 16 && !jpeg) ? 16 : 8;

  write_atomically(path, [&](const fs::path& tmp) {
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) throw InputError(path.string() + ": cannot write: " + OIIO::geterror());
    const int channels = exr ? 4 : (keep_alpha ? 4 : 3);
    const OIIO::TypeDesc type = exr ? OIIO::TypeDesc::HALF : (bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
    OIIO::ImageSpec spec(image.width, image.height, channels, type);
    if (channels == 4) spec.alpha_channel = 3;
    if (options.dpi > 0) {
      spec.attribute("XResolution", float(options.dpi));
      spec.attribute("YResolution", float(options.dpi));
      spec.attribute("ResolutionUnit", "inch");
    }
    spec.attribute("oiio:ColorSpace", exr ? "Linear" : "sRGB");
    spec.attribute("Software", "Linework");
    if (exr) spec.attribute("compression", "zip");
    if (!out->open(tmp.string(), spec)) throw InputError(path.string() + ": cannot write: " + out->geterror());
    bool ok;
    if (exr) {
      ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());  // linear, premultiplied
    } else if (bits == 16) {
      const auto data = quantize<std::uint16_t>(image, keep_alpha, 65535.0f);
      ok = out->write_image(OIIO::TypeDesc::UINT16, data.data());
    } else {
      const auto data = quantize<std::uint8_t>(image, keep_alpha, 255.0f);
      ok = out->write_image(OIIO::TypeDesc::UINT8, data.data());
    }
    if (!ok || !out->close()) throw InputError(path.string() + ": cannot write: " + out->geterror());
  });
}

Image read_image(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw InputError(path.string() + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 ||
      std::int64_t(spec.width) * spec.height > (std::int64_t(1) << 28))
    throw InputError(path.string() + ": unsupported image size");
  const int channels = spec.nchannels;
  std::vector<float> data(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(channels));
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data.data()))
    throw InputError(path.string() + ": cannot read image: " + in->geterror());
  const bool is_float = spec.format == OIIO::TypeDesc::FLOAT || spec.format == OIIO::TypeDesc::HALF;
  const bool has_alpha = channels == 2 || channels >= 4;
  Image image(spec.width, spec.height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const float* p = &data[i * std::size_t(channels)];
    glm::vec3 rgb = channels >= 3 ? glm::vec3(p[0], p[1], p[2]) : glm::vec3(p[0]);
    const float a = has_alpha ? p[channels >= 4 ? 3 : 1] : 1.0f;
    if (!is_float) rgb = {linear_from_srgb(rgb.r), linear_from_srgb(rgb.g), linear_from_srgb(rgb.b)};
    if (!is_float) rgb *= a;  // integer files store straight alpha; float (EXR) is premultiplied
    image.pixels[i] = glm::vec4(rgb, a);
  }
  return image;
}

}  // namespace lw
