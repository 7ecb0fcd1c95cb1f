#include "shading/oiio/oiio_plugin.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "shading/box_reduce.h"

namespace {

void set_error(char* error, std::size_t size, const std::string& message) {
  if (size > 0) std::snprintf(error, size, "%s", message.c_str());
}

OIIO::TypeDesc type_of(int sample_type) {
  switch (sample_type) {
    case lw_oiio_u8: return OIIO::TypeDesc::UINT8;
    case lw_oiio_u16: return OIIO::TypeDesc::UINT16;
    default: return OIIO::TypeDesc::FLOAT;
  }
}

int write_whole_file(const char* path, const std::vector<unsigned char>& bytes, char* error, std::size_t error_size) {
  std::FILE* file = std::fopen(path, "wb");
  if (!file) {
    set_error(error, error_size, std::strerror(errno));
    return 0;
  }
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  const int write_error = errno;
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    set_error(error, error_size, std::strerror(written ? errno : write_error));
    return 0;
  }
  return 1;
}

}  // namespace

struct LwOiioWriter {
  std::unique_ptr<OIIO::ImageOutput> out;
  OIIO::TypeDesc type;
  std::string path;
  // JPEG is encoded into memory, then written on close: libjpeg's own file output calls
  // exit(1) when the disk is full. (Only JPEG: OpenImageIO 2.4's TIFF writer through a memory
  // proxy leaves out required tags, and TIFF and EXR report write errors themselves.)
  std::vector<unsigned char> encoded;
  std::unique_ptr<OIIO::Filesystem::IOVecOutput> memory;
  OIIO::Filesystem::IOProxy* proxy = nullptr;
};

namespace {

OIIO::ImageSpec write_spec(const LwOiioWriteRequest* request, const OIIO::ImageOutput& out) {
  const OIIO::TypeDesc stored = request->file_half ? OIIO::TypeDesc::HALF : type_of(request->sample_type);
  OIIO::ImageSpec spec(request->width, request->height, request->channels, stored);
  if (request->channels == 4) spec.alpha_channel = 3;
  if (request->dpi > 0) {
    spec.attribute("XResolution", float(request->dpi));
    spec.attribute("YResolution", float(request->dpi));
    // OpenImageIO's JPEG writer knows the unit only as "in" (JFIF units 1); "inch" leaves the
    // density without a unit. Its TIFF writer takes "inch".
    spec.attribute("ResolutionUnit", std::string(out.format_name()) == "jpeg" ? "in" : "inch");
  }
  spec.attribute("oiio:ColorSpace", request->colour_space);
  spec.attribute("Software", "Linework");
  // OpenImageIO writes the current time unless the spec holds a date.
  spec.attribute("DateTime", request->date_time ? request->date_time : "");
  if (request->compression) spec.attribute("compression", request->compression);
  return spec;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) LwOiioWriter* lw_oiio_open_writer(const LwOiioWriteRequest* request,
                                                                                    char* error, std::size_t error_size) {
  try {
    auto writer = std::make_unique<LwOiioWriter>();
    writer->out = OIIO::ImageOutput::create(request->path);
    if (!writer->out) {
      set_error(error, error_size, OIIO::geterror());
      return nullptr;
    }
    writer->type = type_of(request->sample_type);
    writer->path = request->path;
    OIIO::ImageSpec spec = write_spec(request, *writer->out);
    if (std::string(writer->out->format_name()) == "jpeg" && writer->out->supports("ioproxy")) {
      writer->memory = std::make_unique<OIIO::Filesystem::IOVecOutput>(writer->encoded);
      writer->proxy = writer->memory.get();
      spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &writer->proxy);
    }
    if (!writer->out->open(request->path, spec)) {
      set_error(error, error_size, writer->out->geterror());
      return nullptr;
    }
    return writer.release();
  } catch (const std::exception& e) {
    set_error(error, error_size, e.what());
    return nullptr;
  }
}

extern "C" __attribute__((visibility("default"))) int lw_oiio_write_rows(LwOiioWriter* writer, int y0, int y1,
                                                                         const void* pixels, char* error,
                                                                         std::size_t error_size) {
  try {
    if (!writer->out->write_scanlines(y0, y1, 0, writer->type, pixels)) {
      set_error(error, error_size, writer->out->geterror());
      return 0;
    }
    return 1;
  } catch (const std::exception& e) {
    set_error(error, error_size, e.what());
    return 0;
  }
}

extern "C" __attribute__((visibility("default"))) int lw_oiio_close_writer(LwOiioWriter* writer, char* error,
                                                                           std::size_t error_size) {
  const std::unique_ptr<LwOiioWriter> owned(writer);
  try {
    if (!owned->out->close()) {
      set_error(error, error_size, owned->out->geterror());
      return 0;
    }
    if (owned->memory) return write_whole_file(owned->path.c_str(), owned->encoded, error, error_size);
    return 1;
  } catch (const std::exception& e) {
    set_error(error, error_size, e.what());
    return 0;
  }
}

// The whole image at once: the row writer with one band.
extern "C" __attribute__((visibility("default"))) int lw_oiio_write(const LwOiioWriteRequest* request, char* error,
                                                                    std::size_t error_size) {
  LwOiioWriter* writer = lw_oiio_open_writer(request, error, error_size);
  if (!writer) return 0;
  if (!lw_oiio_write_rows(writer, 0, request->height, request->pixels, error, error_size)) {
    lw_oiio_close_writer(writer, nullptr, 0);
    return 0;
  }
  return lw_oiio_close_writer(writer, error, error_size);
}

extern "C" __attribute__((visibility("default"))) int lw_oiio_read(const char* path, std::int64_t max_pixels,
                                                                   int max_side, int max_channels, LwOiioImage* image,
                                                                   char* error, std::size_t error_size) {
  try {
    // Straight alpha, as stored: read_image in image_io.cpp premultiplies itself.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
      set_error(error, error_size, OIIO::geterror());
      return 0;
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || std::int64_t(spec.width) * spec.height > max_pixels) {
      set_error(error, error_size,
                "unsupported image size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " (over " +
                    std::to_string(max_pixels) + " pixels)");
      return 0;
    }
    // Only the channels a texture uses are decoded into memory (a 64-channel TIFF gives 4).
    const int channels = std::min(spec.nchannels, std::max(1, max_channels));
    const int factor = lw::reduction_factor(spec.width, spec.height, max_side > 0 ? max_side : std::max(spec.width, spec.height));
    lw::BoxReducer reducer(spec.width, spec.height, channels, factor);
    constexpr int kStrip = 64;
    std::vector<float> strip(std::size_t(kStrip) * std::size_t(spec.width) * std::size_t(channels));
    for (int y0 = 0; y0 < spec.height; y0 += kStrip) {
      const int y1 = std::min(spec.height, y0 + kStrip);
      if (!in->read_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, 0, channels, OIIO::TypeDesc::FLOAT, strip.data())) {
        set_error(error, error_size, in->geterror());
        return 0;
      }
      for (int y = y0; y < y1; ++y)
        reducer.add_row(y, strip.data() + std::size_t(y - y0) * std::size_t(spec.width) * std::size_t(channels));
    }
    const std::vector<float> reduced = reducer.take();
    auto* pixels = static_cast<float*>(std::malloc(reduced.size() * sizeof(float)));
    if (!pixels) {
      set_error(error, error_size, "out of memory");
      return 0;
    }
    std::memcpy(pixels, reduced.data(), reduced.size() * sizeof(float));
    image->width = reducer.out_width();
    image->height = reducer.out_height();
    image->channels = channels;
    image->is_float = spec.format == OIIO::TypeDesc::FLOAT || spec.format == OIIO::TypeDesc::HALF;
    image->pixels = pixels;
    image->file_bits = int(spec.format.size() * 8);
    const float resolution = spec.get_float_attribute("XResolution", 0.0f);
    const std::string unit = spec.get_string_attribute("ResolutionUnit", "inch");
    image->dpi = unit == "cm" ? double(resolution) * 2.54 : (unit == "in" || unit == "inch" ? double(resolution) : 0.0);
    return 1;
  } catch (const std::exception& e) {
    set_error(error, error_size, e.what());
    return 0;
  }
}

extern "C" __attribute__((visibility("default"))) void lw_oiio_free(float* pixels) { std::free(pixels); }
