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

// The same document in memory (for standard output).
std::string pdf_document(const Image& shading, const std::vector<Stroke>& strokes, const PdfOptions& options);

}  // namespace lw
