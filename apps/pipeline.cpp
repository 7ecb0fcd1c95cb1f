#include "apps/pipeline.h"

#include <chrono>
#include <cstdio>
#include <optional>

#include <tbb/parallel_invoke.h>

#include "apps/progress.h"
#include "geometry/error.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/bezier.h"
#include "lines/svg.h"
#include "shading/composite.h"
#include "shading/image.h"
#include "shading/page.h"
#include "shading/pdf.h"

namespace lw {
namespace fs = std::filesystem;

namespace {

class StageTimer {
 public:
  StageTimer(RenderReport& report, Progress& progress) : report_(report), progress_(progress) {}
  ~StageTimer() { stop(); }
  void start(const std::string& name) {
    stop();
    name_ = name;
    progress_.stage(name);
    start_ = std::chrono::steady_clock::now();
  }
  void stop() {
    if (name_.empty()) return;
    report_.stage_seconds.emplace_back(name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    name_.clear();
  }

 private:
  RenderReport& report_;
  Progress& progress_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
};

enum class OutputKind { raster, svg, pdf };

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::optional<OutputKind> output_kind(const fs::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".exr" || ext == ".jpg" || ext == ".jpeg")
    return OutputKind::raster;
  if (ext == ".svg") return OutputKind::svg;
  if (ext == ".pdf") return OutputKind::pdf;
  return std::nullopt;
}

// Contours, borders and non-manifold edges decide where visibility can change, so they are
// always extracted for the visibility pass, whether or not they are drawn.
LineTypeSet occluder_types() {
  return LineTypeSet{}.add(LineType::contour).add(LineType::border).add(LineType::nonmanifold);
}

// Image size and physical scale: a page fixes both; otherwise --size and --dpi.
struct Canvas {
  int width = 0, height = 0;
  double dpi = 0;          // written into raster metadata; 0 = unset
  double mm_per_px = 25.4 / 96.0;
  std::optional<PageLayout> page;
};

Canvas make_canvas(const RenderSettings& s) {
  Canvas canvas;
  if (!s.output.page.empty()) {
    const double dpi = s.output.dpi > 0 ? s.output.dpi : 300.0;
    const PageLayout layout = page_layout(parse_page(s.output.page, parse_orientation(s.output.orientation)), dpi,
                                          s.output.margin_mm);
    canvas.width = layout.width_px;
    canvas.height = layout.height_px;
    canvas.dpi = dpi;
    canvas.mm_per_px = layout.mm_per_px;
    canvas.page = layout;
    return canvas;
  }
  canvas.width = s.width;
  canvas.height = s.height;
  canvas.dpi = s.output.dpi;
  if (s.output.dpi > 0) canvas.mm_per_px = 25.4 / s.output.dpi;
  return canvas;
}

PageLayout layout_for(const Canvas& canvas) {
  if (canvas.page) return *canvas.page;
  PageLayout layout;
  layout.dpi = 25.4 / canvas.mm_per_px;
  layout.mm_per_px = canvas.mm_per_px;
  layout.width_px = canvas.width;
  layout.height_px = canvas.height;
  layout.page = {canvas.width * canvas.mm_per_px, canvas.height * canvas.mm_per_px};
  return layout;
}

}  // namespace

void check_outputs(const std::vector<fs::path>& outputs) {
  if (outputs.empty()) throw InputError("no output given (use -o FILE.png, .tif, .exr, .svg or .pdf)");
  for (const fs::path& out : outputs) {
    if (!output_kind(out))
      throw InputError(out.string() + ": unknown output format '" + lower_extension(out) +
                       "' (use .png, .tif, .exr, .jpg, .svg or .pdf)");
    const fs::path folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(folder))
      throw InputError(out.string() + ": cannot write: folder " + folder.string() + " does not exist");
  }
}

Camera make_camera(const CameraSettings& s, const Mesh& mesh, int width, int height) {
  Camera intrinsics;
  intrinsics.projection = s.projection;
  intrinsics.fov_y_degrees = s.fov_y_degrees;
  intrinsics.width = width;
  intrinsics.height = height;
  if (s.ortho_height > 0) intrinsics.ortho_height = s.ortho_height;
  const Bounds3 bounds = mesh_bounds(mesh);
  if (s.eye) {
    const glm::dvec3 target = s.target ? *s.target : bounds.center();
    Camera camera = look_at(*s.eye, target, s.up, intrinsics);
    if (s.projection == Projection::orthographic && s.ortho_height <= 0) {
      // Fit the height to the mesh as seen along this exact view.
      Camera fitted = frame_bounds(bounds, {0, 0}, intrinsics, s.margin);
      camera.ortho_height = fitted.ortho_height;
      const glm::dmat3 rotation(camera.world_from_camera);
      double lo = 1e300, hi = -1e300, lo_x = 1e300, hi_x = -1e300;
      for (const glm::vec3& p : mesh.positions) {
        const glm::dvec3 c = glm::transpose(rotation) * (glm::dvec3(p) - *s.eye);
        lo = std::min(lo, c.y), hi = std::max(hi, c.y), lo_x = std::min(lo_x, c.x), hi_x = std::max(hi_x, c.x);
      }
      camera.ortho_height = std::max(2.0 * std::max(std::abs(lo), std::abs(hi)),
                                     2.0 * std::max(std::abs(lo_x), std::abs(hi_x)) / camera.aspect()) /
                            std::max(1e-3, 1.0 - 2.0 * s.margin);
    }
    fit_clip_planes(camera, bounds);
    return camera;
  }
  ViewAngles angles = named_view(s.view);
  if (s.azimuth_degrees) angles.azimuth_degrees = *s.azimuth_degrees;
  if (s.elevation_degrees) angles.elevation_degrees = *s.elevation_degrees;
  Camera camera = frame_points(mesh.positions, angles, intrinsics, s.margin);
  if (s.ortho_height > 0) camera.ortho_height = s.ortho_height;
  return camera;
}

Mesh load_meshes(const RenderSettings& settings) {
  if (settings.meshes.empty()) throw InputError("no mesh given");
  Mesh mesh = load_mesh(settings.meshes[0], settings.import);
  for (std::size_t i = 1; i < settings.meshes.size(); ++i) append_mesh(mesh, load_mesh(settings.meshes[i], settings.import));
  if (!settings.texture.empty()) {
    if (!fs::is_regular_file(settings.texture))
      throw InputError(settings.texture.string() + ": --texture: no such file");
    for (Material& m : mesh.materials) m.diffuse_texture = settings.texture;
  }
  if (mesh.triangle_count() > settings.import.max_triangles)
    throw InputError("the meshes have " + std::to_string(mesh.triangle_count()) + " triangles together, over --max-triangles " +
                     std::to_string(settings.import.max_triangles));
  return mesh;
}

LineDrawing draw_lines(const Mesh& mesh, const Topology& topology, const RayScene& scene, const Camera& camera,
                       const LineSettings& settings) {
  LineDrawing drawing;
  ExtractOptions all = settings.extract;
  all.types.bits |= occluder_types().bits;
  std::vector<FeatureEdge> extracted = extract_feature_lines(mesh, topology, camera, all);
  std::vector<FeatureEdge> occluders;
  for (FeatureEdge& f : extracted) {
    if (occluder_types().has(f.type)) occluders.push_back(f);
    if (settings.extract.types.has(f.type)) drawing.features.push_back(f);
  }
  drawing.visibility = resolve_visibility(mesh, topology, scene, camera, drawing.features, occluders, settings.visibility);
  drawing.chains = chain_pieces(camera, drawing.features, drawing.visibility.pieces, settings.chain);
  return drawing;
}

RenderReport render(const RenderSettings& settings, Progress& progress) {
  RenderReport report;
  StageTimer timer(report, progress);
  check_outputs(settings.outputs);  // before the long work, so a typo costs nothing
  const Canvas canvas = make_canvas(settings);

  bool need_shading = false, need_lines = settings.lines.enabled;
  for (const fs::path& out : settings.outputs) {
    const OutputKind kind = *output_kind(out);
    if (settings.shading && (kind != OutputKind::svg || settings.output.svg_shading)) need_shading = true;
  }

  timer.start("import");
  const Mesh mesh = load_meshes(settings);
  report.triangles = mesh.triangle_count();
  report.vertices = mesh.vertex_count();

  // Topology and the BVH are independent: build them side by side.
  timer.start("topology+bvh");
  std::optional<Topology> topology;
  std::optional<RayScene> scene;
  tbb::parallel_invoke([&] { topology.emplace(build_topology(mesh)); }, [&] { scene.emplace(mesh); });

  const Camera camera = make_camera(settings.camera, mesh, canvas.width, canvas.height);

  std::vector<Stroke> strokes;
  std::vector<std::vector<double>> widths;
  std::vector<std::vector<glm::dvec2>> curves;
  if (need_lines) {
    timer.start("lines");
    const LineDrawing drawing = draw_lines(mesh, *topology, *scene, camera, settings.lines);
    report.feature_edges = drawing.features.size();
    report.chains = drawing.chains.size();
    report.visible_px = drawing.visibility.stats.visible_px;
    report.visible_px_exact = drawing.visibility.stats.visible_px_exact;
    report.visibility_rays = drawing.visibility.stats.rays;
    StyleOptions style = settings.lines.style;
    // Default widths suit about 150 dpi; a print resolution keeps them the same on paper.
    if (canvas.dpi > 0) style.scale *= canvas.dpi / 150.0;
    strokes = stylize(drawing.chains, style);
    widths = stroke_width_profiles(strokes, style);
    if (settings.lines.curve_tolerance_px > 0) {
      BezierFitOptions fit;
      fit.tolerance = settings.lines.curve_tolerance_px;
      curves = fit_stroke_curves(strokes, fit);
    }
  }

  Image shading;
  if (need_shading) {
    timer.start("shade");
    shading = shade_image(mesh, *scene, camera, settings.shade);
    report.primary_rays = std::size_t(canvas.width) * std::size_t(canvas.height) * std::size_t(settings.shade.samples);
  }

  timer.start("write");
  StrokeExtras extras;
  extras.widths_px = widths;
  extras.curves = curves;
  for (const fs::path& out : settings.outputs) {
    switch (*output_kind(out)) {
      case OutputKind::raster: {
        Image image = need_shading ? shading : Image(canvas.width, canvas.height, glm::vec4(1.0f));
        CompositeOptions composite;
        composite.extras = extras;
        composite_strokes(image, strokes, composite);
        ImageWriteOptions write;
        write.dpi = canvas.dpi;
        write.bits = settings.output.bits;
        write.alpha = settings.shade.transparent;
        write_image(image, out, write);
        break;
      }
      case OutputKind::svg: {
        SvgOptions svg;
        svg.width_px = canvas.width;
        svg.height_px = canvas.height;
        svg.mm_per_px = canvas.mm_per_px;
        if (settings.output.plotter) {
          PlotterOptions plot = settings.output.plotter_options;
          plot.mm_per_px = canvas.mm_per_px;
          PlotterReport plot_report;
          const PlotPlan plan = plan_plot(strokes, plot, &plot_report);
          report.plotter_summary = describe(plot_report);
          write_plotter_svg(out, plan, svg, settings.output.pen_width_mm);
        } else {
          svg.curve_tolerance_px = settings.lines.curve_tolerance_px;
          svg.widths_px = widths;
          if (settings.output.svg_shading && need_shading) svg.underlay_png = encode_png(shading);
          write_svg(out, strokes, svg);
        }
        break;
      }
      case OutputKind::pdf: {
        PdfOptions pdf;
        pdf.layout = layout_for(canvas);
        pdf.embed_shading = need_shading;
        pdf.extras = extras;
        write_pdf(out, need_shading ? shading : Image(), strokes, pdf);
        break;
      }
    }
  }
  timer.stop();
  progress.finish();
  return report;
}

}  // namespace lw
