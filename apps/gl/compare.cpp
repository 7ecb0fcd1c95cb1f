// `linework compare MESH...`: renders one camera both ways, the exact lines and the report's
// geometry-shader outlines (headless GL), and measures how far the GL image is from the exact
// one: line recall and precision, gaps along the exact chains (the report's feathering), the
// visible length lost to depth clipping (its section 2.3), and the shading difference per style.
#ifdef LINEWORK_HAVE_GL

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/gl/gl_commands.h"
#include "apps/numbers.h"
#include "apps/parse.h"
#include "apps/pipeline.h"
#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "lines/chain.h"
#include "lines/line_types.h"
#include "lines/visibility.h"
#include "shading/gl/compare.h"
#include "shading/gl/framebuffer.h"
#include "shading/gl/gl_context.h"
#include "shading/gl/render_gl.h"
#include "shading/shade.h"

namespace lw {

void say_if_samples_capped(const char* who, int wanted) {
  static bool said = false;
  const int used = msaa_samples(wanted);
  if (said || used >= wanted) return;
  std::fprintf(stderr, "%s: --samples %d is more than this GL driver allows (GL_MAX_SAMPLES %d): using %d\n", who,
               wanted, max_msaa_samples(), used);
  said = true;
}

LineTypeSet gl_comparable_line_types() { return LineTypeSet{}.add(LineType::contour).add(LineType::border); }

std::vector<Polyline> exact_visible_lines(const Mesh& mesh, const Topology& topology, const RayScene& scene,
                                          const Camera& camera, LineTypeSet types, ContourMode contours) {
  LineSettings settings;
  settings.extract.types = types;
  settings.extract.contours = contours;
  // The GPU quads stand on exact fold edges: compare against exactly those.
  settings.extract.bridge_contour_cusps = false;
  LineDrawing drawing = draw_lines(mesh, topology, scene, camera, settings);
  std::vector<Polyline> visible;
  for (Polyline& p : drawing.chains)
    if (p.visible()) visible.push_back(std::move(p));
  return visible;
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct CompareArgs {
  RenderSettings settings;  // meshes, size, camera, import, shading parameters
  std::vector<std::string> meshes;
  std::string size = "800x600";
  std::string lines = "contour,border";
  std::string contours = "mesh";
  std::vector<std::string> styles{"toon", "gooch", "hatch", "pixel"};
  double pct_extend = GlOptions{}.pct_extend;
  double edge_width = GlOptions{}.edge_width_px;
  bool no_border_quads = false;
  int tolerance = 1;
  std::string format = "text";
  std::string json_path, diff_path, gl_path, shading_diff_prefix;
};

struct StyleResult {
  std::string style;
  ShadingDifference difference;
  double gl_seconds = 0, cpu_seconds = 0;
};

struct CompareResult {
  int width = 0, height = 0;
  std::size_t triangles = 0;
  std::string gl_renderer;
  std::size_t chains = 0;
  LineMatch match;
  GapStats gaps;
  GapStats gaps_at_line;
  DepthClipLoss depth;
  std::vector<StyleResult> shading;
  double exact_seconds = 0, gl_lines_seconds = 0;
};

nlohmann::json to_json(const CompareArgs& a, const CompareResult& r) {
  nlohmann::json j;
  j["meshes"] = a.meshes;
  j["width"] = r.width;
  j["height"] = r.height;
  j["triangles"] = r.triangles;
  j["gl_renderer"] = r.gl_renderer;
  j["options"] = {{"pct_extend", a.pct_extend}, {"edge_width_px", a.edge_width}, {"border_quads", !a.no_border_quads},
                  {"lines", a.lines}, {"contours", a.contours}, {"tolerance_px", a.tolerance}};
  j["lines"] = {{"chains", r.chains},
                {"exact_pixels", r.match.exact_pixels},
                {"gl_pixels", r.match.gl_pixels},
                {"recall", r.match.recall},
                {"precision", r.match.precision},
                {"chain_length_px", r.gaps.chain_length_px},
                {"gaps", r.gaps.gaps},
                {"gap_length_px", r.gaps.gap_length_px},
                {"gaps_at_line", r.gaps_at_line.gaps},
                {"gap_at_line_length_px", r.gaps_at_line.gap_length_px},
                {"depth_clip_lost_px", r.depth.lost_px},
                {"depth_clip_lost_fraction", r.depth.lost_fraction},
                {"covered_standard_px", r.depth.covered_standard_px},
                {"covered_at_edge_px", r.depth.covered_at_edge_px}};
  nlohmann::json shading = nlohmann::json::object();
  for (const StyleResult& s : r.shading)
    shading[s.style] = {{"mean_levels", s.difference.mean_levels},
                        {"max_levels", s.difference.max_levels},
                        {"over_16_fraction", s.difference.over_16_fraction},
                        {"gl_seconds", s.gl_seconds},
                        {"cpu_seconds", s.cpu_seconds}};
  j["shading"] = shading;
  j["seconds"] = {{"exact_lines", r.exact_seconds}, {"gl_lines", r.gl_lines_seconds}};
  return j;
}

std::string to_text(const CompareArgs& a, const CompareResult& r) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "linework compare: %s, %dx%d, %zu triangles, GL %s\n",
                a.meshes.empty() ? "" : a.meshes[0].c_str(), r.width, r.height, r.triangles, r.gl_renderer.c_str());
  out << line;
  std::snprintf(line, sizeof line, "GL outlines: PctExtend %.3g, EdgeWidth %.3g px, border quads %s\n", a.pct_extend,
                a.edge_width, a.no_border_quads ? "off" : "on");
  out << line;
  std::snprintf(line, sizeof line, "exact lines: %s (%s contours), %zu visible chains, %.1f px long\n", a.lines.c_str(),
                a.contours.c_str(), r.chains, r.gaps.chain_length_px);
  out << line;
  std::snprintf(line, sizeof line, "  recall        %.4f  (%zu of %zu exact pixels have a GL pixel within %d px)\n",
                r.match.recall, r.match.exact_covered, r.match.exact_pixels, a.tolerance);
  out << line;
  std::snprintf(line, sizeof line, "  precision     %.4f  (%zu of %zu GL pixels lie within %d px of an exact line)\n",
                r.match.precision, r.match.gl_near_exact, r.match.gl_pixels, a.tolerance);
  out << line;
  std::snprintf(line, sizeof line, "  gaps          %d along the chains, %.1f px (probing the GL band's middle)\n",
                r.gaps.gaps, r.gaps.gap_length_px);
  out << line;
  std::snprintf(line, sizeof line, "  missing       %d runs, %.1f px with no GL pixel within %d px of the line\n",
                r.gaps_at_line.gaps, r.gaps_at_line.gap_length_px, a.tolerance);
  out << line;
  std::snprintf(line, sizeof line, "  depth clip    %.1f px lost (%.2f%% of the visible length)\n", r.depth.lost_px,
                100.0 * r.depth.lost_fraction);
  out << line;
  if (!r.shading.empty()) out << "shading, mean |GL - CPU| per channel in 8-bit sRGB levels:\n";
  for (const StyleResult& s : r.shading) {
    std::snprintf(line, sizeof line, "  %-8s %6.3f  (max %3.0f, %.2f%% of pixels over 16; GL %.2f s, CPU %.2f s)\n",
                  s.style.c_str(), s.difference.mean_levels, s.difference.max_levels,
                  100.0 * s.difference.over_16_fraction, s.gl_seconds, s.cpu_seconds);
    out << line;
  }
  std::snprintf(line, sizeof line, "time: exact lines %.2f s, GL line masks %.2f s\n", r.exact_seconds,
                r.gl_lines_seconds);
  out << line;
  return out.str();
}

void run_compare(CompareArgs& a) {
  RenderSettings& s = a.settings;
  for (const auto& m : a.meshes) s.meshes.emplace_back(m);
  const ImageSize size = parse_size("--size", a.size);
  s.width = size.width;
  s.height = size.height;
  if (a.format != "text" && a.format != "json") throw InputError("--format " + a.format + ": expected text or json");
  for (const std::string* path : {&a.diff_path, &a.gl_path})
    if (!path->empty()) check_outputs({*path});
  std::vector<ShadeStyle> styles;
  for (const std::string& name : a.styles)
    if (name != "none") styles.push_back(parse_shade_style(name.c_str(), true));
  const LineTypeSet types = parse_line_types(a.lines);
  const ContourMode contours = a.contours == "smooth" ? ContourMode::smooth : ContourMode::mesh;
  if (a.contours != "mesh" && a.contours != "smooth") throw InputError("--contours " + a.contours + ": expected mesh or smooth");

  const Mesh mesh = load_meshes(s);
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);
  s.camera.view_given = true;  // its own views only: the technique is compared on named views
  const Camera camera = make_camera(s.camera, mesh, s.width, s.height);

  CompareResult r;
  r.width = camera.width;
  r.height = camera.height;
  r.triangles = mesh.triangle_count();

  auto t = Clock::now();
  const std::vector<Polyline> exact = exact_visible_lines(mesh, topology, scene, camera, types, contours);
  r.exact_seconds = seconds_since(t);
  r.chains = exact.size();

  GlOptions gl_options;
  gl_options.shade = s.shade;
  gl_options.pct_extend = a.pct_extend;
  gl_options.edge_width_px = a.edge_width;
  gl_options.border_quads = !a.no_border_quads;
  r.gl_renderer = shared_headless_context().description();
  const OffscreenGl gl(mesh, topology, s.shade);
  // The CPU shading takes all the samples, the GL one at most GL_MAX_SAMPLES.
  say_if_samples_capped("linework compare", s.shade.samples);
  t = Clock::now();
  const LineMask standard = gl.render_lines(camera, gl_options, EdgeDepthTest::standard);
  const LineMask at_edge = gl.render_lines(camera, gl_options, EdgeDepthTest::at_edge);
  r.gl_lines_seconds = seconds_since(t);

  const LineMask exact_mask = rasterize_polylines(exact, camera.width, camera.height);
  r.match = match_lines(exact_mask, standard, a.tolerance);
  GapOptions band;
  band.band_width_px = a.edge_width;
  band.tolerance_px = a.tolerance;
  r.gaps = find_gaps(exact, standard, band);
  GapOptions at_line = band;
  at_line.probe = GapProbe::at_line;
  r.gaps_at_line = find_gaps(exact, standard, at_line);
  r.depth = depth_clip_loss(exact, standard, at_edge, at_line);

  if (!a.diff_path.empty())
    write_image(line_difference_image(exact_mask, standard, a.tolerance, &at_edge), a.diff_path);
  if (!a.gl_path.empty()) {
    GlOptions shaded = gl_options;
    if (!styles.empty()) shaded.shade.style = styles.front();
    write_image(gl.render(camera, shaded), a.gl_path);
  }

  for (const ShadeStyle style : styles) {
    StyleResult sr;
    sr.style = shade_style_name(style);
    GlOptions o = gl_options;
    o.shade.style = style;
    o.outlines = false;  // shading against shading: the lines are measured above
    t = Clock::now();
    const Image gl_image = gl.render(camera, o);
    sr.gl_seconds = seconds_since(t);
    t = Clock::now();
    const Image cpu_image = shade_image(mesh, scene, camera, o.shade);
    sr.cpu_seconds = seconds_since(t);
    sr.difference = shading_difference(gl_image, cpu_image);
    if (!a.shading_diff_prefix.empty())
      write_image(shading_difference_image(gl_image, cpu_image), a.shading_diff_prefix + sr.style + ".png");
    r.shading.push_back(sr);
  }

  const nlohmann::json j = to_json(a, r);
  if (!a.json_path.empty()) write_text_atomically(a.json_path, j.dump(2) + "\n");
  const std::string text = a.format == "json" ? j.dump(2) + "\n" : to_text(a, r);
  std::fputs(text.c_str(), stdout);
}

}  // namespace

void add_orbit_camera_options(CLI::App* cmd, RenderSettings& s, const std::string& description) {
  auto* camera = cmd->add_option_group("Camera", description);
  camera->add_option("--view", s.camera.view, "Named view: front, back, left, right, top, bottom, iso")
      ->check(one_of({"front", "back", "left", "right", "top", "bottom", "iso"}));
  camera->add_option("--azimuth", s.camera.azimuth_degrees, "Orbit angle about +Y in degrees")
      ->check(finite_range(-1e6, 1e6));
  camera->add_option("--elevation", s.camera.elevation_degrees, "Orbit elevation in degrees")->check(finite_range(-90.0, 90.0));
  camera->add_option("--fov", s.camera.fov_y_degrees, "Vertical field of view in degrees (default 30)")
      ->check(finite_range(0.1, 179.0));
  cmd->add_option("--scale", s.import.scale, "Scale the mesh uniformly")->check(finite_range(1e-9, 1e9));
}

void add_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CompareArgs& a = *args;
  RenderSettings& s = a.settings;
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Render one camera with the exact lines and with the report's GL geometry-shader outlines, and measure the "
      "difference: line recall and precision, gaps, depth-clipping losses, shading per style");
  cmd->add_option("mesh", a.meshes, "Mesh file(s): " + supported_mesh_formats())->required();
  cmd->add_option("--size", a.size, "Image size WIDTHxHEIGHT in pixels (default 800x600)");
  cmd->add_option("--lines", a.lines, "Exact line types to compare against (default contour,border: what GL draws)");
  cmd->add_option("--contours", a.contours, "Exact contours: mesh (the same edges GL tests) or smooth");
  cmd->add_option("--styles", a.styles, "Shading styles to compare (default toon gooch hatch pixel; none = skip)")
      ->delimiter(',');
  cmd->add_option("--pct-extend", a.pct_extend, "GL: PctExtend, fraction of each edge added at both ends (default 0.1)")
      ->check(finite_range(0.0, 10.0));
  cmd->add_option("--edge-width", a.edge_width, "GL: EdgeWidth in pixels (default 2)")->check(finite_range(0.1, 100.0));
  cmd->add_flag("--no-border-quads", a.no_border_quads, "GL: no quads on border edges");
  cmd->add_option("--tolerance", a.tolerance, "Pixels within which a line counts as matched (default 1)")
      ->check(finite_range(0, 10));
  cmd->add_option("--samples", s.shade.samples, "Samples per pixel for the shading (default 4)")->check(finite_range(1, 64));
  cmd->add_option("--format", a.format, "Report on stdout as text or json (default text)");
  cmd->add_option("--json", a.json_path, "Also write the report as JSON to this file");
  cmd->add_option("--diff", a.diff_path,
                  "Write the line difference image: black matched, red missed by GL, orange lost to depth "
                  "clipping, blue GL pixels away from any exact line");
  cmd->add_option("--gl-image", a.gl_path, "Write the GL image (first style, with outlines)");
  cmd->add_option("--shading-diff", a.shading_diff_prefix, "Write PREFIX<style>.png shading difference images");
  add_orbit_camera_options(cmd, s, "Default: the iso view, auto-framed with a 5% margin");
  cmd->callback([args]() { run_compare(*args); });
}

}  // namespace lw

#endif  // LINEWORK_HAVE_GL
