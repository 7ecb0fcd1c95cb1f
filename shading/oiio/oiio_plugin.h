#pragma once
// The C interface of liblw_oiio, the OpenImageIO plugin that lw_shading loads with dlopen only
// when a run needs a format other than PNG (TIFF, EXR, JPEG output; any other texture format).
// OpenImageIO links ~260 shared libraries, and loading them costs about half a second per
// process: every run that only writes PNG or SVG saves that.
#include <cstddef>
#include <cstdint>

extern "C" {

enum LwOiioSampleType { lw_oiio_u8 = 0, lw_oiio_u16 = 1, lw_oiio_float = 2 };

struct LwOiioWriteRequest {
  const char* path;      // the (temporary) file; the format is chosen by its extension
  int width, height, channels;
  int sample_type;       // LwOiioSampleType of `pixels`
  const void* pixels;    // interleaved, row-major from the top
  int file_half;         // 1: store as half floats (EXR)
  double dpi;            // 0: unset
  const char* colour_space;  // "sRGB" or "Linear"
  const char* compression;   // null: the format's default
  const char* date_time;     // TIFF DateTime / EXR capDate, "YYYY:MM:DD HH:MM:SS"; "" for none
};

struct LwOiioImage {
  int width, height, channels;
  int is_float;  // the file holds float or half samples (linear); otherwise integers (sRGB)
  int file_bits; // bits per stored sample
  double dpi;    // 0 when the file does not say
  float* pixels; // interleaved samples, 0..1 for integer files; free with lw_oiio_free
};

// Both return 1 on success, or 0 with a message in error[0..error_size).
int lw_oiio_write(const LwOiioWriteRequest* request, char* error, std::size_t error_size);
// Reads at most the first max_channels channels, reduced by the smallest whole factor that
// brings both sides within max_side (box filter, scanlines streamed: memory follows the
// reduced size). Refuses more than max_pixels in the file.
int lw_oiio_read(const char* path, std::int64_t max_pixels, int max_side, int max_channels, LwOiioImage* image,
                 char* error, std::size_t error_size);
void lw_oiio_free(float* pixels);

// The same file written a band of rows at a time, top to bottom (TIFF strips, EXR scanlines,
// JPEG encoded into memory and written on close): the request's `pixels` is not read. open
// returns null with a message on failure; close frees the writer whether or not it succeeds.
struct LwOiioWriter;
LwOiioWriter* lw_oiio_open_writer(const LwOiioWriteRequest* request, char* error, std::size_t error_size);
int lw_oiio_write_rows(LwOiioWriter* writer, int y0, int y1, const void* pixels, char* error, std::size_t error_size);
int lw_oiio_close_writer(LwOiioWriter* writer, char* error, std::size_t error_size);
}
