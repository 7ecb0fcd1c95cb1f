#include "shading/contact_sheet.h"

#include <algorithm>
#include <cmath>

#include <cairo.h>

#include "geometry/error.h"

namespace lw {

Image resize_to_width(const Image& image, int width) {
  LW_CHECK(image.width > 0 && image.height > 0 && width > 0);
  const double scale = double(image.width) / width;
  const int height = std::max(1, int(std::lround(image.height / scale)));
  Image out(width, height);
  for (int y = 0; y < height; ++y) {
    const double y0 = y * scale, y1 = std::min(double(image.height), (y + 1) * scale);
    for (int x = 0; x < width; ++x) {
      const double x0 = x * scale, x1 = std::min(double(image.width), (x + 1) * scale);
      glm::dvec4 sum(0.0);
      double weight = 0;
      for (int sy = int(y0); sy < int(std::ceil(y1)); ++sy) {
        const double wy = std::min(y1, sy + 1.0) - std::max(y0, double(sy));
        for (int sx = int(x0); sx < int(std::ceil(x1)); ++sx) {
          const double w = wy * (std::min(x1, sx + 1.0) - std::max(x0, double(sx)));
          sum += w * glm::dvec4(image.at(sx, sy));
          weight += w;
        }
      }
      out.at(x, y) = weight > 0 ? glm::vec4(sum / weight) : glm::vec4(0.0f);
    }
  }
  return out;
}

namespace {

// Label text is drawn with cairo into an 8-bit mask, then blended as ink into the image.
void draw_label(Image& sheet, const std::string& text, int x, int y, int width, int height) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_A8, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, height * 0.55);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  cairo_move_to(cr, (width - extents.width) / 2 - extents.x_bearing, height * 0.7);
  cairo_show_text(cr, text.c_str());
  cairo_surface_flush(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int j = 0; j < height && y + j < sheet.height; ++j)
    for (int i = 0; i < width && x + i < sheet.width; ++i) {
      const float a = data[j * stride + i] / 255.0f;
      glm::vec4& p = sheet.at(x + i, y + j);
      p = glm::vec4(glm::vec3(p) * (1.0f - a) + glm::vec3(0.02f) * a, 1.0f);
    }
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
}

}  // namespace

Image contact_sheet(const std::vector<Image>& images, const std::vector<std::string>& labels, int columns,
                    int cell_width) {
  if (images.empty()) throw InputError("contact sheet: no images");
  columns = std::max(1, std::min(columns, int(images.size())));
  std::vector<Image> cells;
  int cell_height = 0;
  for (const Image& image : images) {
    cells.push_back(resize_to_width(image, cell_width));
    cell_height = std::max(cell_height, cells.back().height);
  }
  const int label_height = std::max(14, cell_width / 14);
  const int gap = std::max(4, cell_width / 40);
  const int rows = (int(cells.size()) + columns - 1) / columns;
  Image sheet(columns * (cell_width + gap) + gap, rows * (cell_height + label_height + gap) + gap, glm::vec4(1.0f));
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int cx = gap + int(i) % columns * (cell_width + gap);
    const int cy = gap + int(i) / columns * (cell_height + label_height + gap);
    const Image& cell = cells[i];
    for (int y = 0; y < cell.height; ++y)
      for (int x = 0; x < cell.width; ++x) {
        const glm::vec4 p = cell.at(x, y);  // premultiplied: over white
        sheet.at(cx + x, cy + y) = glm::vec4(glm::vec3(p) + glm::vec3(1.0f - p.a), 1.0f);
      }
    if (i < labels.size()) draw_label(sheet, labels[i], cx, cy + cell_height, cell_width, label_height);
  }
  return sheet;
}

}  // namespace lw
