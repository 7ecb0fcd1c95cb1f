#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "geometry/math.h"
#include "geometry/file_policy.h"
#include "shading/image.h"
#include "shading/oiio/oiio_plugin.h"
#include "shading/png_io.h"
#include "shading/srgb8.h"
#include "shading/source_date.h"

namespace lw {
namespace fs = std::filesystem;

namespace {

// Straight (not premultiplied) linear colour and alpha for integer files, flattened over white
// for RGB-only output.
glm::vec4 straight_value(const glm::vec4& premultiplied, bool keep_alpha) {
  if (!keep_alpha) return {glm::vec3(premultiplied) + glm::vec3(1.0f - premultiplied.a), 1.0f};
  if (!(premultiplied.a > 0.0f)) return {glm::vec3(premultiplied), 0.0f};
  return {glm::vec3(premultiplied) / premultiplied.a, std::min(premultiplied.a, 1.0f)};
}

// The same, sRGB-encoded: what 16-bit files store.
glm::vec4 display_value(const glm::vec4& premultiplied, bool keep_alpha) {
  const glm::vec4 v = straight_value(premultiplied, keep_alpha);
  return {srgb_from_linear(v.r), srgb_from_linear(v.g), srgb_from_linear(v.b), std::clamp(v.a, 0.0f, 1.0f)};
}

// Into `data`, whose memory is reused from band to band (ImageRowWriter).
void quantize8_into(const Image& image, bool keep_alpha, std::vector<std::uint8_t>& data) {
  const int channels = keep_alpha ? 4 : 3;
  data.resize(image.pixels.size() * std::size_t(channels));  // every byte is written below
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, image.pixels.size(), 1 << 14), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const glm::vec4 v = straight_value(image.pixels[i], keep_alpha);
      std::uint8_t* out = &data[i * std::size_t(channels)];
      out[0] = srgb8_from_linear(v.r);
      out[1] = srgb8_from_linear(v.g);
      out[2] = srgb8_from_linear(v.b);
      if (keep_alpha) out[3] = std::uint8_t(std::clamp(v.a, 0.0f, 1.0f) * 255.0f + 0.5f);  // lround, for [0, 255]
    }
  });
}

std::vector<std::uint8_t> quantize8(const Image& image, bool keep_alpha) {
  std::vector<std::uint8_t> data;
  quantize8_into(image, keep_alpha, data);
  return data;
}

template <typename T>
std::vector<T> quantize(const Image& image, bool keep_alpha, float max_value) {
  const int channels = keep_alpha ? 4 : 3;
  std::vector<T> data(image.pixels.size() * std::size_t(channels));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, image.pixels.size(), 1 << 14), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const glm::vec4 v = display_value(image.pixels[i], keep_alpha);
      for (int c = 0; c < channels; ++c)
        data[i * std::size_t(channels) + std::size_t(c)] = T(std::lround(v[c] * max_value));
    }
  });
  return data;
}

// ---------------------------------------------------------------------------------------------
// The OpenImageIO plugin, loaded on first use (see oiio_plugin.h for why).

struct OiioPlugin {
  decltype(&lw_oiio_write) write = nullptr;
  decltype(&lw_oiio_read) read = nullptr;
  decltype(&lw_oiio_free) free = nullptr;
  decltype(&lw_oiio_open_writer) open_writer = nullptr;
  decltype(&lw_oiio_write_rows) write_rows = nullptr;
  decltype(&lw_oiio_close_writer) close_writer = nullptr;
  std::string error;  // why it could not be loaded, when `write` is null
};

fs::path executable_folder() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self.parent_path();
}

// Where the plugin can be: named by LINEWORK_OIIO_PLUGIN, or else beside the executable (the
// build tree), in ../lib/linework (an install), or where this build put it.
std::vector<fs::path> plugin_candidates() {
  std::vector<fs::path> paths;
  // A path the user names is the only one tried: a wrong setting should be reported, not masked.
  if (const char* env = std::getenv("LINEWORK_OIIO_PLUGIN"); env && *env) return {fs::path(env)};
  const fs::path exe = executable_folder();
  if (!exe.empty()) {
    paths.push_back(exe / "liblw_oiio.so");
    paths.push_back(exe.parent_path() / "lib" / "linework" / "liblw_oiio.so");
  }
#ifdef LW_OIIO_PLUGIN_BUILD_PATH
  paths.emplace_back(LW_OIIO_PLUGIN_BUILD_PATH);
#endif
  return paths;
}

OiioPlugin load_plugin() {
  OiioPlugin plugin;
  std::string tried;
  for (const fs::path& candidate : plugin_candidates()) {
    std::error_code ec;
    if (!fs::exists(candidate, ec)) {
      tried += (tried.empty() ? "" : ", ") + candidate.string();
      continue;
    }
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      plugin.error = candidate.string() + " does not load: " + dlerror();
      return plugin;
    }
    plugin.write = reinterpret_cast<decltype(&lw_oiio_write)>(dlsym(handle, "lw_oiio_write"));
    plugin.read = reinterpret_cast<decltype(&lw_oiio_read)>(dlsym(handle, "lw_oiio_read"));
    plugin.free = reinterpret_cast<decltype(&lw_oiio_free)>(dlsym(handle, "lw_oiio_free"));
    plugin.open_writer = reinterpret_cast<decltype(&lw_oiio_open_writer)>(dlsym(handle, "lw_oiio_open_writer"));
    plugin.write_rows = reinterpret_cast<decltype(&lw_oiio_write_rows)>(dlsym(handle, "lw_oiio_write_rows"));
    plugin.close_writer = reinterpret_cast<decltype(&lw_oiio_close_writer)>(dlsym(handle, "lw_oiio_close_writer"));
    if (!plugin.write || !plugin.read || !plugin.free || !plugin.open_writer || !plugin.write_rows ||
        !plugin.close_writer) {
      plugin = {};
      plugin.error = candidate.string() + " is not Linework's OpenImageIO plugin";
    }
    return plugin;
  }
  plugin.error = "liblw_oiio.so was not found (looked in " + tried + "; set LINEWORK_OIIO_PLUGIN)";
  return plugin;
}

// Throws InputError naming `file` when the plugin is missing.
const OiioPlugin& oiio_plugin(const fs::path& file, const std::string& what) {
  static const OiioPlugin plugin = load_plugin();
  if (!plugin.write) throw InputError(file.string() + ": " + what + " needs OpenImageIO, but " + plugin.error);
  return plugin;
}

constexpr std::int64_t kMaxImagePixels = std::int64_t(1) << 28;
constexpr std::size_t kErrorSize = 512;

Image image_from_samples(int width, int height, int channels, bool is_float, auto&& sample) {
  const bool has_alpha = channels == 2 || channels >= 4;
  Image image(width, height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const std::size_t p = i * std::size_t(channels);
    glm::vec3 rgb = channels >= 3 ? glm::vec3(sample(p), sample(p + 1), sample(p + 2)) : glm::vec3(sample(p));
    const float a = has_alpha ? sample(p + std::size_t(channels >= 4 ? 3 : 1)) : 1.0f;
    if (!is_float) {
      // Integer files are sRGB with straight alpha; float (EXR) is linear and premultiplied.
      rgb = {linear_from_srgb(rgb.r), linear_from_srgb(rgb.g), linear_from_srgb(rgb.b)};
      rgb *= a;
    }
    image.pixels[i] = glm::vec4(rgb, a);
  }
  return image;
}

}  // namespace

namespace {

// An image read through the plugin, its pixels released by the plugin that allocated them.
struct PluginImage {
  LwOiioImage image{};
  std::unique_ptr<float, void (*)(float*)> pixels{nullptr, nullptr};
};

PluginImage read_with_plugin(const fs::path& path, int max_side = 0) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string() + ": cannot read image: no such file");
  const OiioPlugin& plugin = oiio_plugin(path, "reading this image format");
  PluginImage read;
  char error[kErrorSize] = {};
  if (!plugin.read(path.c_str(), kMaxImagePixels, max_side, 4, &read.image, error, sizeof error))
    throw InputError(path.string() + ": cannot read image: " + error);
  read.pixels = {read.image.pixels, plugin.free};
  return read;
}

}  // namespace

namespace {

// PNG samples of the image as write_image stores them: sRGB 8 or 16 bit, alpha kept or dropped.
RawImage png_samples(const Image& image, const ImageWriteOptions& options) {
  RawImage raw;
  raw.width = image.width;
  raw.height = image.height;
  raw.channels = options.alpha ? 4 : 3;
  raw.bits = options.bits == 16 ? 16 : 8;
  if (raw.bits == 16)
    raw.bytes16 = quantize<std::uint16_t>(image, options.alpha, 65535.0f);
  else
    raw.bytes8 = quantize8(image, options.alpha);
  return raw;
}

}  // namespace

std::string encode_png_file(const Image& image, const ImageWriteOptions& options) {
  if (image.width <= 0 || image.height <= 0) throw InputError("cannot write an empty image");
  PngWriteOptions png_options;
  png_options.dpi = options.dpi;
  const std::vector<std::uint8_t> bytes = png_bytes(png_samples(image, options), png_options);
  return std::string(bytes.begin(), bytes.end());
}


struct ImageRowWriter::State {
  fs::path path;
  int width = 0, height = 0, rows_written = 0;
  bool exr = false, keep_alpha = true;
  int bits = 8;
  std::optional<PngRowWriter> png;
  const OiioPlugin* plugin = nullptr;
  LwOiioWriter* oiio = nullptr;  // closed by finish or the destructor
  std::string date_time;
  std::vector<std::uint8_t> bytes8;  // the band being written, memory kept for the next
};

ImageRowWriter::ImageRowWriter(const fs::path& path, int width, int height, const ImageWriteOptions& options)
    : state_(std::make_unique<State>()) {
  const std::string ext = lower_extension(path);
  const bool png = ext == ".png";
  const bool exr = ext == ".exr";
  const bool jpeg = ext == ".jpg" || ext == ".jpeg";
  if (!png && ext != ".tif" && ext != ".tiff" && !exr && !jpeg)
    throw InputError(path.string() + ": unknown image format '" + ext + "' (use .png, .tif, .exr or .jpg)");
  if (width <= 0 || height <= 0) throw InputError(path.string() + ": cannot write an empty image");
  State& s = *state_;
  s.path = path;
  s.width = width;
  s.height = height;
  s.exr = exr;
  s.keep_alpha = options.alpha && !jpeg;
  s.bits = (options.bits == 16 && !jpeg) ? 16 : 8;
  const int channels = exr ? 4 : (s.keep_alpha ? 4 : 3);
  if (png) {
    PngWriteOptions png_options;
    png_options.dpi = options.dpi;
    s.png.emplace(path, width, height, channels, s.bits, png_options);
    return;
  }
  s.plugin = &oiio_plugin(path, "writing " + ext.substr(1));
  LwOiioWriteRequest request{};
  const std::string path_name = path.string();
  request.path = path_name.c_str();
  request.width = width;
  request.height = height;
  request.channels = channels;
  request.dpi = options.dpi;
  request.colour_space = exr ? "Linear" : "sRGB";
  s.date_time = source_date("%Y:%m:%d %H:%M:%S");
  request.date_time = s.date_time.c_str();
  if (exr) {
    request.sample_type = lw_oiio_float;  // linear, premultiplied
    request.file_half = 1;
    request.compression = "zip";
  } else {
    request.sample_type = s.bits == 16 ? lw_oiio_u16 : lw_oiio_u8;
  }
  char error[kErrorSize] = {};
  s.oiio = s.plugin->open_writer(&request, error, sizeof error);
  if (!s.oiio) throw InputError(path.string() + ": cannot write: " + error);
}

ImageRowWriter::~ImageRowWriter() {
  if (state_ && state_->oiio) state_->plugin->close_writer(state_->oiio, nullptr, 0);
}

void ImageRowWriter::write(const Image& rows) {
  State& s = *state_;
  LW_CHECK(rows.width == s.width && s.rows_written + rows.height <= s.height);
  if (rows.height == 0) return;
  std::vector<std::uint8_t>& bytes8 = s.bytes8;
  std::vector<std::uint16_t> bytes16;
  const void* pixels = rows.pixels.data();
  if (s.bits == 16 && !s.exr) {
    bytes16 = quantize<std::uint16_t>(rows, s.keep_alpha, 65535.0f);
    pixels = bytes16.data();
  } else if (!s.exr) {
    quantize8_into(rows, s.keep_alpha, bytes8);
    pixels = bytes8.data();
  }
  if (s.png) {
    if (s.bits == 16)
      s.png->write_rows(bytes16.data(), rows.height);
    else
      s.png->write_rows(bytes8.data(), rows.height);
  } else {
    char error[kErrorSize] = {};
    if (!s.plugin->write_rows(s.oiio, s.rows_written, s.rows_written + rows.height, pixels, error, sizeof error))
      throw InputError(s.path.string() + ": cannot write: " + error);
  }
  s.rows_written += rows.height;
}

void ImageRowWriter::finish() {
  State& s = *state_;
  LW_CHECK(s.rows_written == s.height);
  if (s.png) {
    s.png->finish();
    return;
  }
  LwOiioWriter* writer = s.oiio;
  s.oiio = nullptr;
  char error[kErrorSize] = {};
  if (!s.plugin->close_writer(writer, error, sizeof error)) throw InputError(s.path.string() + ": cannot write: " + error);
}

void write_image(const Image& image, const fs::path& path, const ImageWriteOptions& options) {
  const std::string ext = lower_extension(path);
  if (ext != ".png" && ext != ".tif" && ext != ".tiff" && ext != ".exr" && ext != ".jpg" && ext != ".jpeg")
    throw InputError(path.string() + ": unknown image format '" + ext + "' (use .png, .tif, .exr or .jpg)");
  if (image.width <= 0 || image.height <= 0) throw InputError(path.string() + ": cannot write an empty image");
  write_atomically(path, [&](const fs::path& tmp) {
    ImageRowWriter writer(tmp, image.width, image.height, options);
    writer.write(image);
    writer.finish();
  });
}

Image read_image(const fs::path& path) {
  check_input_file(path, "image");  // /dev/zero or a FIFO would hang the decoder
  if (has_png_signature(path)) {
    const RawImage raw = read_png(path, kMaxImagePixels);
    const float scale = raw.bits == 16 ? 1.0f / 65535.0f : 1.0f / 255.0f;
    return image_from_samples(raw.width, raw.height, raw.channels, false, [&](std::size_t i) {
      return raw.bits == 16 ? float(raw.bytes16[i]) * scale : float(raw.bytes8[i]) * scale;
    });
  }
  const PluginImage read = read_with_plugin(path);
  const LwOiioImage& raw = read.image;
  return image_from_samples(raw.width, raw.height, raw.channels, raw.is_float != 0,
                            [&](std::size_t i) { return raw.pixels[i]; });
}

Image read_texture(const fs::path& path, int max_side) {
  check_input_file(path, "texture");
  if (has_png_signature(path)) {
    // Interlaced PNGs are decoded whole: a smaller budget than the streamed ones.
    const ReducedImage reduced = read_png_reduced(path, max_side, kMaxImagePixels / 4);
    return image_from_samples(reduced.width, reduced.height, reduced.channels, false,
                              [&](std::size_t i) { return reduced.samples[i]; });
  }
  const PluginImage read = read_with_plugin(path, max_side);
  const LwOiioImage& raw = read.image;
  return image_from_samples(raw.width, raw.height, raw.channels, raw.is_float != 0,
                            [&](std::size_t i) { return raw.pixels[i]; });
}

StoredImage read_image_samples8(const fs::path& path) {
  check_input_file(path, "image");
  StoredImage out;
  if (has_png_signature(path)) {
    const RawImage raw = read_png(path, kMaxImagePixels);
    out.width = raw.width;
    out.height = raw.height;
    out.channels = raw.channels;
    out.bits = raw.bits;
    out.dpi = raw.dpi;
    if (raw.bits == 8) {
      out.samples = raw.bytes8;
    } else {
      out.samples.resize(raw.bytes16.size());
      for (std::size_t i = 0; i < raw.bytes16.size(); ++i) out.samples[i] = std::uint8_t((raw.bytes16[i] + 128u) / 257u);
    }
    return out;
  }
  const PluginImage read = read_with_plugin(path);
  const LwOiioImage& raw = read.image;
  out.width = raw.width;
  out.height = raw.height;
  out.channels = raw.channels;
  out.bits = raw.file_bits;
  out.dpi = raw.dpi;
  const std::size_t count = std::size_t(raw.width) * std::size_t(raw.height) * std::size_t(raw.channels);
  out.samples.resize(count);
  for (std::size_t i = 0; i < count; ++i)
    out.samples[i] = std::uint8_t(std::lround(std::clamp(raw.pixels[i], 0.0f, 1.0f) * 255.0f));
  return out;
}

}  // namespace lw
