#include "shading/page.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <utility>

#include "geometry/error.h"
#include "shading/image.h"

namespace lw {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

[[noreturn]] void bad_page(const std::string& name, const std::string& why) {
  throw InputError("page \"" + name + "\": " + why +
                   " (expected A0-A6, letter, legal, tabloid, or WxHmm / WxHin / WxHcm)");
}

bool parse_positive(std::string_view text, double& value) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value) && value > 0.0;
}

// "200x150mm" -> {200, 150}; "8.5x11in" -> {215.9, 279.4}.
PageSize parse_custom(const std::string& name, const std::string& text) {
  struct Unit {
    const char* suffix;
    double mm;
  };
  static constexpr Unit units[] = {{"mm", 1.0}, {"cm", 10.0}, {"in", 25.4}};
  for (const Unit& unit : units) {
    const std::string suffix = unit.suffix;
    if (text.size() <= suffix.size() || !text.ends_with(suffix)) continue;
    const std::string body = text.substr(0, text.size() - suffix.size());
    const std::size_t x = body.find('x');
    if (x == std::string::npos) bad_page(name, "no 'x' between width and height");
    double w = 0, h = 0;
    if (!parse_positive(std::string_view(body).substr(0, x), w) ||
        !parse_positive(std::string_view(body).substr(x + 1), h))
      bad_page(name, "width and height must be positive numbers");
    return {w * unit.mm, h * unit.mm};
  }
  bad_page(name, "unknown size");
}

}  // namespace

Orientation parse_orientation(const std::string& name) {
  const std::string n = lower(name);
  if (n.empty()) return Orientation::as_given;
  if (n == "portrait") return Orientation::portrait;
  if (n == "landscape") return Orientation::landscape;
  throw InputError("orientation \"" + name + "\": expected portrait or landscape");
}

PageSize parse_page(const std::string& name, Orientation orientation) {
  const std::string n = lower(name);
  // ISO 216 A sizes (portrait), then the US ones.
  static constexpr struct {
    const char* name;
    PageSize size;
  } named[] = {{"a0", {841, 1189}},  {"a1", {594, 841}},        {"a2", {420, 594}},
               {"a3", {297, 420}},   {"a4", {210, 297}},        {"a5", {148, 210}},
               {"a6", {105, 148}},   {"letter", {215.9, 279.4}}, {"legal", {215.9, 355.6}},
               {"tabloid", {279.4, 431.8}}};
  PageSize size;
  bool found = false;
  for (const auto& entry : named)
    if (n == entry.name) {
      size = entry.size;
      found = true;
    }
  if (!found) size = parse_custom(name, n);

  const bool is_landscape = size.width_mm > size.height_mm;
  if ((orientation == Orientation::portrait && is_landscape) ||
      (orientation == Orientation::landscape && !is_landscape && size.width_mm != size.height_mm))
    std::swap(size.width_mm, size.height_mm);
  return size;
}

PageLayout page_layout(const PageSize& page, double dpi, double margin_mm) {
  if (!(dpi > 0.0) || !std::isfinite(dpi)) throw InputError("dpi must be positive");
  if (!(margin_mm >= 0.0)) throw InputError("margin must not be negative");
  const double usable_w = page.width_mm - 2.0 * margin_mm;
  const double usable_h = page.height_mm - 2.0 * margin_mm;
  if (usable_w <= 0.0 || usable_h <= 0.0)
    throw InputError("margin " + std::to_string(margin_mm) + " mm leaves no room on the page");

  PageLayout layout;
  layout.page = page;
  layout.dpi = dpi;
  layout.margin_mm = margin_mm;
  layout.mm_per_px = 25.4 / dpi;
  // In double first: 1e308 inches must be refused, not rounded through an overflowing int.
  const double width_px = usable_w / layout.mm_per_px, height_px = usable_h / layout.mm_per_px;
  if (!(width_px < kMaxImageSide + 0.5 && height_px < kMaxImageSide + 0.5)) {
    char size[96];
    std::snprintf(size, sizeof size, "%.4g x %.4g mm at %.4g dpi is %.4g x %.4g pixels", page.width_mm,
                  page.height_mm, dpi, width_px, height_px);
    throw InputError(std::string("page ") + size + ", over " + std::to_string(kMaxImageSide) +
                     " per side: use a smaller page or --dpi");
  }
  layout.width_px = std::max(1, int(std::lround(usable_w / layout.mm_per_px)));
  layout.height_px = std::max(1, int(std::lround(usable_h / layout.mm_per_px)));
  layout.image_x_mm = 0.5 * (page.width_mm - layout.width_px * layout.mm_per_px);
  layout.image_y_mm = 0.5 * (page.height_mm - layout.height_px * layout.mm_per_px);
  return layout;
}

}  // namespace lw
