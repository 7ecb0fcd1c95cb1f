// `linework render MESH... -o OUT`: the drawing, with defaults that do the right thing.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "apps/commands.h"
#include "apps/huge_pages.h"
#include "apps/numbers.h"
#include "apps/parse.h"
#include "apps/pipeline.h"
#include "apps/progress.h"
#include "apps/scene.h"
#include "apps/system_stats.h"
#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "geometry/file_policy.h"
#include "geometry/import.h"
#include "lines/line_types.h"
#include "shading/palette.h"

namespace lw {

namespace {

struct RenderCommandArgs {
  RenderSettings settings;
  std::vector<std::string> meshes, outputs;
  std::string size, up, eye, target, style = "toon", projection_view, hatch = "auto";
  std::optional<int> width, height;
  std::optional<double> ortho;
  std::string lines = "default", contours = "auto", pens = "auto";
  std::vector<std::string> line_sets;  // --line-set, each one set
  bool hidden = false, exact_visibility = false, no_hidden_dash = false;
  std::optional<int> qi_max;
  std::string texture, backend = "cpu", bvh_quality, line_blend;
  bool timings = false, line_stats = false;
  std::string timings_json;  // --timings-json FILE
  std::optional<int> threads;  // --threads: cores the whole run may use
  std::optional<std::string> view, format;
  std::optional<double> fov;
  std::string light, palette, gooch_cool, gooch_warm, plotter_dashes = "paths";
};

void check_timings_json_path(const std::filesystem::path& path) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(folder))
    throw InputError(path.string() + ": --timings-json: cannot write: folder " + folder.string() + " does not exist");
}

// The --timings figures for scripts (linework bench reads them): stages in run order, seconds.
nlohmann::json timings_json(const RenderReport& report, const RenderSettings& settings) {
  nlohmann::json stages = nlohmann::json::array();
  double total = 0;
  for (std::size_t i = 0; i < report.stage_seconds.size(); ++i) {
    const auto& [name, seconds] = report.stage_seconds[i];
    const double cpu = i < report.stage_cpu_seconds.size() ? report.stage_cpu_seconds[i].second : 0.0;
    stages.push_back({{"name", name}, {"seconds", seconds}, {"cpu_seconds", cpu}});
    total += seconds;
  }
  nlohmann::json out = {
      {"stages", stages},
      {"total_seconds", total},
      {"triangles", report.triangles},
      {"vertices", report.vertices},
      {"feature_edges", report.feature_edges},
      {"chains", report.chains},
      {"samples_per_pixel", settings.shade.samples},
      {"rays",
       {{"visibility", report.visibility.rays},
        {"primary", report.shading.primary_rays},
        {"reused_hits", report.shading.reused_hits},
        {"samples", report.shading.samples}}},
      {"peak_memory_mb", peak_memory_mb()},
      {"huge_pages", heap_uses_huge_pages()},
      {"heap_keeps_freed_memory", heap_keeps_freed_memory()},
  };
  if (const std::optional<IntersectionStats>& x = report.intersections)
    out["intersections"] = {{"faces", x->faces},
                            {"crossing_pairs", x->crossing_pairs},
                            {"work", x->work},
                            {"work_budget", x->work_budget},
                            {"budget_exhausted", x->budget_exhausted}};
  if (const std::optional<ViewMeshStats>& v = report.view_mesh)
    out["view_mesh"] = {{"crossed_faces", v->crossed_faces},
                        {"split_edges", v->split_edges},
                        {"faces", v->faces},
                        {"inconsistent_faces", v->inconsistent_faces}};
  return out;
}

// --gooch-cool / --gooch-warm: one number (the paper's b or y: blue (0,0,b), yellow (y,y,0)),
// three numbers r,g,b (linear, added as the paper adds its tones), or #rrggbb (sRGB).
glm::vec3 parse_gooch_tone(const std::string& option, const std::string& text, bool cool) {
  if (!text.empty() && text[0] == '#') return glm::vec3(parse_scene_color(text, "--" + option));
  if (text.find(',') != std::string::npos) {
    const glm::dvec3 v = parse_vec3("--" + option, text);
    if (glm::any(glm::lessThan(v, glm::dvec3(0.0))) || glm::any(glm::greaterThan(v, glm::dvec3(1.0))))
      throw InputError("--" + option + " " + text + ": each channel must be in 0..1");
    return glm::vec3(v);
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !(v >= 0 && v <= 1))
    throw InputError("--" + option + " " + text + ": expected a number in 0..1, r,g,b or #rrggbb");
  return cool ? glm::vec3(0.0f, 0.0f, float(v)) : glm::vec3(float(v), float(v), 0.0f);
}

UpAxis parse_up_axis(const std::string& text) {
  if (text == "y" || text == "Y") return UpAxis::y;
  if (text == "z" || text == "Z") return UpAxis::z;
  throw InputError("--up-axis " + text + ": expected y or z");
}

void apply(RenderCommandArgs& a) {
  RenderSettings& s = a.settings;
  for (const auto& m : a.meshes) s.meshes.emplace_back(m);
  for (const auto& o : a.outputs) s.outputs.emplace_back(o);
  if (s.outputs.empty() && !s.meshes.empty()) {
    if (is_stdin_path(s.meshes.at(0)))
      throw InputError("the mesh comes from standard input: name the output (-o FILE, or -o - for standard output)");
    s.outputs.push_back(std::filesystem::path(s.meshes.at(0)).stem().string() + ".png");
  }
  if (a.format) {
    if (std::none_of(s.outputs.begin(), s.outputs.end(), is_stdout_path))
      throw InputError("--format " + *a.format + ": only for -o - (files take their format from the extension)");
    s.output.stdout_format = *a.format;
  }
  s.size_given = !a.size.empty() || a.width || a.height;
  if (!a.size.empty()) {
    const ImageSize size = parse_size("--size", a.size);
    s.width = size.width;
    s.height = size.height;
  }
  // --width alone keeps the default aspect ratio; both override --size.
  if (a.width && !a.height) s.height = std::max(1, int(std::lround(double(*a.width) * s.height / s.width)));
  if (a.height && !a.width) s.width = std::max(1, int(std::lround(double(*a.height) * s.width / s.height)));
  if (a.width) s.width = *a.width;
  if (a.height) s.height = *a.height;
  // --up is the file's up axis (y or z) or, as three numbers, the camera's up vector.
  if (!a.up.empty()) {
    if (a.up.find(',') == std::string::npos) {
      s.import.up = parse_up_axis(a.up);
    } else {
      s.camera.up = parse_vec3("--up", a.up);
      s.camera.up_given = true;
    }
    if (s.camera.up == glm::dvec3(0.0)) throw InputError("--up " + a.up + ": the up vector is zero");
  }
  if (!a.eye.empty()) s.camera.eye = parse_vec3("--eye", a.eye);
  if (!a.target.empty()) s.camera.target = parse_vec3("--target", a.target);
  if (s.camera.target && !s.camera.eye) throw InputError("--target needs --eye (or use --view / --azimuth)");
  if (a.ortho) {
    s.camera.projection = Projection::orthographic;
    s.camera.ortho_height = *a.ortho;
  }
  if (a.view) {
    s.camera.view = *a.view;
    s.camera.view_given = true;
  }
  if (a.fov) {
    s.camera.fov_y_degrees = *a.fov;
    s.camera.fov_given = true;
  }
  if (s.camera.focal_length_mm && (a.fov || a.ortho))
    throw InputError("--focal-length sets the field of view: not with --fov or --ortho");
  s.shading = a.style != "none";
  if (s.shading) s.shade.style = parse_shade_style(a.style.c_str(), true);
  s.shade.hatch.space = parse_hatch_space(a.hatch);
  if (a.lines == "none") {
    s.lines.enabled = false;
  } else if (a.lines != "default") {
    s.lines.extract.types = parse_line_types(a.lines);
  }
  if (a.contours == "smooth")
    s.lines.extract.contours = ContourMode::smooth;
  else if (a.contours == "mesh")
    s.lines.extract.contours = ContourMode::mesh;
  else if (a.contours == "auto")
    s.lines.extract.contours = ContourMode::automatic;
  else
    throw InputError("--contours " + a.contours + ": expected auto, mesh or smooth");
  // Hidden lines: --hidden draws every level; --qi-max N draws those behind at most N surfaces.
  if (a.hidden) s.lines.visibility.max_qi = 1000;
  if (a.qi_max) s.lines.visibility.max_qi = *a.qi_max;
  if (a.exact_visibility) s.lines.visibility.cleanup = false;
  for (const std::string& text : a.line_sets) s.lines.sets.push_back(parse_line_set(text));
  apply_line_sets(s.lines);
  s.output.plotter_options.pens = parse_pen_layers(a.pens);
  s.output.plotter_options.dashes_as_paths = a.plotter_dashes != "pattern";
  if (!a.texture.empty()) s.texture = a.texture;
  if (!a.light.empty()) {
    s.shade.light_dir = glm::vec3(parse_vec3("--light", a.light));
    if (!(glm::length(s.shade.light_dir) > 0.0f)) throw InputError("--light " + a.light + ": the direction is zero");
  }
  if (!a.palette.empty()) apply_palette(a.palette, s.shade.pixelate);
  if (!a.gooch_cool.empty()) s.shade.gooch.cool = parse_gooch_tone("gooch-cool", a.gooch_cool, true);
  if (!a.gooch_warm.empty()) s.shade.gooch.warm = parse_gooch_tone("gooch-warm", a.gooch_warm, false);
  s.backend = a.backend == "gl" ? Backend::gl : Backend::cpu;
  if (a.bvh_quality == "low") s.bvh_quality = BvhQuality::low;
  if (a.bvh_quality == "medium") s.bvh_quality = BvhQuality::medium;
  if (a.bvh_quality == "high") s.bvh_quality = BvhQuality::high;
  if (a.line_blend == "linear") s.output.line_blend = LineBlend::linear;
  if (!s.shading && !s.lines.enabled) throw InputError("--style none with --lines none draws nothing");
}

}  // namespace

namespace {

// The options of `linework render`, bound to `args`. Also parses each job of a scene file
// (parse_render_arguments), so a scene file knows every option the command line does.
CLI::App* add_render_options(CLI::App& app, const std::shared_ptr<RenderCommandArgs>& args) {
  RenderSettings& s = args->settings;
  CLI::App* cmd = app.add_subcommand("render", "Draw a mesh: exact lines over shading, to PNG, TIFF, EXR, JPEG, SVG or PDF.");
  cmd->add_option("mesh", args->meshes,
                  "Mesh file(s): " + supported_mesh_formats() +
                      "; several are drawn together (or use --scene); - reads one from standard input")
      ->check(CLI::Validator([](std::string& name) { return name == "-" ? std::string() : CLI::ExistingFile(name); },
                             "FILE or -"));
  cmd->add_option("--input-format", s.input_format,
                  "Format of the mesh - from standard input: obj, ply, stl, off, gltf or glb (default: told by its "
                  "first bytes; a glTF must embed its buffers)")
      ->check(one_of({"obj", "ply", "stl", "off", "gltf", "glb"}));
  cmd->add_option("-o,--output", args->outputs,
                  "Output file(s), format by extension (default: MESH-NAME.png); - writes to standard output "
                  "(SVG unless --format), after every file is in place; messages always go to stderr");
  cmd->add_option("--format", args->format, "Format of -o -: svg (default), png or pdf")
      ->check(one_of({"svg", "png", "pdf"}));
  auto* size = cmd->add_option("--size", args->size, "Image size WIDTHxHEIGHT in pixels (default 1600x1200)");
  cmd->add_option("--width", args->width, "Image width in pixels (height follows the aspect unless given)")
      ->check(finite_range(1, kMaxImageSide))
      ->excludes(size);
  cmd->add_option("--height", args->height, "Image height in pixels")->check(finite_range(1, kMaxImageSide))->excludes(size);
  cmd->add_option("--samples", s.shade.samples, "Samples per pixel for anti-aliasing (default 4)")
      ->check(finite_range(1, 256));
  cmd->add_option("--style", args->style,
                  "Shading: toon, gooch, hatch, pixel, flat, diffuse, or none for lines on white (default toon)");
  cmd->add_option("--hatch", args->hatch,
                  "Hatch strokes (--style hatch): auto (= curvature), curvature (along the principal "
                  "directions of smooth surfaces, triplanar on flat facets), triplanar (along world axes), uv "
                  "(the mesh's texture coordinates), screen (image space)");
  cmd->add_option("--texture", args->texture, "Image to use as every material's diffuse texture (uses the mesh's uvs)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--transparent", s.shade.transparent, "Transparent background (alpha) instead of white");
  cmd->add_flag("--shadows", s.shade.shadows, "Cast shadows from the key light");
  cmd->add_option("--levels", s.shade.toon.levels, "Toon: number of light bands (default 4)")->check(finite_range(2, 64));
  cmd->add_option("--light", args->light,
                  "Direction towards the key light x,y,z in CAMERA space (+x right, +y up, +z towards the "
                  "viewer), so it stays put as the view turns (default -0.5,0.6,0.62: upper left, in front)");
  cmd->add_option("--ambient", s.shade.ambient, "Ambient light level 0..1: the unlit side's share of the colour (default 0.2)")
      ->check(finite_range(0.0, 1.0));
  cmd->add_option("--pixel-size", s.shade.pixelate.block_px,
                  "Pixel art: block size in output pixels (default 8 for --style pixel; any other style is "
                  "pixelated too when given); lines are drawn on the block grid, one block wide")
      ->check(finite_range(1, 4096));
  cmd->add_option("--palette", args->palette,
                  "Pixel art: N, a palette of N colours chosen from the image (median cut; the lines' colours "
                  "kept in it), or FILE, a GIMP .gpl or hex list (one rrggbb a line) to draw in");
  cmd->add_option("--gooch-cool", args->gooch_cool,
                  "Gooch: the cool tone k_blue, as b (blue (0,0,b)), r,g,b (linear) or #rrggbb (default 0.55)");
  cmd->add_option("--gooch-warm", args->gooch_warm,
                  "Gooch: the warm tone k_yellow, as y (yellow (y,y,0)), r,g,b (linear) or #rrggbb (default 0.3)");
  cmd->add_option("--gooch-alpha", s.shade.gooch.alpha, "Gooch: share of the surface colour in the cool tone (default 0.25)")
      ->check(finite_range(0.0, 1.0));
  cmd->add_option("--gooch-beta", s.shade.gooch.beta, "Gooch: share of the surface colour in the warm tone (default 0.5)")
      ->check(finite_range(0.0, 1.0));

  auto* lines = cmd->add_option_group("Lines", "Exact feature lines, visibility by ray casting");
  lines->add_option("--lines", args->lines,
                    "Line types, comma separated: contour, border, crease (= ridge,valley), ridge, valley, "
                    "material, object, intersection, nonmanifold, suggestive (suggestive contours), "
                    "curvature-ridge, curvature-valley (lines of extremal curvature), apparent-ridge (apparent "
                    "ridges, of view-dependent curvature), all, or none (default: "
                    "contour,border,crease,intersection)");
  lines->add_option("--crease-angle", s.lines.extract.crease_degrees,
                    "Dihedral angle in degrees above which an edge is a crease (default 30)")
      ->check(finite_range(0.0, 180.0));
  lines->add_option("--suggestive-threshold", s.lines.extract.suggestive_threshold,
                    "Suggestive contours: keep those whose radial-curvature derivative over n.v exceeds this "
                    "over the squared median edge length (rtsc's threshold; default 0.01, 0 = all)")
      ->check(finite_range(0.0, 1e6));
  lines->add_option("--suggestive-min-length", s.lines.extract.suggestive_min_length_px,
                    "Suggestive contours: leave out runs shorter than this many pixels in the image, the "
                    "specks of noisy or finely tessellated meshes (default 10, 0 = keep all)")
      ->check(finite_range(0.0, 1e6));
  lines->add_option("--curvature-threshold", s.lines.extract.curvature_line_threshold,
                    "Curvature ridges and valleys: keep those whose curvature exceeds this over the median "
                    "edge length (rtsc's threshold; default 0.1, 0 = all)")
      ->check(finite_range(0.0, 1e6));
  lines->add_option("--apparent-threshold", s.lines.extract.apparent_ridge_threshold,
                    "Apparent ridges: keep those whose view-dependent curvature exceeds this over the median "
                    "edge length (default 0.3, 0 = all; rtsc's threshold is its square)")
      ->check(finite_range(0.0, 1e6));
  lines->add_option("--apparent-min-length", s.lines.extract.apparent_min_length_px,
                    "Apparent ridges: leave out runs shorter than this many pixels in the image (default 10, "
                    "0 = keep all)")
      ->check(finite_range(0.0, 1e6));
  lines->add_option("--contours", args->contours,
                    "auto (default): the smooth surface's contour (n.v = 0 of interpolated normals, on a "
                    "mesh refined along it) where the surface is smooth (normals given, or dihedral angles "
                    "below --crease-angle), exact mesh contours on faceted parts bounded by creases; "
                    "mesh: exact mesh-edge contours everywhere; smooth: smooth contours everywhere "
                    "(missing normals computed without creases)");
  lines->add_flag("--hidden", args->hidden, "Also draw hidden lines (grey, dashed)");
  lines->add_option("--qi-max", args->qi_max, "Draw lines hidden by at most N surfaces (0 = visible only)")
      ->check(finite_range(0, 1000));
  lines->add_option("--line-set", args->line_sets,
                    "A line set, as Freestyle's (repeatable; drawn in order, the first underneath): "
                    "'name=outline;types=contour,border;qi=0..0;objects=a,b;color=#000000;width=3;dash=4,2', "
                    "fields separated by ';' (quote it), all optional: name (its SVG layer, PDF group and plotter "
                    "pen), types (default: those --lines draws), visibility=visible|hidden|all or qi=MIN..MAX "
                    "(surfaces in front: 1..1 behind exactly one; MIN.. every level from MIN; default visible), "
                    "objects (OBJ o/g or glTF node names; default all), color, width (px), dash (on,off px or "
                    "none), taper (px), depth-width (farthest width factor); unset style fields take the "
                    "default style of the line's type and visibility. With sets, a line no set selects is not "
                    "drawn, one several select is drawn by each, and --hidden and --qi-max give way to the "
                    "sets' ranges");
  lines->add_flag("--exact-visibility", args->exact_visibility,
                  "Keep sub-pixel visibility flips along contours (no cleanup of specks and gaps)");
  lines->add_option("--join", s.lines.chain.join_distance_px,
                    "Tidy chains for drawing within this many pixels (default 2): strand ends lying along "
                    "another strand are cut back, strands lying wholly along others dropped, ends this close "
                    "(twice this when the gap runs straight on) joined, and one-edge gaps between contour cusps "
                    "bridged; 0 = exact chains of exact contour edges, joined only where pieces meet")
      ->check(finite_range(0.0, 100.0));
  lines->add_option("--line-scale", s.lines.style.scale, "Multiply every line width (default 1)")
      ->check(finite_range(0.01, 100.0));
  lines->add_option("--curves", s.lines.style.curve_tolerance_px,
                    "Draw lines as cubic Bezier curves fitted within this many pixels (0 = polylines)")
      ->check(finite_range(0.0, 100.0));
  lines->add_option("--min-length", s.lines.style.min_length_px,
                    "Drop specks: lines shorter than this many pixels and closed loops smaller than this across "
                    "(default 3, the width of a contour: shorter bits read as dots; 0 keeps every line)")
      ->check(finite_range(0.0, 10000.0));
  lines->add_option("--taper", s.lines.style.taper_px, "Taper open line ends over this many pixels")
      ->check(finite_range(0.0, 10000.0));
  lines->add_option("--depth-width", s.lines.style.far_factor,
                    "Width of the farthest lines relative to the nearest (e.g. 0.4; default 1 = off)")
      ->check(finite_range(0.01, 10.0));

  auto* camera = cmd->add_option_group(
      "Camera",
      "Default: the mesh file's camera (glTF: the first one, or --camera NAME) if it has one, else the iso view "
      "auto-framed with a 5% margin. Options given here override the file's camera: --view, --azimuth, "
      "--elevation, --eye/--target and --up X,Y,Z replace its position, --fov, --ortho and --focal-length its lens");
  camera->add_option("--camera", s.camera.file_camera,
                     "Use the mesh file's camera of this name (a glTF node's or camera's name; default: its first)");
  camera->add_option("--view", args->view, "Named view: front, back, left, right, top, bottom, iso")
      ->check(one_of({"front", "back", "left", "right", "top", "bottom", "iso"}));
  camera->add_option("--azimuth", s.camera.azimuth_degrees, "Orbit angle about +Y in degrees (0 = front, 90 = right)")
      ->check(finite_range(-1e6, 1e6));
  camera->add_option("--elevation", s.camera.elevation_degrees, "Orbit elevation in degrees (90 = top)")
      ->check(finite_range(-90.0, 90.0));
  camera->add_option("--fov", args->fov, "Vertical field of view in degrees (default 30)")
      ->check(finite_range(0.1, 179.0));
  camera->add_option("--focal-length", s.camera.focal_length_mm,
                     "Lens focal length in mm, as in Blender: the field of view follows with --sensor")
      ->check(finite_range(0.01, 1e6));
  camera->add_option("--sensor", s.camera.sensor_mm,
                     "Sensor width in mm for --focal-length (default 36); it spans the image's larger side, as "
                     "Blender's sensor fit auto")
      ->check(finite_range(0.01, 1e6));
  camera->add_option("--ortho", args->ortho,
                     "Orthographic projection; the value is the view height in mesh units (0 = fit)")
      ->check(finite_range(0.0, kMaxCoordinate));
  camera->add_option("--eye", args->eye, "Exact camera: eye position x,y,z in the mesh file's coordinates");
  camera->add_option("--target", args->target, "Exact camera: point looked at x,y,z (default: the mesh centre)");
  camera->add_option("--up", args->up,
                     "Either the file's up axis (y or z: OBJ is usually y-up, many PLY/STL z-up), or the "
                     "exact camera's up vector x,y,z (default 0,1,0)");
  camera->add_option("--frame-margin", s.camera.margin,
                     "Auto-framing margin per side, fraction of the image (default 0.05)")
      ->check(finite_range(0.0, 0.45));

  auto* import = cmd->add_option_group("Import");
  import->add_option("--scale", s.import.scale, "Scale the mesh uniformly (units)")->check(finite_range(1e-9, 1e9));
  import->add_option("--max-triangles", s.import.max_triangles, "Refuse meshes with more triangles (default 50000000)")
      ->check(finite_range(1, 18446744073709551615.0));

  auto* output = cmd->add_option_group("Output");
  output->add_option("--page", s.output.page,
                     "Print size: A0, A1, A2, A3, A4, A5, A6, letter, legal, tabloid or WxHmm / WxHin; sets the pixel size with --dpi");
  output->add_option("--orientation", s.output.orientation, "portrait or landscape (with --page)")
      ->check(one_of({"portrait", "landscape"}));
  output->add_option("--dpi", s.output.dpi, "Print resolution (default 300 with --page); written into PNG/TIFF. Line widths and hatch strokes are sized for 150 dpi and scale with it, so every dpi prints the same drawing")
      ->check(finite_range(1.0, 100000.0));
  output->add_option("--margin", s.output.margin_mm, "Page margin in mm (with --page)")->check(finite_range(0.0, 1000.0));
  output->add_option("--bits", s.output.bits, "Bits per channel for PNG/TIFF: 8 or 16")->check(CLI::IsMember({8, 16}));
  output->add_option("--max-pixels", s.max_pixels,
                     "Refuse images over this many pixels, width x height (default 600000000: A0 at 600 dpi "
                     "fits), or over 16 times it in width x height x samples. A guard for disk and time, not "
                     "memory: rasters and PDF are made in bands of rows, so memory stays a few bands")
      ->check(finite_range(1, 1e12));
  output->add_option("--band-rows", s.output.band_rows,
                     "Rows per band of the banded raster and PDF output (default 0: about 2 million pixels a "
                     "band; -1: the whole image at once)")
      ->check(finite_range(-1, kMaxImageSide));
  output->add_flag("--svg-shading", s.output.svg_shading, "Embed the shading under the SVG line art");
  output->add_option("--line-blend", args->line_blend,
                     "How anti-aliased line edges mix with the shading in PNG, TIFF, EXR and JPEG: srgb (default), "
                     "in display values as SVG and PDF viewers draw lines, so the raster carries the SVG's ink; or "
                     "linear, in linear light (lighter edges, about a sixth less ink)")
      ->check(one_of({"srgb", "linear"}));
  output->add_flag("--plotter", s.output.plotter,
                   "Plotter-ready SVG: chains merged, duplicates removed, simplified, ordered to cut pen-up travel");
  output->add_option("--pens", args->pens,
                     "Plotter pen layers: auto (default: set with --line-set or a scene's line sets, else one), "
                     "one, type, type-visibility, colour, or set (one per line set, named as the set)");
  output->add_option("--plotter-dashes", args->plotter_dashes,
                     "Dashed (hidden) lines in the plotter SVG: paths (default), one path per dash, merged and "
                     "ordered like any line; or pattern, one whole path per line with its stroke-dasharray, in "
                     "a layer of its own (far fewer pen-up moves for a plotter program that follows the pattern)")
      ->check(one_of({"paths", "pattern"}));
  output->add_option("--pen-width", s.output.pen_width_mm, "Plotter pen width in mm (default 0.3)")
      ->check(finite_range(0.01, 10.0));
  cmd->add_option("--bvh-quality", args->bvh_quality,
                  "Embree BVH build quality: low, medium or high (default: chosen for the job; the images are "
                  "the same, only the time changes)")
      ->check(one_of({"low", "medium", "high"}));
  cmd->add_option("--backend", args->backend,
                  "cpu: exact lines over CPU shading (default); gl: the report's OpenGL geometry-shader "
                  "outlines, headless (raster outputs only)")
      ->check(one_of({"cpu", "gl"}));
  cmd->add_flag("-q,--quiet", s.quiet, "No progress line on stderr");
  cmd->add_flag("--timings", args->timings, "Print the time of each stage on stderr at the end");
  cmd->add_option("--timings-json", args->timings_json,
                  "Also write the --timings figures as JSON to FILE (stages, counts, rays really cast, peak "
                  "memory), for scripts and `linework bench`");
  cmd->add_flag("--line-stats", args->line_stats,
                "Print chain figures per line type on stderr at the end: chains, closed chains, total, median "
                "and longest length in pixels, and the share of the length in chains longer than 50 px");
  cmd->add_option("--threads", args->threads, "Use at most N threads (default: every core); the output is the same")
      ->check(finite_range(1, 4096));
  return cmd;
}

}  // namespace

namespace {

RenderSettings parse_render_command_line(const std::vector<std::string>& arguments, bool mesh_required) {
  CLI::App app;
  auto args = std::make_shared<RenderCommandArgs>();
  add_render_options(app, args);
  std::vector<std::string> reversed{"render"};
  reversed.insert(reversed.end(), arguments.begin(), arguments.end());
  std::reverse(reversed.begin(), reversed.end());  // CLI11 takes them last first
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw InputError(e.what());
  }
  if (mesh_required && args->meshes.empty()) throw InputError("no mesh given");
  apply(*args);
  return args->settings;
}

}  // namespace

RenderSettings parse_render_arguments(const std::vector<std::string>& arguments) {
  return parse_render_command_line(arguments, true);
}

RenderSettings parse_render_options(const std::vector<std::string>& arguments) {
  return parse_render_command_line(arguments, false);
}

std::vector<RenderOptionInfo> render_options() {
  CLI::App app;
  const CLI::App* cmd = add_render_options(app, std::make_shared<RenderCommandArgs>());
  std::vector<RenderOptionInfo> options;
  for (const CLI::Option* option : command_options(*cmd)) {
    if (option->get_positional() || option->get_lnames().empty() || option->get_lnames()[0] == "help") continue;
    options.push_back({option->get_lnames()[0], option->get_expected_max() == 0, option->get_items_expected_max() > 1});
  }
  return options;
}

void add_render_command(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<RenderCommandArgs>();
  CLI::App* cmd = add_render_options(app, args);
  auto scene = std::make_shared<SceneCommandArgs>();
  add_scene_options(*cmd, *scene);
  // On the command line only: a scene file cannot widen where it may read and write.
  auto confine = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--confine", *confine,
                  "Read and write only inside this folder (may be repeated; --output-dir is added): meshes, "
                  "textures, material libraries, glTF buffers and outputs elsewhere are refused, after symlinks "
                  "and .. are resolved. For rendering scene files from others");

  cmd->callback([args, scene, cmd, confine, command_line]() {
    if (!confine->empty()) {
      std::vector<std::filesystem::path> folders(confine->begin(), confine->end());
      if (!scene->output_dir.empty()) {
        std::filesystem::create_directories(scene->output_dir);
        folders.emplace_back(scene->output_dir);
      }
      confine_to(folders);
    }
    // TBB (and Embree's BVH build, which runs on TBB) use at most this many threads while it lives.
    std::optional<tbb::global_control> threads;
    if (args->threads) threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(*args->threads));
    if (!scene->scene.empty()) {
      if (!args->timings_json.empty()) throw InputError("--timings-json: for one render, not with --scene");
      if (std::any_of(args->outputs.begin(), args->outputs.end(), [](const std::string& o) { return o == "-"; }))
        throw InputError("-o -: for one render, not with --scene (its jobs would share standard output)");
      run_scene_command(*cmd, *scene);
      return;
    }
    if (args->meshes.empty()) throw InputError("render: no mesh given (give MESH files, or --scene FILE)");
    apply(*args);
    args->settings.output.command_line = command_line;
    if (!args->timings_json.empty()) check_timings_json_path(args->timings_json);  // before the work
    Progress progress(!args->settings.quiet && stderr_is_terminal());
    const RenderReport report = render(args->settings, progress);
    for (const std::string& warning : report.warnings) std::fprintf(stderr, "linework: warning: %s\n", warning.c_str());
    if (args->timings) {
      double total = 0;
      for (std::size_t i = 0; i < report.stage_seconds.size(); ++i) {
        const auto& [name, seconds] = report.stage_seconds[i];
        const double cpu = i < report.stage_cpu_seconds.size() ? report.stage_cpu_seconds[i].second : 0.0;
        std::fprintf(stderr, "%-12s %8.3f s  (cpu %.3f s)\n", name.c_str(), seconds, cpu);
        total += seconds;
      }
      std::fprintf(stderr, "%-12s %8.3f s  (%zu triangles, %zu feature edges, %zu chains)\n", "total", total,
                   report.triangles, report.feature_edges, report.chains);
      const ShadeStats& shading = report.shading;
      std::fprintf(stderr, "%-12s %zu visibility, %zu primary (%zu more samples took a lent hit, of %zu samples)\n",
                   "rays", report.visibility.rays, shading.primary_rays, shading.reused_hits, shading.samples);
      if (const std::optional<IntersectionStats>& x = report.intersections)
        std::fprintf(stderr, "%-12s %zu crossing face pairs; search work %zu of %zu units (%.1f per face)%s\n",
                     "intersect", x->crossing_pairs, x->work, x->work_budget,
                     double(x->work) / double(std::max<std::size_t>(x->faces, 1)),
                     x->budget_exhausted ? ", budget exhausted: lines may be incomplete" : "");
      if (const std::optional<ViewMeshStats>& v = report.view_mesh)
        std::fprintf(stderr, "%-12s %zu faces crossed by the smooth contour, %zu edges split, %zu faces (%zu facing against n.v)\n",
                     "view mesh", v->crossed_faces, v->split_edges, v->faces, v->inconsistent_faces);
      std::fprintf(stderr, "%-12s %8.1f MB\n", "peak memory", peak_memory_mb());
      std::fprintf(stderr, "%-12s %s\n", "huge pages", heap_uses_huge_pages() ? "on (large run)" : "off");
    }
    if (!args->timings_json.empty())
      write_text_atomically(args->timings_json, timings_json(report, args->settings).dump(2) + "\n");
    if (args->line_stats) {
      std::fprintf(stderr, "%s", describe(report.chain_stats).c_str());
      const TidyReport& t = report.tidy;
      std::fprintf(stderr,
                   "visible length %.1f px (exact %.1f px); tidying: %zu ends trimmed (%.1f px), %zu chains "
                   "dropped (%.1f px), %zu joins (%.1f px), %.3f s\n",
                   report.visibility.visible_px, report.visibility.visible_px_exact, t.trimmed_ends, t.trimmed_px, t.dropped_chains,
                   t.dropped_px, t.joins, t.joined_px, t.seconds);
    }
    if (!report.plotter_summary.empty() && !args->settings.quiet) std::fprintf(stderr, "%s\n", report.plotter_summary.c_str());
  });
}

}  // namespace lw
