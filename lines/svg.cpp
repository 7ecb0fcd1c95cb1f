#include "lines/svg.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string_view>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "geometry/math.h"
#include "lines/line_types.h"

namespace lw {

namespace {

// Appends v rounded to `decimals`, without trailing zeros or a negative zero.
void append_number(std::string& out, double v, int decimals) {
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed, decimals);
  char* end = result.ptr;
  if (decimals > 0) {
    while (end[-1] == '0') --end;
    if (end[-1] == '.') --end;
  }
  std::string_view text(buffer, std::size_t(end - buffer));
  if (text == "-0") text = "0";
  out.append(text);
}

std::string number(double v, int decimals = 3) {
  std::string s;
  append_number(s, v, decimals);
  return s;
}

struct PathWriter {
  std::string& out;
  int decimals;
  void point(glm::dvec2 p) {
    append_number(out, p.x, decimals);
    out += ' ';
    append_number(out, p.y, decimals);
  }
  void command(char c, glm::dvec2 p) {
    out += c;
    point(p);
  }
};

std::string hex_colour(glm::vec4 linear) {
  static const char digits[] = "0123456789abcdef";
  std::string s = "#";
  for (int i = 0; i < 3; ++i) {
    const int v = int(std::lround(srgb_from_linear(double(linear[i])) * 255.0));
    s += digits[v >> 4];
    s += digits[v & 15];
  }
  return s;
}

// Stroke attributes for a <g> or a <path>.
std::string stroke_attributes(const StrokeStyle& style) {
  std::string a = " stroke=\"" + hex_colour(style.color) + "\" stroke-width=\"" +
                  number(style.width_px) + "\"";
  if (style.color.a < 1.0f) a += " stroke-opacity=\"" + number(double(style.color.a)) + "\"";
  if (!style.dash_px.empty()) {
    a += " stroke-dasharray=\"";
    const std::vector<double> dashes = dashes_for_round_caps(style.dash_px, style.width_px);
    for (std::size_t i = 0; i < dashes.size(); ++i) {
      if (i) a += ',';
      append_number(a, dashes[i], 3);
    }
    a += "\"";
  }
  return a;
}

bool same_style(const StrokeStyle& a, const StrokeStyle& b) {
  return a.color == b.color && a.width_px == b.width_px && a.dash_px == b.dash_px;
}

void append_polyline_path(std::string& d, const Polyline& line, int decimals) {
  PathWriter w{d, decimals};
  for (std::size_t i = 0; i < line.points.size(); ++i) {
    if (i == 1) d += 'L';
    else if (i > 1) d += ' ';
    if (i == 0) d += 'M';
    w.point(glm::dvec2(line.points[i]));
  }
  if (line.closed) d += 'Z';
}

// Stroke::curve's control points p0 c c p1 c c p2 ... as one M ... C path.
void append_curve_path(std::string& d, const std::vector<glm::dvec2>& controls, bool closed, int decimals) {
  LW_CHECK(controls.size() % 3 == 1);
  PathWriter w{d, decimals};
  w.command('M', controls.front());
  d += 'C';
  for (std::size_t i = 1; i < controls.size(); ++i) {
    if (i > 1) d += ' ';
    w.point(controls[i]);
  }
  if (closed) d += 'Z';
}

// The variable-width outline as in shading/composite.cpp: stroke_outline's one loop (two for a
// closed line), filled with the default nonzero rule.
void append_outline_path(std::string& d, const Polyline& line, const std::vector<double>& widths,
                         int decimals) {
  LW_CHECK(widths.size() == line.points.size());
  PathWriter w{d, decimals};
  for (const std::vector<glm::dvec2>& loop : stroke_outline(line, widths)) {
    if (loop.empty()) continue;
    w.command('M', loop[0]);
    for (std::size_t i = 1; i < loop.size(); ++i) w.command('L', loop[i]);
    d += 'Z';
  }
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// An XML name from a file stem: "lw-" first unless it starts with a letter, and any character
// but letters, digits, '-' and '_' replaced by '-'. Empty stays empty.
std::string id_prefix(const std::string& stem) {
  if (stem.empty()) return {};
  std::string id = std::isalpha(static_cast<unsigned char>(stem.front())) ? "" : "lw-";
  for (char c : stem) id += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '-';
  return id + "-";
}

std::string layer_id(const std::string& prefix, const std::string& label, std::size_t index) {
  std::string id = prefix + "layer" + std::to_string(index + 1) + "-";
  for (char c : label) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  return id;
}

}  // namespace

std::string base64_encode(const std::string& bytes) {
  static const char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = unsigned(static_cast<unsigned char>(bytes[i])) << 16 |
                       unsigned(static_cast<unsigned char>(bytes[i + 1])) << 8 |
                       unsigned(static_cast<unsigned char>(bytes[i + 2]));
    out += table[v >> 18];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = unsigned(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= unsigned(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += table[v >> 18];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::vector<SvgLayer> layers_by_type_and_visibility(const std::vector<Stroke>& strokes) {
  std::vector<SvgLayer> layers;
  for (int visible = 0; visible < 2; ++visible)
    for (int t = 0; t < kLineTypeCount; ++t) {
      SvgLayer layer;
      for (std::size_t i = 0; i < strokes.size(); ++i)
        if (int(strokes[i].line.type) == t && strokes[i].line.visible() == bool(visible))
          layer.strokes.push_back(i);
      if (layer.strokes.empty()) continue;
      layer.label = std::string(line_type_name(LineType(t))) + (visible ? " visible" : " hidden");
      layers.push_back(std::move(layer));
    }
  return layers;
}

std::vector<SvgLayer> layers_by_line_set(const std::vector<Stroke>& strokes, const std::vector<std::string>& names) {
  std::vector<SvgLayer> layers(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) layers[k].label = names[k];
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    const int set = strokes[i].line_set;
    if (set >= 0 && std::size_t(set) < layers.size()) layers[std::size_t(set)].strokes.push_back(i);
  }
  std::erase_if(layers, [](const SvgLayer& layer) { return layer.strokes.empty(); });
  return layers;
}

std::string svg_document(const std::vector<Stroke>& strokes, const std::vector<SvgLayer>& layers,
                         const SvgOptions& o) {
  if (o.width_px <= 0 || o.height_px <= 0)
    throw InputError("SVG: canvas size must be positive (got " + std::to_string(o.width_px) + "x" +
                     std::to_string(o.height_px) + ")");
  LW_CHECK(o.mm_per_px > 0 && o.margin_mm >= 0 && o.decimals >= 0 && o.decimals <= 6);
  for (const Stroke& stroke : strokes)
    LW_CHECK(stroke.widths_px.empty() || stroke.widths_px.size() == stroke.line.points.size());
  // The document: the page when one is given, else the canvas and its margin, in user units
  // of one image pixel with the canvas at the origin.
  const bool page = o.page_width_mm > 0 && o.page_height_mm > 0;
  const double margin_px = o.margin_mm / o.mm_per_px;
  const double view_x = page ? -o.image_x_mm / o.mm_per_px : -margin_px;
  const double view_y = page ? -o.image_y_mm / o.mm_per_px : -margin_px;
  const double view_w = page ? o.page_width_mm / o.mm_per_px : o.width_px + 2 * margin_px;
  const double view_h = page ? o.page_height_mm / o.mm_per_px : o.height_px + 2 * margin_px;
  const std::string prefix = id_prefix(o.id_prefix);

  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\"\n"
       "     xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\"\n"
       "     xmlns:sodipodi=\"http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd\"\n";
  if (!o.title.empty() || !o.description.empty())
    s += "     xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\" xmlns:cc=\"http://creativecommons.org/ns#\"\n"
         "     xmlns:dc=\"http://purl.org/dc/elements/1.1/\"\n";
  s += "     version=\"1.1\" width=\"" + number(view_w * o.mm_per_px) + "mm\" height=\"" +
       number(view_h * o.mm_per_px) + "mm\"\n";
  s += "     viewBox=\"" + number(view_x) + " " + number(view_y) + " " + number(view_w) + " " + number(view_h) + "\">\n";
  s += "<!-- linework: 1 user unit = 1 image pixel = " + number(o.mm_per_px, 5) + " mm -->\n";
  if (!o.title.empty()) s += "<title>" + xml_escape(o.title) + "</title>\n";
  if (!o.description.empty()) s += "<desc>" + xml_escape(o.description) + "</desc>\n";
  if (!o.title.empty() || !o.description.empty()) {
    s += "<metadata><rdf:RDF><cc:Work rdf:about=\"\">";
    if (!o.title.empty()) s += "<dc:title>" + xml_escape(o.title) + "</dc:title>";
    if (!o.description.empty()) s += "<dc:description>" + xml_escape(o.description) + "</dc:description>";
    s += "<dc:creator><cc:Agent><dc:title>Linework</dc:title></cc:Agent></dc:creator></cc:Work></rdf:RDF></metadata>\n";
  }
  // Inkscape shows lengths in millimetres, the unit the document is made in.
  s += "<sodipodi:namedview id=\"" + prefix + "namedview\" inkscape:document-units=\"mm\"/>\n";

  if (!o.underlay_png.empty()) {
    s += "<g inkscape:groupmode=\"layer\" id=\"" + prefix + "layer0-shading\" inkscape:label=\"shading\">\n";
    s += "<image x=\"0\" y=\"0\" width=\"" + std::to_string(o.width_px) + "\" height=\"" +
         std::to_string(o.height_px) + "\" preserveAspectRatio=\"none\" xlink:href=\"data:image/png;base64,";
    s += base64_encode(o.underlay_png);
    s += "\"/>\n</g>\n";
  }

  for (std::size_t l = 0; l < layers.size(); ++l) {
    const SvgLayer& layer = layers[l];
    if (layer.strokes.empty()) continue;
    const StrokeStyle& group_style = strokes[layer.strokes.front()].style;
    s += "<g inkscape:groupmode=\"layer\" id=\"" + layer_id(prefix, layer.label, l) + "\" inkscape:label=\"" +
         xml_escape(layer.label) + "\" fill=\"none\"" + stroke_attributes(group_style) +
         " stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
    for (std::size_t index : layer.strokes) {
      LW_CHECK(index < strokes.size());
      const Stroke& stroke = strokes[index];
      if (stroke.line.points.empty()) continue;
      // A width profile is written as a filled outline (discs and tangent quads, nonzero fill).
      const bool outline = !stroke.widths_px.empty();
      s += "<path";
      if (outline) {
        s += " fill=\"" + hex_colour(stroke.style.color) + "\" stroke=\"none\"";
        if (stroke.style.color.a < 1.0f) s += " fill-opacity=\"" + number(double(stroke.style.color.a)) + "\"";
      } else if (!same_style(stroke.style, group_style)) {
        s += stroke_attributes(stroke.style);
      }
      s += " d=\"";
      if (outline) append_outline_path(s, stroke.line, stroke.widths_px, o.decimals);
      // A two-point stroke's curve is its chord: written as the line it is.
      else if (!stroke.curve.empty() && stroke.line.points.size() > 2)
        append_curve_path(s, stroke.curve, stroke.line.closed, o.decimals);
      else append_polyline_path(s, stroke.line, o.decimals);
      s += "\"/>\n";
    }
    s += "</g>\n";
  }
  s += "</svg>\n";
  return s;
}

std::string svg_document(const std::vector<Stroke>& strokes, const SvgOptions& options) {
  return svg_document(strokes, layers_by_type_and_visibility(strokes), options);
}

void write_svg(const std::filesystem::path& path, const std::vector<Stroke>& strokes,
               const SvgOptions& options) {
  write_text_atomically(path, svg_document(strokes, options));
}

}  // namespace lw
