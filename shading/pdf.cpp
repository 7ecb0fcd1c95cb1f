#include "shading/pdf.h"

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

void draw_page(cairo_t* cr, const Image& shading, const std::vector<Stroke>& strokes,
               const PdfOptions& options) {
  const PageLayout& layout = options.layout;
  // From here on user space is image pixels, as for the raster.
  cairo_scale(cr, kPointsPerMm, kPointsPerMm);
  cairo_translate(cr, layout.image_x_mm, layout.image_y_mm);
  cairo_scale(cr, layout.mm_per_px, layout.mm_per_px);

  if (options.embed_shading && shading.width > 0 && shading.height > 0) {
    cairo_surface_t* image = cairo_drawing::srgb_surface(shading);
    cairo_save(cr);
    cairo_rectangle(cr, 0, 0, shading.width, shading.height);
    cairo_clip(cr);
    cairo_set_source_surface(cr, image, 0, 0);
    cairo_paint(cr);
    cairo_restore(cr);
    cairo_surface_destroy(image);
  }

  // Vector colours cannot stay linear in a PDF: viewers treat DeviceRGB as sRGB.
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    const glm::vec4 c = strokes[i].style.color;
    cairo_set_source_rgba(cr, srgb_from_linear(c.r), srgb_from_linear(c.g), srgb_from_linear(c.b), c.a);
    cairo_drawing::draw_stroke(cr, strokes[i]);
  }
}

}  // namespace

namespace {

// Draws the document onto a fresh PDF surface (its file or stream set by the caller) and
// finishes it; `name` for messages.
void draw_document(cairo_surface_t* surface, const std::filesystem::path& name, const Image& shading,
                   const std::vector<Stroke>& strokes, const PdfOptions& options) {
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> guard(surface, cairo_surface_destroy);
  throw_if_failed(cairo_surface_status(surface), name);
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "linework");
  if (!options.title.empty()) cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, options.title.c_str());
  if (!options.subject.empty())
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_SUBJECT, options.subject.c_str());
  // cairo dates every PDF with the current time unless told; an empty date is left out.
  const std::string date = source_date("%Y-%m-%dT%H:%M:%SZ");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, date.c_str());
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_MOD_DATE, date.c_str());
  cairo_t* cr = cairo_create(surface);
  draw_page(cr, shading, strokes, options);
  cairo_show_page(cr);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  throw_if_failed(drawn, name);
  cairo_surface_finish(surface);  // writes the file
  throw_if_failed(cairo_surface_status(surface), name);
}

void check_document(const std::filesystem::path& name, const std::vector<Stroke>& strokes, const PdfOptions& options) {
  for (const Stroke& s : strokes) LW_CHECK(s.widths_px.empty() || s.widths_px.size() == s.line.points.size());
  const PageLayout& layout = options.layout;
  if (!(layout.page.width_mm > 0 && layout.page.height_mm > 0 && layout.mm_per_px > 0))
    throw InputError(name.string() + ": PDF page size and mm per pixel must be positive");
}

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

void write_pdf(const std::filesystem::path& path, const Image& shading,
               const std::vector<Stroke>& strokes, const PdfOptions& options) {
  check_document(path, strokes, options);
  const PageLayout& layout = options.layout;
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    draw_document(cairo_pdf_surface_create(tmp.c_str(), layout.page.width_mm * kPointsPerMm,
                                           layout.page.height_mm * kPointsPerMm),
                  path, shading, strokes, options);
  });
}

std::string pdf_document(const Image& shading, const std::vector<Stroke>& strokes, const PdfOptions& options) {
  const std::filesystem::path name = "PDF";
  check_document(name, strokes, options);
  const PageLayout& layout = options.layout;
  std::string bytes;
  draw_document(cairo_pdf_surface_create_for_stream(append_bytes, &bytes, layout.page.width_mm * kPointsPerMm,
                                                    layout.page.height_mm * kPointsPerMm),
                name, shading, strokes, options);
  return bytes;
}

}  // namespace lw
