#pragma once
// PNG without OpenImageIO: OpenImageIO brings ~260 shared libraries whose loading costs about
// half a second per process, and PNG is what nearly every run writes. The writer compresses
// bands of rows on all cores (pigz-style: independent deflate streams joined with sync flushes),
// so a 2048x2048 drawing does not wait on one core's zlib.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <vector>

namespace lw {

// Interleaved 8- or 16-bit samples as stored in a file (no colour conversion): 1 to 4
// channels, row-major from the top; 16-bit samples in host order.
struct RawImage {
  int width = 0;
  int height = 0;
  int channels = 0;
  int bits = 8;
  double dpi = 0;  // read from pHYs; 0 when absent
  std::vector<std::uint8_t> bytes8;    // bits == 8
  std::vector<std::uint16_t> bytes16;  // bits == 16
};

struct PngWriteOptions {
  double dpi = 0;       // 0: no pHYs chunk
  bool srgb = true;     // write the sRGB chunk (the samples are sRGB-encoded)
  int compression = 6;  // zlib level 1..9
};

// Writes `image` (channels 3 or 4, bits 8 or 16) to `path` directly (not atomically: callers
// wrap it). Byte-identical output for any thread count. Throws InputError naming the file.
void write_png(const RawImage& image, const std::filesystem::path& path, const PngWriteOptions& options = {});

// The PNG file write_png writes, in memory.
std::vector<std::uint8_t> png_bytes(const RawImage& image, const PngWriteOptions& options = {});

// Reads a PNG into its stored samples, palette and low bit depths expanded to 8 bits, grey
// kept as 1 or 2 channels, tRNS turned into an alpha channel. Refuses more than max_pixels.
// Throws InputError naming the file.
RawImage read_png(const std::filesystem::path& path, std::int64_t max_pixels);

// A PNG reduced by the smallest whole factor that brings both sides within max_side (box
// filter), as samples 0..1 in the file's channels; decoded row by row, so memory follows the
// reduced size whatever the header claims. Interlaced files are decoded whole first, refused
// over max_pixels. Throws InputError naming the file.
struct ReducedImage {
  int width = 0, height = 0, channels = 0;
  double dpi = 0;
  std::vector<float> samples;
};
ReducedImage read_png_reduced(const std::filesystem::path& path, int max_side, std::int64_t max_pixels);

// A PNG written a few rows at a time, for images too large to hold: the same encoder as
// write_png (independent deflate bands of a fixed 64 rows, each primed with the 32 KiB before
// it), so the file is byte for byte what write_png makes of the whole image, however the rows
// are handed in. Memory: the rows not yet compressed (under 64 plus the last call's) and 32 KiB.
class PngRowWriter {
 public:
  // Opens `path` (not atomically: callers wrap it) and writes the header chunks.
  PngRowWriter(const std::filesystem::path& path, int width, int height, int channels, int bits,
               const PngWriteOptions& options = {});
  // The same file appended to `memory` (for standard output), which must outlive the writer.
  PngRowWriter(std::vector<std::uint8_t>& memory, int width, int height, int channels, int bits,
               const PngWriteOptions& options = {});
  ~PngRowWriter();
  PngRowWriter(const PngRowWriter&) = delete;
  PngRowWriter& operator=(const PngRowWriter&) = delete;
  // The next `rows` rows, interleaved samples as RawImage holds them (bytes8 or bytes16).
  void write_rows(const std::uint8_t* bytes8, int rows);
  void write_rows(const std::uint16_t* bytes16, int rows);
  // After the last row: the end of the stream and IEND. Throws InputError on a write failure.
  void finish();

 private:
  void append_rows(const std::uint8_t* big_endian, int rows);  // rows of the file's bytes
  void compress(const std::uint8_t* rows_data, int rows);
  void put(const std::vector<std::uint8_t>& bytes);

  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::vector<std::uint8_t>* memory_ = nullptr;  // instead of file_
  int width_, height_, channels_, bits_, compression_;
  std::size_t row_size_;
  int rows_in_ = 0;          // rows handed in so far
  int rows_compressed_ = 0;  // rows whose IDAT is written
  std::vector<std::uint8_t> raw_;       // pending rows, big-endian file bytes
  std::vector<std::uint8_t> previous_;  // the last row handed in (the filter's "above")
  std::vector<std::uint8_t> window_;    // the last 32 KiB of the filtered stream so far
  std::vector<std::uint8_t> filtered_;  // the window and the rows being compressed (memory kept)
  unsigned long adler_ = 1;
};

// A complete zlib stream of `rows` rows of 8-bit samples (1 to 4 channels), each row led by its
// PNG filter byte: what PNG's IDAT holds and what PDF's FlateDecode with /Predictor 15 reads.
// Compressed on all cores as the PNG writer does; the bytes do not depend on thread count.
std::vector<std::uint8_t> zlib_png_rows(const std::uint8_t* data, int width, int rows, int channels, int level = 6);

// True when the file starts with the PNG signature.
bool has_png_signature(const std::filesystem::path& path);

}  // namespace lw
