// `linework render MESH... -o OUT`: the drawing, with defaults that do the right thing.
#include <cstdio>
#include <memory>

#include "apps/commands.h"
#include "apps/parse.h"
#include "apps/pipeline.h"
#include "apps/progress.h"
#include "geometry/error.h"

namespace lw {

namespace {

struct RenderCommandArgs {
  RenderSettings settings;
  std::vector<std::string> meshes, outputs;
  std::string size, up, eye, target, style = "toon", projection_view;
  std::optional<int> width, height;
  std::optional<double> ortho;
  bool timings = false;
};

UpAxis parse_up_axis(const std::string& text) {
  if (text == "y" || text == "Y") return UpAxis::y;
  if (text == "z" || text == "Z") return UpAxis::z;
  throw InputError("--up-axis " + text + ": expected y or z");
}

void apply(RenderCommandArgs& a) {
  RenderSettings& s = a.settings;
  for (const auto& m : a.meshes) s.meshes.emplace_back(m);
  for (const auto& o : a.outputs) s.outputs.emplace_back(o);
  if (s.outputs.empty()) s.outputs.push_back(std::filesystem::path(s.meshes.at(0)).stem().string() + ".png");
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
    if (a.up.find(',') == std::string::npos)
      s.import.up = parse_up_axis(a.up);
    else
      s.camera.up = parse_vec3("--up", a.up);
  }
  if (!a.eye.empty()) s.camera.eye = parse_vec3("--eye", a.eye);
  if (!a.target.empty()) s.camera.target = parse_vec3("--target", a.target);
  if (s.camera.target && !s.camera.eye) throw InputError("--target needs --eye (or use --view / --azimuth)");
  if (a.ortho) {
    s.camera.projection = Projection::orthographic;
    s.camera.ortho_height = *a.ortho;
  }
  s.shade.style = parse_shade_style(a.style.c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderCommandArgs>();
  RenderSettings& s = args->settings;
  CLI::App* cmd = app.add_subcommand("render", "Render a mesh to an image (PNG, TIFF, EXR, JPEG).");
  cmd->add_option("mesh", args->meshes, "Mesh file(s): " + supported_mesh_formats() + "; several are drawn together")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->outputs, "Output file(s), format by extension (default: MESH-NAME.png)");
  auto* size = cmd->add_option("--size", args->size, "Image size WIDTHxHEIGHT in pixels (default 1600x1200)");
  cmd->add_option("--width", args->width, "Image width in pixels (height follows the aspect unless given)")
      ->check(CLI::Range(1, 32768))
      ->excludes(size);
  cmd->add_option("--height", args->height, "Image height in pixels")->check(CLI::Range(1, 32768))->excludes(size);
  cmd->add_option("--samples", s.shade.samples, "Samples per pixel for anti-aliasing (default 4)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--style", args->style, "Shading: toon, gooch, hatch, pixel, flat or diffuse (default toon)");
  cmd->add_flag("--transparent", s.shade.transparent, "Transparent background (alpha) instead of white");
  cmd->add_flag("--shadows", s.shade.shadows, "Cast shadows from the key light");
  cmd->add_option("--levels", s.shade.toon.levels, "Toon: number of light bands (default 4)")->check(CLI::Range(2, 64));

  auto* camera = cmd->add_option_group("Camera", "Default: the iso view, auto-framed with a 5% margin");
  camera->add_option("--view", s.camera.view, "Named view: front, back, left, right, top, bottom, iso")
      ->check(CLI::IsMember({"front", "back", "left", "right", "top", "bottom", "iso"}));
  camera->add_option("--azimuth", s.camera.azimuth_degrees, "Orbit angle about +Y in degrees (0 = front, 90 = right)");
  camera->add_option("--elevation", s.camera.elevation_degrees, "Orbit elevation in degrees (90 = top)")
      ->check(CLI::Range(-90.0, 90.0));
  camera->add_option("--fov", s.camera.fov_y_degrees, "Vertical field of view in degrees (default 30)")
      ->check(CLI::Range(0.1, 179.0));
  camera->add_option("--ortho", args->ortho,
                     "Orthographic projection; the value is the view height in mesh units (0 = fit)")
      ->check(CLI::Range(0.0, 1e30));
  camera->add_option("--eye", args->eye, "Exact camera: eye position x,y,z in the mesh file's coordinates");
  camera->add_option("--target", args->target, "Exact camera: point looked at x,y,z (default: the mesh centre)");
  camera->add_option("--up", args->up,
                     "Either the file's up axis (y or z: OBJ is usually y-up, many PLY/STL z-up), or the "
                     "exact camera's up vector x,y,z (default 0,1,0)");
  camera->add_option("--margin", s.camera.margin, "Auto-framing margin per side, fraction of the image (default 0.05)")
      ->check(CLI::Range(0.0, 0.45));

  auto* import = cmd->add_option_group("Import");
  import->add_option("--scale", s.import.scale, "Scale the mesh uniformly (units)")->check(CLI::PositiveNumber);
  import->add_option("--max-triangles", s.import.max_triangles, "Refuse meshes with more triangles (default 50000000)");

  auto* output = cmd->add_option_group("Output");
  output->add_option("--dpi", s.dpi, "Resolution written into PNG/TIFF metadata")->check(CLI::Range(1.0, 100000.0));
  output->add_option("--bits", s.bits, "Bits per channel for PNG/TIFF: 8 or 16")->check(CLI::IsMember({8, 16}));
  cmd->add_flag("-q,--quiet", s.quiet, "No progress line on stderr");
  cmd->add_flag("--timings", args->timings, "Print the time of each stage on stderr at the end");

  cmd->callback([args]() {
    apply(*args);
    Progress progress(!args->settings.quiet && stderr_is_terminal());
    const RenderReport report = render(args->settings, progress);
    if (args->timings) {
      double total = 0;
      for (const auto& [name, seconds] : report.stage_seconds) {
        std::fprintf(stderr, "%-12s %8.3f s\n", name.c_str(), seconds);
        total += seconds;
      }
      std::fprintf(stderr, "%-12s %8.3f s  (%zu triangles)\n", "total", total, report.triangles);
    }
  });
}

}  // namespace lw
