#include "shading/pdf.h"

#include <algorithm>
#include <memory>

#include <cairo-pdf.h>
#include <cairo.h>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "shading/source_date.h"

namespace lw {

namespace {

constexpr double kPointsPerMm = 72.0 / 25.4;

void throw_if_failed(cairo_status_t status, const std::filesystem::path& path) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw InputError(path.string() + ": cannot write PDF: " + cairo_status_to_string(status));
}

// From here on user space is image pixels, as for the raster.
void set_image_space(cairo_t* cr, const PageLayout& layout) {
  cairo_scale(cr, kPointsPerMm, kPointsPerMm);
  cairo_translate(cr, layout.image_x_mm, layout.image_y_mm);
  cairo_scale(cr, layout.mm_per_px, layout.mm_per_px);
}

// Image rows [y0, y0 + rows.height) painted where they belong, clipped to themselves.
void paint_rows(cairo_t* cr, const Image& rows, int y0) {
  cairo_surface_t* image = cairo_drawing::srgb_surface(rows);
  cairo_save(cr);
  cairo_rectangle(cr, 0, y0, rows.width, rows.height);
  cairo_clip(cr);
  cairo_set_source_surface(cr, image, 0, y0);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(image);
}

void draw_strokes(cairo_t* cr, const std::vector<Stroke>& strokes) {
  for (std::size_t i = 0; i < strokes.size();) {
    // A line set's strokes (they come set by set) go in one group, which cairo writes as a
    // form XObject of its own: the set stays one object for a PDF editor. No set: no group.
    std::size_t end = i + 1;
    while (end < strokes.size() && strokes[end].line_set == strokes[i].line_set) ++end;
    const bool group = strokes[i].line_set >= 0;
    if (group) cairo_push_group(cr);
    for (std::size_t k = i; k < end; ++k) {
      // Vector colours cannot stay linear in a PDF: viewers treat DeviceRGB as sRGB.
      const glm::vec4 c = strokes[k].style.color;
      cairo_set_source_rgba(cr, srgb_from_linear(c.r), srgb_from_linear(c.g), srgb_from_linear(c.b), c.a);
      cairo_drawing::draw_stroke(cr, strokes[k]);
    }
    if (group) {
      cairo_pop_group_to_source(cr);
      cairo_paint(cr);
    }
    i = end;
  }
}

}  // namespace

namespace {

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check_page(const std::filesystem::path& name, const PdfOptions& options) {
  const PageLayout& layout = options.layout;
  if (!(layout.page.width_mm > 0 && layout.page.height_mm > 0 && layout.mm_per_px > 0))
    throw InputError(name.string() + ": PDF page size and mm per pixel must be positive");
}

}  // namespace

PdfBandWriter::PdfBandWriter(const std::filesystem::path& path, const PdfOptions& options)
    : PdfBandWriter(path, options,
                    (check_page(path, options),
                     cairo_pdf_surface_create(path.c_str(), options.layout.page.width_mm * kPointsPerMm,
                                              options.layout.page.height_mm * kPointsPerMm))) {}

PdfBandWriter::PdfBandWriter(std::string& memory, const PdfOptions& options)
    : PdfBandWriter("PDF", options,
                    (check_page("PDF", options),
                     cairo_pdf_surface_create_for_stream(append_bytes, &memory,
                                                         options.layout.page.width_mm * kPointsPerMm,
                                                         options.layout.page.height_mm * kPointsPerMm))) {}

PdfBandWriter::PdfBandWriter(const std::filesystem::path& name, const PdfOptions& options, cairo_surface_t* surface)
    : path_(name), options_(options), surface_(surface) {
  throw_if_failed(cairo_surface_status(surface_), path_);
  cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "linework");
  if (!options.title.empty()) cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_TITLE, options.title.c_str());
  if (!options.subject.empty())
    cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_SUBJECT, options.subject.c_str());
  // cairo dates every PDF with the current time unless told; an empty date is left out.
  const std::string date = source_date("%Y-%m-%dT%H:%M:%SZ");
  cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATE_DATE, date.c_str());
  cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_MOD_DATE, date.c_str());
  cr_ = cairo_create(surface_);
  set_image_space(cr_, options.layout);
}

PdfBandWriter::~PdfBandWriter() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

void PdfBandWriter::add_shading_rows(const Image& band, int y0) {
  if (!options_.embed_shading || band.width <= 0 || band.height <= 0) return;
  if (last_row_.width == band.width) {
    Image rows(band.width, band.height + 1);
    std::copy(last_row_.pixels.begin(), last_row_.pixels.end(), rows.pixels.begin());
    std::copy(band.pixels.begin(), band.pixels.end(), rows.pixels.begin() + band.width);
    paint_rows(cr_, rows, y0 - 1);
  } else {
    paint_rows(cr_, band, y0);
  }
  last_row_ = Image(band.width, 1);
  std::copy(band.pixels.end() - band.width, band.pixels.end(), last_row_.pixels.begin());
}

void PdfBandWriter::finish(const std::vector<Stroke>& strokes) {
  for (const Stroke& s : strokes) LW_CHECK(s.widths_px.empty() || s.widths_px.size() == s.line.points.size());
  draw_strokes(cr_, strokes);
  cairo_show_page(cr_);
  const cairo_status_t drawn = cairo_status(cr_);
  cairo_destroy(cr_);
  cr_ = nullptr;
  throw_if_failed(drawn, path_);
  cairo_surface_finish(surface_);  // writes the file
  throw_if_failed(cairo_surface_status(surface_), path_);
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
