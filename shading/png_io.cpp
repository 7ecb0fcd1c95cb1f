#include "shading/png_io.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <span>
#include <string>

#include <png.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

#include "geometry/error.h"
#include "shading/box_reduce.h"

namespace lw {
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Writing

constexpr std::array<std::uint8_t, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
// Rows per independently compressed band: enough that a band's deflate stream is efficient,
// few enough that 2048 rows make 32 tasks. Fixed, so the bytes do not depend on thread count.
constexpr int kRowsPerBand = 64;
constexpr std::size_t kWindow = 32768;  // deflate's dictionary: each band is primed with it

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(std::uint8_t(v >> 24));
  out.push_back(std::uint8_t(v >> 16));
  out.push_back(std::uint8_t(v >> 8));
  out.push_back(std::uint8_t(v));
}

void put_chunk(std::vector<std::uint8_t>& out, const char type[4], const std::uint8_t* data, std::size_t size) {
  put_u32(out, std::uint32_t(size));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  const uLong crc = crc32(0L, out.data() + start, uInt(out.size() - start));
  put_u32(out, std::uint32_t(crc));
}


// Without branches (selects, & not &&), so that filter_row's sums vectorize.
int paeth_predictor(int a, int b, int c) {
  const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
  return ((pa <= pb) & (pa <= pc)) ? a : (pb <= pc ? b : c);
}

// Row `row` under `above` with filter `type` (1 sub, 2 up, 3 average, 4 Paeth) into out.
template <int type>
void apply_filter(const std::uint8_t* row, const std::uint8_t* above, std::size_t n, std::size_t bpp, std::uint8_t* out) {
  const auto one = [&](std::size_t i, int a, int c) {
    const int x = row[i], b = above[i];
    if constexpr (type == 1) out[i] = std::uint8_t(x - a);
    if constexpr (type == 2) out[i] = std::uint8_t(x - b);
    if constexpr (type == 3) out[i] = std::uint8_t(x - ((a + b) >> 1));
    if constexpr (type == 4) out[i] = std::uint8_t(x - paeth_predictor(a, b, c));
  };
  for (std::size_t i = 0; i < std::min(bpp, n); ++i) one(i, 0, 0);  // no left neighbour
  for (std::size_t i = bpp; i < n; ++i) one(i, row[i - bpp], above[i - bpp]);
}

// libpng's heuristic: the filter whose output, read as signed bytes, has the smallest sum of
// magnitudes. out holds the filter type byte then the filtered row. The sums are taken in one
// pass that stores nothing, then only the chosen filter is written: a print-size image has
// hundreds of millions of bytes to filter, for the PNG and again for the PDF.
void filter_row(const std::uint8_t* row, const std::uint8_t* above, std::size_t n, std::size_t bpp,
                std::uint8_t* out, std::vector<std::uint8_t>& zeros) {
  if (above == nullptr) {
    zeros.assign(n, 0);
    above = zeros.data();
  }
  // A residual's size read as a signed byte, without a branch.
  const auto magnitude = [](int v) {
    v &= 0xff;
    return std::uint32_t(std::min(v, 256 - v));
  };
  std::array<std::uint64_t, 5> cost{};
  // The first pixel has no left neighbour (a = c = 0); the rest in runs short enough that
  // 32-bit sums cannot overflow.
  for (std::size_t i = 0; i < std::min(bpp, n); ++i) {
    const int x = row[i], b = above[i];
    cost[0] += magnitude(x);
    cost[1] += magnitude(x);
    cost[2] += magnitude(x - b);
    cost[3] += magnitude(x - (b >> 1));
    cost[4] += magnitude(x - paeth_predictor(0, b, 0));
  }
  constexpr std::size_t kRun = 1 << 20;
  for (std::size_t begin = bpp; begin < n; begin += kRun) {
    const std::size_t end = std::min(n, begin + kRun);
    std::uint32_t c0 = 0, c1 = 0, c2 = 0, c3 = 0, c4 = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const int x = row[i], a = row[i - bpp], b = above[i], c = above[i - bpp];
      c0 += magnitude(x);
      c1 += magnitude(x - a);
      c2 += magnitude(x - b);
      c3 += magnitude(x - ((a + b) >> 1));
      c4 += magnitude(x - paeth_predictor(a, b, c));
    }
    cost[0] += c0;
    cost[1] += c1;
    cost[2] += c2;
    cost[3] += c3;
    cost[4] += c4;
  }
  const auto best = int(std::min_element(cost.begin(), cost.end()) - cost.begin());
  out[0] = std::uint8_t(best);
  switch (best) {
    case 0: std::memcpy(out + 1, row, n); break;
    case 1: apply_filter<1>(row, above, n, bpp, out + 1); break;
    case 2: apply_filter<2>(row, above, n, bpp, out + 1); break;
    case 3: apply_filter<3>(row, above, n, bpp, out + 1); break;
    default: apply_filter<4>(row, above, n, bpp, out + 1); break;
  }
}

struct Band {
  std::vector<std::uint8_t> deflated;
  uLong adler = 1;
  std::size_t raw_size = 0;
};

// One raw deflate stream per band, primed with the previous band's last 32 KiB, ending on a
// byte boundary (Z_SYNC_FLUSH) so the streams concatenate into one; the last one finishes it.
void deflate_band(const std::uint8_t* raw, std::size_t size, const std::uint8_t* dictionary, std::size_t dictionary_size,
                  bool last, int level, Band& band) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::bad_alloc();
  if (dictionary_size > 0) deflateSetDictionary(&z, dictionary, uInt(dictionary_size));
  band.deflated.resize(deflateBound(&z, uLong(size)) + 16);
  z.next_in = const_cast<Bytef*>(raw);
  z.avail_in = uInt(size);
  z.next_out = band.deflated.data();
  z.avail_out = uInt(band.deflated.size());
  const int status = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
  const bool ok = last ? status == Z_STREAM_END : (status == Z_OK && z.avail_in == 0);
  band.deflated.resize(band.deflated.size() - z.avail_out);
  deflateEnd(&z);
  if (!ok) throw std::runtime_error("deflate failed");
  band.adler = adler32(1L, raw, uInt(size));
  band.raw_size = size;
}

// Filters `rows` rows of `row_size` bytes (`above`: the row before the first, or none) after
// `window` (the stream's last 32 KiB so far) into `filtered`, then deflates them in bands of
// kRowsPerBand rows, one task per band, each primed with the 32 KiB before it. The bands
// concatenate into one deflate stream; `finishes`: the last band ends it.
std::vector<Band> filter_and_deflate(const std::uint8_t* data, int rows, std::size_t row_size, std::size_t bpp,
                                     const std::uint8_t* above, std::span<const std::uint8_t> window, bool finishes,
                                     int level, std::vector<std::uint8_t>& filtered) {
  const int band_count = (rows + kRowsPerBand - 1) / kRowsPerBand;
  const std::size_t stride = row_size + 1;
  // The window before these rows, then their filtered bytes: one buffer, so a band's
  // dictionary is simply the 32 KiB before it.
  filtered.resize(window.size() + stride * std::size_t(rows));  // every byte is written below
  std::copy(window.begin(), window.end(), filtered.begin());
  tbb::parallel_for(0, band_count, [&](int b) {
    std::vector<std::uint8_t> scratch;
    const int y0 = b * kRowsPerBand, y1 = std::min(rows, y0 + kRowsPerBand);
    for (int y = y0; y < y1; ++y) {
      const std::uint8_t* row_above = y > 0 ? data + std::size_t(y - 1) * row_size : above;
      filter_row(data + std::size_t(y) * row_size, row_above, row_size, bpp,
                 filtered.data() + window.size() + std::size_t(y) * stride, scratch);
    }
  });
  std::vector<Band> bands{std::size_t(band_count)};
  tbb::parallel_for(0, band_count, [&](int b) {
    const std::size_t begin = window.size() + std::size_t(b) * kRowsPerBand * stride;
    const std::size_t end = std::min(filtered.size(), begin + kRowsPerBand * stride);
    const std::size_t dictionary = std::min(begin, kWindow);
    deflate_band(filtered.data() + begin, end - begin, filtered.data() + begin - dictionary, dictionary,
                 finishes && b + 1 == band_count, level, bands[std::size_t(b)]);
  });
  return bands;
}

// The chunks before the image data.
std::vector<std::uint8_t> png_header(int width, int height, int channels, int bits, const PngWriteOptions& options) {
  std::vector<std::uint8_t> out(kSignature.begin(), kSignature.end());
  std::vector<std::uint8_t> header;
  put_u32(header, std::uint32_t(width));
  put_u32(header, std::uint32_t(height));
  header.push_back(std::uint8_t(bits));
  header.push_back(channels == 4 ? 6 : 2);  // colour type: RGBA or RGB
  header.insert(header.end(), {0, 0, 0});   // deflate, adaptive filtering, no interlace
  put_chunk(out, "IHDR", header.data(), header.size());
  if (options.srgb) {
    const std::uint8_t intent = 0;  // perceptual
    put_chunk(out, "sRGB", &intent, 1);
    std::vector<std::uint8_t> gamma;
    put_u32(gamma, 45455);  // what the PNG specification asks to write beside sRGB
    put_chunk(out, "gAMA", gamma.data(), gamma.size());
  }
  if (options.dpi > 0) {
    std::vector<std::uint8_t> phys;
    const auto per_metre = std::uint32_t(std::lround(options.dpi / 0.0254));
    put_u32(phys, per_metre);
    put_u32(phys, per_metre);
    phys.push_back(1);  // unit: metre
    put_chunk(out, "pHYs", phys.data(), phys.size());
  }
  const std::string software = std::string("Software") + '\0' + "Linework";
  put_chunk(out, "tEXt", reinterpret_cast<const std::uint8_t*>(software.data()), software.size());
  return out;
}

}  // namespace

PngRowWriter::PngRowWriter(const fs::path& path, int width, int height, int channels, int bits,
                           const PngWriteOptions& options)
    : path_(path), width_(width), height_(height), channels_(channels), bits_(bits), compression_(options.compression),
      row_size_(std::size_t(width) * std::size_t(channels) * std::size_t(bits / 8)) {
  LW_CHECK(channels == 3 || channels == 4);
  LW_CHECK(bits == 8 || bits == 16);
  LW_CHECK(width > 0 && height > 0);
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw InputError(path.string() + ": cannot write the file: " + std::strerror(errno));
  put(png_header(width, height, channels, bits, options));
}

PngRowWriter::PngRowWriter(std::vector<std::uint8_t>& memory, int width, int height, int channels, int bits,
                           const PngWriteOptions& options)
    : path_("<memory>"), memory_(&memory), width_(width), height_(height), channels_(channels), bits_(bits),
      compression_(options.compression), row_size_(std::size_t(width) * std::size_t(channels) * std::size_t(bits / 8)) {
  LW_CHECK(channels == 3 || channels == 4);
  LW_CHECK(bits == 8 || bits == 16);
  LW_CHECK(width > 0 && height > 0);
  put(png_header(width, height, channels, bits, options));
}

PngRowWriter::~PngRowWriter() {
  if (file_) std::fclose(file_);
}

void PngRowWriter::put(const std::vector<std::uint8_t>& bytes) {
  if (memory_ != nullptr) {
    memory_->insert(memory_->end(), bytes.begin(), bytes.end());
    return;
  }
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    throw InputError(path_.string() + ": cannot write the file (disk full or not writable?)");
}

void PngRowWriter::write_rows(const std::uint8_t* bytes8, int rows) {
  LW_CHECK(bits_ == 8);
  append_rows(bytes8, rows);
}

void PngRowWriter::write_rows(const std::uint16_t* bytes16, int rows) {
  LW_CHECK(bits_ == 16);
  const std::size_t samples = std::size_t(rows) * row_size_ / 2;
  std::vector<std::uint8_t> big_endian(2 * samples);
  for (std::size_t i = 0; i < samples; ++i) {
    big_endian[2 * i] = std::uint8_t(bytes16[i] >> 8);
    big_endian[2 * i + 1] = std::uint8_t(bytes16[i]);
  }
  append_rows(big_endian.data(), rows);
}

void PngRowWriter::append_rows(const std::uint8_t* data, int rows) {
  LW_CHECK(rows >= 0 && rows_in_ + rows <= height_);
  rows_in_ += rows;
  const bool last = rows_in_ == height_;
  if (!raw_.empty()) {  // top up the pending partial band first
    const int pending = int(raw_.size() / row_size_);
    const int take = std::min(rows, kRowsPerBand - pending);
    raw_.insert(raw_.end(), data, data + std::size_t(take) * row_size_);
    data += std::size_t(take) * row_size_;
    rows -= take;
    if (pending + take < kRowsPerBand && !last) return;
    compress(raw_.data(), pending + take);
    raw_.clear();
  }
  // Whole bands straight from the caller's rows (no copy); a partial band waits for more.
  const int whole = last ? rows : rows / kRowsPerBand * kRowsPerBand;
  if (whole > 0) compress(data, whole);
  raw_.assign(data + std::size_t(whole) * row_size_, data + std::size_t(rows) * row_size_);
}

// Filters and deflates `rows` rows (whole bands, or the image's last rows), one task per band,
// and writes their IDAT chunks in order.
void PngRowWriter::compress(const std::uint8_t* data, int rows) {
  const std::size_t bpp = std::size_t(channels_) * std::size_t(bits_ / 8);
  const bool finishes = rows_compressed_ + rows == height_;
  std::vector<Band> bands = filter_and_deflate(data, rows, row_size_, bpp, previous_.empty() ? nullptr : previous_.data(),
                                               window_, finishes, compression_, filtered_);
  // The zlib stream: header before the first band, the Adler-32 of everything after the last.
  for (const Band& band : bands) adler_ = adler32_combine(adler_, band.adler, z_off_t(band.raw_size));
  if (rows_compressed_ == 0) bands.front().deflated.insert(bands.front().deflated.begin(), {0x78, 0x9c});
  if (finishes) put_u32(bands.back().deflated, std::uint32_t(adler_));
  for (const Band& band : bands) {
    std::vector<std::uint8_t> chunk;
    put_chunk(chunk, "IDAT", band.deflated.data(), band.deflated.size());
    put(chunk);
  }
  const std::size_t keep = std::min(filtered_.size(), kWindow);
  window_.assign(filtered_.end() - std::ptrdiff_t(keep), filtered_.end());
  previous_.assign(data + std::size_t(rows - 1) * row_size_, data + std::size_t(rows) * row_size_);
  rows_compressed_ += rows;
}

std::vector<std::uint8_t> zlib_png_rows(const std::uint8_t* data, int width, int rows, int channels, int level) {
  LW_CHECK(width > 0 && rows > 0 && channels >= 1 && channels <= 4);
  const std::size_t row_size = std::size_t(width) * std::size_t(channels);
  std::vector<std::uint8_t> filtered;
  std::vector<Band> bands = filter_and_deflate(data, rows, row_size, std::size_t(channels), nullptr, {}, true, level, filtered);
  std::vector<std::uint8_t> out = {0x78, 0x9c};
  uLong adler = 1;
  std::size_t size = out.size() + 4;
  for (const Band& band : bands) size += band.deflated.size();
  out.reserve(size);
  for (const Band& band : bands) {
    adler = adler32_combine(adler, band.adler, z_off_t(band.raw_size));
    out.insert(out.end(), band.deflated.begin(), band.deflated.end());
  }
  put_u32(out, std::uint32_t(adler));
  return out;
}

void PngRowWriter::finish() {
  LW_CHECK(rows_in_ == height_ && rows_compressed_ == height_);
  std::vector<std::uint8_t> end;
  put_chunk(end, "IEND", nullptr, 0);
  put(end);
  if (memory_ != nullptr) return;
  std::FILE* file = file_;
  file_ = nullptr;
  const bool flushed = std::fflush(file) == 0;
  if (std::fclose(file) != 0 || !flushed)
    throw InputError(path_.string() + ": cannot write the file (disk full or not writable?)");
}

namespace {

// ---------------------------------------------------------------------------------------------
// Reading. libpng reports errors by longjmp: the functions that call it hold no C++ objects
// with destructors, and the error text goes into the reader that outlives them.

struct PngReader {
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  char error[256] = {};
  std::jmp_buf jump;
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* reader = static_cast<PngReader*>(png_get_error_ptr(png));
  std::snprintf(reader->error, sizeof reader->error, "%s", message);
  std::longjmp(reader->jump, 1);
}

void on_png_warning(png_structp, png_const_charp) {}  // e.g. unknown chunks: not the user's problem

struct PngHeader {
  png_uint_32 width = 0, height = 0;
  int channels = 0, bits = 0;
  double dpi = 0;
};

bool read_header(PngReader& r, PngHeader& h) {
  if (setjmp(r.jump)) return false;
  png_init_io(r.png, r.file);
  png_set_user_limits(r.png, 1u << 20, 1u << 20);
  png_read_info(r.png, r.info);
  const int colour = png_get_color_type(r.png, r.info);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(r.png);
  if (colour == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(r.png, r.info) < 8) png_set_expand_gray_1_2_4_to_8(r.png);
  if (png_get_valid(r.png, r.info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(r.png);
  if (png_get_bit_depth(r.png, r.info) == 16 && std::endian::native == std::endian::little) png_set_swap(r.png);
  png_set_interlace_handling(r.png);
  png_read_update_info(r.png, r.info);
  h.width = png_get_image_width(r.png, r.info);
  h.height = png_get_image_height(r.png, r.info);
  h.channels = png_get_channels(r.png, r.info);
  h.bits = png_get_bit_depth(r.png, r.info);
  png_uint_32 x_per_unit = 0, y_per_unit = 0;
  int unit = 0;
  if (png_get_pHYs(r.png, r.info, &x_per_unit, &y_per_unit, &unit) && unit == PNG_RESOLUTION_METER)
    h.dpi = double(x_per_unit) * 0.0254;
  return true;
}

bool read_rows(PngReader& r, png_bytepp rows) {
  if (setjmp(r.jump)) return false;
  png_read_image(r.png, rows);
  png_read_end(r.png, nullptr);
  return true;
}

// Rows one at a time into the reducer (non-interlaced files only). The buffers come from the
// caller: nothing with a destructor may live in a frame that longjmp leaves.
bool read_rows_reduced(PngReader& r, const PngHeader& h, BoxReducer& reducer, std::vector<std::uint8_t>& row,
                       std::vector<float>& values) {
  if (setjmp(r.jump)) return false;
  const std::size_t samples = values.size();
  const float scale = h.bits == 16 ? 1.0f / 65535.0f : 1.0f / 255.0f;
  for (png_uint_32 y = 0; y < h.height; ++y) {
    png_read_row(r.png, row.data(), nullptr);
    for (std::size_t i = 0; i < samples; ++i) {
      std::uint16_t v16 = 0;
      if (h.bits == 16) std::memcpy(&v16, row.data() + 2 * i, 2);
      values[i] = float(h.bits == 16 ? v16 : row[i]) * scale;
    }
    reducer.add_row(int(y), values.data());
  }
  png_read_end(r.png, nullptr);
  return true;
}

// A PNG file opened and its header read; it closes itself. The reader has a fixed address
// (libpng's error callback holds a pointer to it), so this is neither copied nor moved.
class OpenPng {
 public:
  explicit OpenPng(const fs::path& path) {
    r_.file = std::fopen(path.c_str(), "rb");
    if (!r_.file) throw InputError(path.string() + ": cannot open the image");
    r_.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r_, on_png_error, on_png_warning);
    if (r_.png) r_.info = png_create_info_struct(r_.png);
    if (!r_.png || !r_.info || !read_header(r_, header_)) {
      close();  // the destructor does not run for a constructor that throws
      throw InputError(path.string() + ": not a readable PNG: " + (r_.error[0] ? r_.error : "out of memory"));
    }
  }
  ~OpenPng() { close(); }
  OpenPng(const OpenPng&) = delete;
  OpenPng& operator=(const OpenPng&) = delete;

  PngReader& reader() { return r_; }
  const PngHeader& header() const { return header_; }
  bool interlaced() const { return png_get_interlace_type(r_.png, r_.info) != PNG_INTERLACE_NONE; }
  void close() {
    if (r_.png) png_destroy_read_struct(&r_.png, r_.info ? &r_.info : nullptr, nullptr);
    if (r_.file) std::fclose(r_.file);
    r_.png = nullptr;
    r_.info = nullptr;
    r_.file = nullptr;
  }

 private:
  PngReader r_;
  PngHeader header_;
};

}  // namespace

ReducedImage read_png_reduced(const fs::path& path, int max_side, std::int64_t max_pixels) {
  OpenPng png(path);
  if (png.interlaced()) {  // every pass touches every row: decoded whole, within the pixel budget
    png.close();
    const RawImage raw = read_png(path, max_pixels);
    const int factor = reduction_factor(raw.width, raw.height, max_side);
    BoxReducer reducer(raw.width, raw.height, raw.channels, factor);
    const std::size_t row = std::size_t(raw.width) * std::size_t(raw.channels);
    std::vector<float> values(row);
    for (int y = 0; y < raw.height; ++y) {
      for (std::size_t i = 0; i < row; ++i) {
        const std::size_t k = std::size_t(y) * row + i;
        values[i] = raw.bits == 16 ? float(raw.bytes16[k]) / 65535.0f : float(raw.bytes8[k]) / 255.0f;
      }
      reducer.add_row(y, values.data());
    }
    return {reducer.out_width(), reducer.out_height(), raw.channels, raw.dpi, reducer.take()};
  }
  const PngHeader& h = png.header();
  const int factor = reduction_factor(h.width, h.height, max_side);
  BoxReducer reducer(int(h.width), int(h.height), h.channels, factor);
  const std::size_t samples = std::size_t(h.width) * std::size_t(h.channels);
  std::vector<std::uint8_t> row(samples * (h.bits == 16 ? 2 : 1));
  std::vector<float> values(samples);
  if (!read_rows_reduced(png.reader(), h, reducer, row, values))
    throw InputError(path.string() + ": damaged PNG: " + png.reader().error);
  return {reducer.out_width(), reducer.out_height(), h.channels, h.dpi, reducer.take()};
}

namespace {

// The whole image through a row writer (to memory or to a file), as one band.
void write_whole(const RawImage& image, PngRowWriter& writer) {
  if (image.bits == 8)
    writer.write_rows(image.bytes8.data(), image.height);
  else
    writer.write_rows(image.bytes16.data(), image.height);
  writer.finish();
}

void check_raw_image(const RawImage& image) {
  LW_CHECK(image.channels == 3 || image.channels == 4);
  LW_CHECK(image.bits == 8 || image.bits == 16);
  LW_CHECK(image.width > 0 && image.height > 0);
}

}  // namespace

std::vector<std::uint8_t> png_bytes(const RawImage& image, const PngWriteOptions& options) {
  check_raw_image(image);
  std::vector<std::uint8_t> bytes;
  PngRowWriter writer(bytes, image.width, image.height, image.channels, image.bits, options);
  write_whole(image, writer);
  return bytes;
}

void write_png(const RawImage& image, const fs::path& path, const PngWriteOptions& options) {
  check_raw_image(image);
  PngRowWriter writer(path, image.width, image.height, image.channels, image.bits, options);
  write_whole(image, writer);
}

bool has_png_signature(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 8> head{};
  in.read(head.data(), head.size());
  return in.gcount() == 8 && std::memcmp(head.data(), kSignature.data(), 8) == 0;
}

RawImage read_png(const fs::path& path, std::int64_t max_pixels) {
  OpenPng png(path);
  const PngHeader& h = png.header();
  if (std::int64_t(h.width) * std::int64_t(h.height) > max_pixels)
    throw InputError(path.string() + ": the image is too large (" + std::to_string(h.width) + "x" +
                     std::to_string(h.height) + ")");
  RawImage image;
  image.width = int(h.width);
  image.height = int(h.height);
  image.channels = h.channels;
  image.bits = h.bits == 16 ? 16 : 8;
  image.dpi = h.dpi;
  const std::size_t samples = std::size_t(h.width) * std::size_t(h.height) * std::size_t(h.channels);
  std::uint8_t* base;
  if (image.bits == 16) {
    image.bytes16.resize(samples);
    base = reinterpret_cast<std::uint8_t*>(image.bytes16.data());
  } else {
    image.bytes8.resize(samples);
    base = image.bytes8.data();
  }
  const std::size_t row = std::size_t(h.width) * std::size_t(h.channels) * std::size_t(image.bits / 8);
  std::vector<png_bytep> rows(h.height);
  for (std::size_t y = 0; y < h.height; ++y) rows[y] = base + y * row;
  if (!read_rows(png.reader(), rows.data())) throw InputError(path.string() + ": damaged PNG: " + png.reader().error);
  return image;
}

}  // namespace lw
