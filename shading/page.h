#pragma once
// Print sizes: a named or custom paper size in millimetres, and the pixel raster that fills it
// at a given resolution. Everything downstream (raster, PDF, SVG) shares one PageLayout so the
// three outputs line up: image pixel (x, y) sits at page mm (image_x_mm + x * mm_per_px, ...).
#include <string>

namespace lw {

enum class Orientation {
  as_given,   // named sizes are portrait; custom sizes keep the order they were written in
  portrait,   // height >= width
  landscape,  // width >= height
};

// "portrait" | "landscape" | "" (as_given); throws InputError for anything else.
Orientation parse_orientation(const std::string& name);

struct PageSize {
  double width_mm = 210.0;
  double height_mm = 297.0;
};

// "A0" ... "A6", "letter", "legal", "tabloid" (case-insensitive) or "WxHmm" / "WxHin" / "WxHcm"
// (e.g. "200x150mm", "8.5x11in"); throws InputError naming the page and the problem.
PageSize parse_page(const std::string& name, Orientation orientation = Orientation::as_given);

// The image that fills a page at `dpi`, inside a margin on every side.
struct PageLayout {
  PageSize page;
  double dpi = 300.0;
  double margin_mm = 0.0;
  int width_px = 0;   // image size: round((page - 2 margin) * dpi / 25.4), at least 1
  int height_px = 0;
  double mm_per_px = 25.4 / 300.0;  // exactly 25.4 / dpi, so the raster's DPI tag is honest
  double image_x_mm = 0.0;          // top-left corner of the image on the page; the rounding
  double image_y_mm = 0.0;          // remainder (< 1 px) is split evenly, so it is centred
};

// Throws InputError when dpi <= 0, the margin is negative, or the margins leave no room.
PageLayout page_layout(const PageSize& page, double dpi = 300.0, double margin_mm = 0.0);

}  // namespace lw
