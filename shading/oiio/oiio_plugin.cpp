#include "shading/oiio/oiio_plugin.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <OpenImageIO/imageio.h>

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

}  // namespace

extern "C" __attribute__((visibility("default"))) int lw_oiio_write(const LwOiioWriteRequest* request, char* error,
                                                                    std::size_t error_size) {
  try {
    auto out = OIIO::ImageOutput::create(request->path);
    if (!out) {
      set_error(error, error_size, OIIO::geterror());
      return 0;
    }
    const OIIO::TypeDesc stored = request->file_half ? OIIO::TypeDesc::HALF : type_of(request->sample_type);
    OIIO::ImageSpec spec(request->width, request->height, request->channels, stored);
    if (request->channels == 4) spec.alpha_channel = 3;
    if (request->dpi > 0) {
      spec.attribute("XResolution", float(request->dpi));
      spec.attribute("YResolution", float(request->dpi));
      spec.attribute("ResolutionUnit", "inch");
    }
    spec.attribute("oiio:ColorSpace", request->colour_space);
    spec.attribute("Software", "Linework");
    if (request->compression) spec.attribute("compression", request->compression);
    if (!out->open(request->path, spec) || !out->write_image(type_of(request->sample_type), request->pixels) ||
        !out->close()) {
      set_error(error, error_size, out->geterror());
      return 0;
    }
    return 1;
  } catch (const std::exception& e) {
    set_error(error, error_size, e.what());
    return 0;
  }
}

extern "C" __attribute__((visibility("default"))) int lw_oiio_read(const char* path, std::int64_t max_pixels,
                                                                   LwOiioImage* image, char* error,
                                                                   std::size_t error_size) {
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
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.nchannels > 64 ||
        std::int64_t(spec.width) * spec.height > max_pixels) {
      set_error(error, error_size, "unsupported image size");
      return 0;
    }
    const std::size_t count = std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels);
    auto* pixels = static_cast<float*>(std::malloc(count * sizeof(float)));
    if (!pixels) {
      set_error(error, error_size, "out of memory");
      return 0;
    }
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels)) {
      std::free(pixels);
      set_error(error, error_size, in->geterror());
      return 0;
    }
    image->width = spec.width;
    image->height = spec.height;
    image->channels = spec.nchannels;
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
