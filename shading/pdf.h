#pragma once
// PDF output: one page of the requested physical size, the shading as an embedded image and
// the strokes as vector paths above it (cairo's PDF surface). Written atomically.
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/polyline.h"
#include "shading/composite.h"
#include "shading/image.h"
#include "shading/page.h"

namespace lw {

struct PdfOptions {
  // Page size and where the image pixels land on it: pixel (x, y) is drawn at page mm
  // (image_x_mm + x * mm_per_px, image_y_mm + y * mm_per_px). page_layout() fills it.
  PageLayout layout;
  bool embed_shading = true;  // false: lines only, on white paper
  std::string title, subject;  // document information; empty: none
};

// `shading` may be empty (0 x 0): lines only. Stroke coordinates are the shading's pixels.
// Colours go to the PDF as sRGB (PDF DeviceRGB); throws InputError when writing fails.
void write_pdf(const std::filesystem::path& path, const Image& shading,
               const std::vector<Stroke>& strokes, const PdfOptions& options);

// The same page made as the image is, a band of rows at a time: each band of shading becomes
// its own image on the page (with one row of the band above under its top edge, so viewers
// that anti-alias image edges show no seam), then finish() draws the strokes above them all.
// The file is not held as float pixels, but cairo keeps every band's 8-bit copy (4 bytes a
// pixel) until the page is complete. Writes `path` directly: callers wrap it in
// write_atomically. Throws InputError when writing fails.
class PdfBandWriter {
 public:
  PdfBandWriter(const std::filesystem::path& path, const PdfOptions& options);
  // The same document appended to `memory` (for standard output), which must outlive it.
  PdfBandWriter(std::string& memory, const PdfOptions& options);
  ~PdfBandWriter();
  PdfBandWriter(const PdfBandWriter&) = delete;
  PdfBandWriter& operator=(const PdfBandWriter&) = delete;
  // Rows [y0, y0 + band.height) of the shading, top to bottom.
  void add_shading_rows(const Image& band, int y0);
  void finish(const std::vector<Stroke>& strokes);

 private:
  // Takes `surface` (destroyed with the writer); `name` for messages.
  PdfBandWriter(const std::filesystem::path& name, const PdfOptions& options, cairo_surface_t* surface);
  std::filesystem::path path_;
  PdfOptions options_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  Image last_row_;  // the previous band's last row, under the next band's top edge
};
// The same document in memory (for standard output).
std::string pdf_document(const Image& shading, const std::vector<Stroke>& strokes, const PdfOptions& options);

}  // namespace lw
