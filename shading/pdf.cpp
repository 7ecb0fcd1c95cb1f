#include "shading/pdf.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string_view>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "shading/png_io.h"
#include "shading/source_date.h"
#include "shading/srgb8.h"

namespace lw {

namespace {

constexpr double kPointsPerMm = 72.0 / 25.4;
constexpr int kCompression = 6;  // zlib level, as the PNG writer's default

// A number as PDF writes it: fixed point, at most 4 decimals (a 10,000th of a pixel), no
// trailing zeros, never an exponent (PDF has none) or "-0". Magnitudes are held to 1e9 (a
// point that far off the page, in pixels, is off it either way), so no number runs to
// hundreds of digits.
void put_number(std::string& out, double v) {
  constexpr double kLargest = 1e9;
  v = std::isfinite(v) ? std::clamp(v, -kLargest, kLargest) : 0.0;
  char text[64];
  const std::to_chars_result r = std::to_chars(text, text + sizeof text, v, std::chars_format::fixed, 4);
  LW_CHECK(r.ec == std::errc());  // 1e9 with 4 decimals fits many times over
  std::string_view s(text, std::size_t(r.ptr - text));
  if (s.find('.') != std::string_view::npos) {
    while (s.back() == '0') s.remove_suffix(1);
    if (s.back() == '.') s.remove_suffix(1);
  }
  if (s == "-0") s = "0";
  out += s;
}

std::string numbers(std::initializer_list<double> values) {
  std::string out;
  for (double v : values) {
    if (!out.empty()) out += ' ';
    put_number(out, v);
  }
  return out;
}

// A text string for the document information: literal when plain ASCII, else UTF-16BE with a
// byte order mark (PDF's only Unicode text encoding), as hex.
std::string text_string(const std::string& utf8) {
  const bool ascii = std::all_of(utf8.begin(), utf8.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
  if (ascii) {
    std::string out = "(";
    for (char c : utf8) {
      if (c == '(' || c == ')' || c == '\\') out += '\\';
      out += c;
    }
    return out + ")";
  }
  std::u16string units;
  for (std::size_t i = 0; i < utf8.size();) {
    const auto b = static_cast<unsigned char>(utf8[i]);
    const int length = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
    char32_t code = 0xfffd;
    if (length > 0 && i + std::size_t(length) <= utf8.size()) {
      code = length == 1 ? b : b & (0x7f >> length);
      for (int k = 1; k < length; ++k) code = code << 6 | (static_cast<unsigned char>(utf8[i + std::size_t(k)]) & 0x3f);
      i += std::size_t(length);
    } else {
      ++i;
    }
    if (code >= 0x10000) {
      code -= 0x10000;
      units.push_back(char16_t(0xd800 + (code >> 10)));
      units.push_back(char16_t(0xdc00 + (code & 0x3ff)));
    } else {
      units.push_back(char16_t(code));
    }
  }
  static const char* hex = "0123456789ABCDEF";
  std::string out = "<FEFF";
  for (char16_t u : units)
    for (int shift = 12; shift >= 0; shift -= 4) out += hex[(u >> shift) & 0xf];
  return out + ">";
}

std::string deflated(const std::string& bytes) {
  uLongf size = compressBound(uLong(bytes.size()));
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(bytes.data()),
                uLong(bytes.size()), kCompression) != Z_OK)
    throw std::bad_alloc();
  out.resize(size);
  return out;
}

// The band as 8-bit sRGB (straight colour, for PDF's DeviceRGB) and, when some pixel is not
// opaque, its alpha (the image's soft mask).
struct EncodedRows {
  std::vector<std::uint8_t> rgb, alpha;
};

// `above` (a row, or none) then `image`'s rows, encoded as one image.
EncodedRows encode_rows(const Image* above, const Image& image) {
  EncodedRows out;
  const std::size_t leading = above != nullptr ? above->pixels.size() : 0;
  const std::size_t count = leading + image.pixels.size();
  const auto pixel = [&](std::size_t i) { return i < leading ? above->pixels[i] : image.pixels[i - leading]; };
  out.rgb.resize(3 * count);
  std::atomic<bool> translucent{false};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
    bool any = false;
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      const glm::vec4 p = pixel(i);  // linear, premultiplied
      const float a = std::clamp(p.a, 0.0f, 1.0f);
      std::uint8_t* rgb = &out.rgb[3 * i];
      if (a >= 1.0f) {
        rgb[0] = srgb8_from_linear(p.r), rgb[1] = srgb8_from_linear(p.g), rgb[2] = srgb8_from_linear(p.b);
        continue;
      }
      any = true;
      const float unpremultiply = a > 0.0f ? 1.0f / a : 0.0f;
      rgb[0] = srgb8_from_linear(p.r * unpremultiply), rgb[1] = srgb8_from_linear(p.g * unpremultiply),
      rgb[2] = srgb8_from_linear(p.b * unpremultiply);
    }
    if (any) translucent.store(true, std::memory_order_relaxed);
  });
  if (translucent.load()) {
    out.alpha.resize(count);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i)
        out.alpha[i] = std::uint8_t(std::lround(std::clamp(pixel(i).a, 0.0f, 1.0f) * 255.0f));
    });
  }
  return out;
}

void check_page(const std::filesystem::path& name, const PdfOptions& options) {
  const PageLayout& layout = options.layout;
  if (!(layout.page.width_mm > 0 && layout.page.height_mm > 0 && layout.mm_per_px > 0))
    throw InputError(name.string() + ": PDF page size and mm per pixel must be positive");
}

}  // namespace

// Bytes to the file or to memory, with each object's offset for the cross-reference table.
struct PdfBandWriter::Output {
  std::filesystem::path name;
  std::FILE* file = nullptr;
  std::string* memory = nullptr;
  std::size_t offset = 0;
  std::vector<std::size_t> offsets{0};  // by object number; object 0 is the free list's head

  ~Output() {
    if (file) std::fclose(file);
  }
  void put(std::string_view bytes) {
    offset += bytes.size();
    if (memory) {
      memory->append(bytes);
      return;
    }
    if (std::fwrite(bytes.data(), 1, bytes.size(), file) != bytes.size())
      throw InputError(name.string() + ": cannot write PDF (disk full or not writable?)");
  }
  int reserve() {
    offsets.push_back(0);
    return int(offsets.size() - 1);
  }
  void begin(int object) {
    offsets[std::size_t(object)] = offset;
    put(std::to_string(object) + " 0 obj\n");
  }
  void object(int object, const std::string& body) {
    begin(object);
    put(body);
    put("\nendobj\n");
  }
  // A stream object: `dictionary` is the entries besides /Length.
  void stream(int object, const std::string& dictionary, std::string_view data) {
    begin(object);
    put("<< " + dictionary + " /Length " + std::to_string(data.size()) + " >>\nstream\n");
    put(data);
    put("\nendstream\nendobj\n");
  }
  void close() {
    if (!file) return;
    std::FILE* f = file;
    file = nullptr;
    const bool flushed = std::fflush(f) == 0;
    if (std::fclose(f) != 0 || !flushed)
      throw InputError(name.string() + ": cannot write PDF (disk full or not writable?)");
  }
};

namespace {

std::string_view bytes_of(const std::vector<std::uint8_t>& v) {
  return {reinterpret_cast<const char*>(v.data()), v.size()};
}

std::string image_dictionary(int width, int rows, int colours, const char* colour_space) {
  const std::string w = std::to_string(width);
  return "/Type /XObject /Subtype /Image /Width " + w + " /Height " + std::to_string(rows) + " /ColorSpace " +
         colour_space + " /BitsPerComponent 8 /Interpolate true /Filter /FlateDecode /DecodeParms << /Predictor 15 /Colors " +
         std::to_string(colours) + " /BitsPerComponent 8 /Columns " + w + " >>";
}

// The page's drawing operators for strokes, and the graphics states (opacities) they use.
struct StrokeContent {
  std::map<float, std::string> opacities;  // alpha -> ExtGState name

  const std::string& opacity(float alpha) {
    auto [it, added] = opacities.try_emplace(alpha);
    if (added) it->second = "a" + std::to_string(opacities.size() - 1);
    return it->second;
  }

  template <typename Point>
  void path(std::string& out, const std::vector<Point>& points, bool closed) {
    if (points.empty()) return;
    out += numbers({points[0].x, points[0].y}) + " m\n";
    for (std::size_t i = 1; i < points.size(); ++i) out += numbers({points[i].x, points[i].y}) + " l\n";
    if (closed) out += "h\n";
  }

  // As cairo_drawing::draw_stroke: a width profile is a filled outline, else the curve or the
  // polyline, stroked with round caps and joins.
  void draw(std::string& out, const Stroke& stroke) {
    if (stroke.line.points.empty()) return;
    const glm::vec4 c = stroke.style.color;
    // Vector colours cannot stay linear in a PDF: viewers treat DeviceRGB as sRGB.
    const std::string colour =
        numbers({srgb_from_linear(c.r), srgb_from_linear(c.g), srgb_from_linear(c.b)});
    out += "/" + opacity(std::clamp(c.a, 0.0f, 1.0f)) + " gs\n";
    if (!stroke.widths_px.empty()) {
      out += colour + " rg\n";
      for (const std::vector<glm::dvec2>& loop : stroke_outline(stroke.line, stroke.widths_px)) path(out, loop, true);
      out += "f\n";
      return;
    }
    // PDF draws a width of 0 as the thinnest line the device can; cairo draws nothing.
    if (!(stroke.style.width_px > 0.0)) return;
    out += colour + " RG\n";
    put_number(out, stroke.style.width_px);
    out += " w 1 J 1 j [";
    std::vector<double> dashes = dashes_for_round_caps(stroke.style.dash_px, stroke.style.width_px);
    // PDF forbids a pattern that is all zeros or has a negative length (the command line refuses
    // them; a library caller may not): drawn solid, as SVG viewers draw such a pattern.
    const bool valid = std::all_of(dashes.begin(), dashes.end(), [](double d) { return d >= 0.0; }) &&
                       std::any_of(dashes.begin(), dashes.end(), [](double d) { return d > 0.0; });
    if (!valid) dashes.clear();
    for (std::size_t i = 0; i < dashes.size(); ++i) {
      if (i > 0) out += ' ';
      put_number(out, dashes[i]);
    }
    out += "] 0 d\n";
    const std::vector<glm::dvec2>& curve = stroke.curve;
    if (curve.size() >= 4) {
      out += numbers({curve[0].x, curve[0].y}) + " m\n";
      for (std::size_t i = 1; i + 2 < curve.size(); i += 3)
        out += numbers({curve[i].x, curve[i].y, curve[i + 1].x, curve[i + 1].y, curve[i + 2].x, curve[i + 2].y}) + " c\n";
      // A fitted closed line already ends where it starts; closing makes the join a join.
      if (stroke.line.closed) out += "h\n";
    } else {
      path(out, stroke.line.points, stroke.line.closed);
    }
    out += "S\n";
  }
};

}  // namespace

PdfBandWriter::PdfBandWriter(const std::filesystem::path& path, const PdfOptions& options)
    : out_(std::make_unique<Output>()), options_(options) {
  check_page(path, options);
  out_->name = path;
  out_->file = std::fopen(path.c_str(), "wb");
  if (!out_->file) throw InputError(path.string() + ": cannot write PDF: " + std::strerror(errno));
  out_->put("%PDF-1.5\n%\xe2\xe3\xcf\xd3\n");
}

PdfBandWriter::PdfBandWriter(std::string& memory, const PdfOptions& options)
    : out_(std::make_unique<Output>()), options_(options) {
  check_page("PDF", options);
  out_->name = "PDF";
  out_->memory = &memory;
  out_->put("%PDF-1.5\n%\xe2\xe3\xcf\xd3\n");
}

PdfBandWriter::~PdfBandWriter() = default;

void PdfBandWriter::add_shading_rows(const Image& band, int y0) {
  if (!options_.embed_shading || band.width <= 0 || band.height <= 0) return;
  // Each band but the first starts a row early, under the band above, so viewers that
  // anti-alias image edges show no seam; the page clips it to its own rows.
  const bool overlap = last_row_.width == band.width;
  const EncodedRows encoded = encode_rows(overlap ? &last_row_ : nullptr, band);
  const int width = band.width, rows = band.height + (overlap ? 1 : 0);
  PlacedImage placed;
  placed.first_row = overlap ? y0 - 1 : y0;
  placed.rows = rows;
  placed.shown_from = y0;
  std::string dictionary = image_dictionary(width, rows, 3, "/DeviceRGB");
  if (!encoded.alpha.empty()) {
    const int mask = out_->reserve();
    out_->stream(mask, image_dictionary(width, rows, 1, "/DeviceGray"),
                 bytes_of(zlib_png_rows(encoded.alpha.data(), width, rows, 1, kCompression)));
    dictionary += " /SMask " + std::to_string(mask) + " 0 R";
  }
  placed.object = out_->reserve();
  out_->stream(placed.object, dictionary, bytes_of(zlib_png_rows(encoded.rgb.data(), width, rows, 3, kCompression)));
  images_.push_back(placed);
  last_row_ = Image(band.width, 1);
  std::copy(band.pixels.end() - band.width, band.pixels.end(), last_row_.pixels.begin());
}

void PdfBandWriter::finish(const std::vector<Stroke>& strokes) {
  for (const Stroke& s : strokes) LW_CHECK(s.widths_px.empty() || s.widths_px.size() == s.line.points.size());
  Output& out = *out_;
  const PageLayout& layout = options_.layout;
  const int resources = out.reserve();
  std::string xobjects;
  for (std::size_t i = 0; i < images_.size(); ++i)
    xobjects += " /Im" + std::to_string(i) + " " + std::to_string(images_[i].object) + " 0 R";

  // From here on user space is image pixels, y down, as for the raster.
  const double scale = layout.mm_per_px * kPointsPerMm;
  std::string page = "q\n" + numbers({scale, 0, 0, -scale, layout.image_x_mm * kPointsPerMm,
                                      (layout.page.height_mm - layout.image_y_mm) * kPointsPerMm}) + " cm\n";
  const int width = layout.width_px;
  for (std::size_t i = 0; i < images_.size(); ++i) {
    const PlacedImage& image = images_[i];
    const int shown_rows = image.first_row + image.rows - image.shown_from;
    // An image fills the unit square with its first row at the top: in y-down pixels that is
    // x = width u, y = first_row + rows (1 - v).
    page += "q 0 " + std::to_string(image.shown_from) + " " + std::to_string(width) + " " + std::to_string(shown_rows) +
            " re W n " + std::to_string(width) + " 0 0 -" + std::to_string(image.rows) + " 0 " +
            std::to_string(image.first_row + image.rows) + " cm /Im" + std::to_string(i) + " Do Q\n";
  }
  // The page in pixels: the bounds of a line set's group, which must not clip what the page shows.
  const double x0 = -layout.image_x_mm / layout.mm_per_px, y0 = -layout.image_y_mm / layout.mm_per_px;
  const double x1 = (layout.page.width_mm - layout.image_x_mm) / layout.mm_per_px;
  const double y1 = (layout.page.height_mm - layout.image_y_mm) / layout.mm_per_px;
  StrokeContent content;
  int forms = 0;
  for (std::size_t i = 0; i < strokes.size();) {
    // A line set's strokes (they come set by set) go in a group of their own, a form XObject:
    // the set stays one object for a PDF editor. No set: no group.
    std::size_t end = i + 1;
    while (end < strokes.size() && strokes[end].line_set == strokes[i].line_set) ++end;
    if (strokes[i].line_set < 0) {
      for (std::size_t k = i; k < end; ++k) content.draw(page, strokes[k]);
    } else {
      std::string form;
      for (std::size_t k = i; k < end; ++k) content.draw(form, strokes[k]);
      const int object = out.reserve();
      out.stream(object,
                 "/Type /XObject /Subtype /Form /BBox [" + numbers({x0, y0, x1, y1}) +
                     "] /Group << /Type /Group /S /Transparency >> /Resources " + std::to_string(resources) +
                     " 0 R /Filter /FlateDecode",
                 deflated(form));
      const std::string name = "Fm" + std::to_string(forms++);
      xobjects += " /" + name + " " + std::to_string(object) + " 0 R";
      page += "/" + name + " Do\n";
    }
    i = end;
  }
  page += "Q\n";

  std::string states;
  for (const auto& [alpha, name] : content.opacities) {
    states += " /" + name + " << /Type /ExtGState /CA ";
    put_number(states, alpha);
    states += " /ca ";
    put_number(states, alpha);
    states += " >>";
  }
  out.object(resources, "<< /XObject <<" + xobjects + " >> /ExtGState <<" + states + " >> >>");
  const int contents = out.reserve();
  out.stream(contents, "/Filter /FlateDecode", deflated(page));
  const int pages = out.reserve(), page_object = out.reserve(), catalog = out.reserve(), info = out.reserve();
  out.object(page_object, "<< /Type /Page /Parent " + std::to_string(pages) + " 0 R /MediaBox [0 0 " +
                              numbers({layout.page.width_mm * kPointsPerMm, layout.page.height_mm * kPointsPerMm}) +
                              "] /Resources " + std::to_string(resources) + " 0 R /Contents " + std::to_string(contents) +
                              " 0 R /Group << /Type /Group /S /Transparency /I true /CS /DeviceRGB >> >>");
  out.object(pages, "<< /Type /Pages /Kids [" + std::to_string(page_object) + " 0 R] /Count 1 >>");
  out.object(catalog, "<< /Type /Catalog /Pages " + std::to_string(pages) + " 0 R >>");
  std::string information = "<< /Creator (linework) /Producer (linework)";
  if (!options_.title.empty()) information += " /Title " + text_string(options_.title);
  if (!options_.subject.empty()) information += " /Subject " + text_string(options_.subject);
  // No date unless SOURCE_DATE_EPOCH gives one: two runs give the same bytes.
  const std::string date = source_date("D:%Y%m%d%H%M%SZ");
  if (!date.empty()) information += " /CreationDate (" + date + ") /ModDate (" + date + ")";
  out.object(info, information + " >>");

  const std::size_t xref = out.offset;
  std::string table = "xref\n0 " + std::to_string(out.offsets.size()) + "\n0000000000 65535 f \n";
  for (std::size_t k = 1; k < out.offsets.size(); ++k) {
    char entry[32];
    std::snprintf(entry, sizeof entry, "%010zu 00000 n \n", out.offsets[k]);
    table += entry;
  }
  table += "trailer\n<< /Size " + std::to_string(out.offsets.size()) + " /Root " + std::to_string(catalog) +
           " 0 R /Info " + std::to_string(info) + " 0 R >>\nstartxref\n" + std::to_string(xref) + "\n%%EOF\n";
  out.put(table);
  out.close();
}

void write_pdf(const std::filesystem::path& path, const Image& shading,
               const std::vector<Stroke>& strokes, const PdfOptions& options) {
  for (const Stroke& s : strokes) LW_CHECK(s.widths_px.empty() || s.widths_px.size() == s.line.points.size());
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    PdfBandWriter writer(tmp, options);
    writer.add_shading_rows(shading, 0);
    writer.finish(strokes);
  });
}

std::string pdf_document(const Image& shading, const std::vector<Stroke>& strokes, const PdfOptions& options) {
  std::string bytes;
  {
    PdfBandWriter writer(bytes, options);
    writer.add_shading_rows(shading, 0);
    writer.finish(strokes);
  }
  return bytes;
}

}  // namespace lw
