#pragma once
// PDF output: one page of the requested physical size, the shading as embedded images and the
// strokes as vector paths above them. Written by Linework itself, not cairo's PDF surface:
// cairo deflates every image on one core when the page ends and keeps a copy of each until
// then (2 s and 280 MB at A3 600 dpi); here each band is compressed on all cores (the PNG
// writer's filters and deflate, PDF's /Predictor 15) and written out as soon as it is shaded.
#include <filesystem>
#include <memory>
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
// Each band is written to the file as it comes: memory holds one band and the strokes. Writes
// `path` directly: callers wrap it in write_atomically. Throws InputError when writing fails.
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
  struct Output;  // the file or memory, and the objects' offsets
  struct PlacedImage {
    int object = 0;     // the image XObject's number
    int first_row = 0;  // image row of its top row (a row above the band it shows)
    int rows = 0;       // its rows
    int shown_from = 0;  // the rows it shows: [shown_from, first_row + rows)
  };
  std::unique_ptr<Output> out_;
  PdfOptions options_;
  std::vector<PlacedImage> images_;
  Image last_row_;  // the previous band's last row, under the next band's top edge
};
// The same document in memory (for standard output).
std::string pdf_document(const Image& shading, const std::vector<Stroke>& strokes, const PdfOptions& options);

}  // namespace lw
