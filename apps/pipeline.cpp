#include "apps/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

#include <tbb/parallel_invoke.h>

#include "apps/progress.h"
#include "geometry/error.h"
#include "geometry/normals.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/bezier.h"
#include "lines/svg.h"
#include "shading/composite.h"
#include "shading/gbuffer.h"
#include "shading/image.h"
#include "shading/page.h"
#include "shading/pdf.h"
#ifdef LINEWORK_HAVE_GL
#include "shading/gl/render_gl.h"
#endif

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

// Memory grows with width x height (float RGBA buffers: about 35 bytes a pixel in all), time with
// the samples too; a typo such as --dpi 30000 must be refused, not start a 50 GB allocation.
void check_image_size(const Canvas& canvas, const RenderSettings& s) {
  const std::uint64_t pixels = std::uint64_t(canvas.width) * std::uint64_t(canvas.height);
  const std::string size = std::to_string(canvas.width) + "x" + std::to_string(canvas.height);
  char gigabytes[32];
  std::snprintf(gigabytes, sizeof gigabytes, "%.1f", double(pixels) * 35.0 / double(1u << 30));
  if (pixels > s.max_pixels)
    throw InputError("image size " + size + " is " + std::to_string(pixels) + " pixels, over --max-pixels " +
                     std::to_string(s.max_pixels) + " (it would need about " + gigabytes +
                     " GB): use a smaller --size, --dpi or --page, or raise --max-pixels");
  const std::uint64_t samples = pixels * std::uint64_t(std::max(1, s.shade.samples));
  if (s.shading && samples > 16 * s.max_pixels)
    throw InputError("image size " + size + " with --samples " + std::to_string(s.shade.samples) + " is " +
                     std::to_string(samples) + " samples, over 16 x --max-pixels " + std::to_string(s.max_pixels) +
                     ": use fewer --samples or a smaller image, or raise --max-pixels");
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

namespace {

// Moves a file's mesh into the scene and resolves its looks to ids of the combined mesh
// (append_mesh numbers a file's objects after those already there).
void place_mesh(Mesh& scene, Mesh part, bool first, const MeshPlacement& placement,
                std::vector<ObjectShade>& object_shades, std::vector<std::string>& matched_somewhere) {
  if (placement.world_from_file != glm::dmat4(1.0)) transform_mesh(part, placement.world_from_file);
  const auto offset = first ? std::uint32_t(0) : std::uint32_t(scene.object_names.size());
  for (const ObjectLook& look : placement.looks) {
    bool found = false;
    for (std::uint32_t id = 0; id < part.object_names.size(); ++id)
      if (look.object.empty() || part.object_names[id] == look.object) {
        object_shades.push_back(look.shade);
        object_shades.back().object_id = offset + id;
        found = true;
      }
    if (found && look.any_file) matched_somewhere.push_back(look.where + look.object);
    if (!found && !look.any_file) {
      std::string names;
      for (const std::string& name : part.object_names) names += (names.empty() ? "" : ", ") + name;
      throw InputError(look.where + ": " + part.source.filename().string() + " has no object named '" + look.object +
                       "' (it has: " + names + ")");
    }
  }
  if (first)
    scene = std::move(part);
  else
    append_mesh(scene, part);
}

}  // namespace

Mesh load_meshes(const RenderSettings& settings) {
  std::vector<ObjectShade> object_shades;
  return load_meshes(settings, object_shades);
}

Mesh load_meshes(const RenderSettings& settings, std::vector<ObjectShade>& object_shades) {
  if (settings.meshes.empty()) throw InputError("no mesh given");
  LW_CHECK(settings.placements.empty() || settings.placements.size() == settings.meshes.size());
  Mesh mesh;
  std::vector<std::string> matched;
  for (std::size_t i = 0; i < settings.meshes.size(); ++i)
    place_mesh(mesh, load_mesh(settings.meshes[i], settings.import), i == 0,
               settings.placements.empty() ? MeshPlacement{} : settings.placements[i], object_shades, matched);
  for (const MeshPlacement& placement : settings.placements)
    for (const ObjectLook& look : placement.looks)
      if (look.any_file && std::find(matched.begin(), matched.end(), look.where + look.object) == matched.end()) {
        std::string names;
        for (const std::string& name : mesh.object_names) names += (names.empty() ? "" : ", ") + name;
        throw InputError(look.where + ": no mesh has an object named '" + look.object + "' (there are: " + names + ")");
      }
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

namespace {

// view: the view mesh that mesh is, if it is one.
LineDrawing draw_lines_on(const Mesh& mesh, const Topology& topology, const RayScene& scene, const Camera& camera,
                          const LineSettings& settings, const ViewMesh* view = nullptr) {
  LineDrawing drawing;
  ExtractOptions all = settings.extract;
  all.types.bits |= occluder_types().bits;
  // Exact chains (--join 0) keep exact contours too.
  all.bridge_contour_cusps = settings.extract.bridge_contour_cusps && settings.chain.join_distance_px > 0;
  // Intersection lines come last in extract_feature_lines' order: searched here instead, they
  // keep that order and the search's figures are kept for --timings.
  const bool intersections = all.types.has(LineType::intersection);
  all.types.bits &= ~LineTypeSet{}.add(LineType::intersection).bits;
  std::vector<FeatureEdge> extracted = extract_feature_lines(mesh, topology, camera, all);
  if (intersections) {
    IntersectionStats stats;
    const std::vector<FeatureEdge> found = find_intersection_lines(mesh, topology, stats);
    extracted.insert(extracted.end(), found.begin(), found.end());
    drawing.intersections = stats;
  }
  std::vector<FeatureEdge> occluders;
  for (FeatureEdge& f : extracted) {
    if (occluder_types().has(f.type)) occluders.push_back(f);
    if (settings.extract.types.has(f.type)) drawing.features.push_back(f);
  }
  VisibilityOptions visibility = settings.visibility;
  std::vector<std::uint8_t> smooth;
  if (view) smooth = smooth_contour_flags(*view, drawing.features);
  visibility.smooth_features = smooth;
  drawing.visibility = resolve_visibility(mesh, topology, scene, camera, drawing.features, occluders, visibility);
  drawing.chains = chain_pieces(camera, drawing.features, drawing.visibility.pieces, settings.chain,
                                &drawing.tidy);
  return drawing;
}

}  // namespace

LineDrawing draw_lines(const Mesh& mesh, const Topology& topology, const RayScene& scene, const Camera& camera,
                       const LineSettings& settings, std::span<const glm::vec3> corner_normals) {
  if (settings.extract.contours == ContourMode::mesh) return draw_lines_on(mesh, topology, scene, camera, settings);
  // Forced smooth contours ignore creases where normals are computed: not the shared ones.
  std::vector<glm::vec3> own;
  if (corner_normals.empty() || (settings.extract.contours == ContourMode::smooth && !mesh.has_normals())) {
    own = contour_normals(mesh, topology, settings.extract);
    corner_normals = own;
  }
  LineSettings on_view = settings;
  std::optional<ViewMesh> view = refine_for_view(mesh, topology, camera, corner_normals);
  if (!view) {
    on_view.extract.corner_normals = corner_normals;
    return draw_lines_on(mesh, topology, scene, camera, on_view);
  }
  // The view mesh's own contour is the smooth contour: extraction and visibility run on it.
  const RayScene view_scene(view->mesh);
  on_view.extract.corner_normals = view->mesh.corner_normals;
  on_view.extract.faceted_faces = view->faceted_faces;
  LineDrawing drawing = draw_lines_on(view->mesh, view->topology, view_scene, camera, on_view, &*view);
  // Callers get features of the mesh they gave (the pieces and chains keep their indices).
  for (FeatureEdge& f : drawing.features) f = input_feature(*view, topology, f);
  drawing.view_mesh = view->stats;
  return drawing;
}

RenderReport render(const RenderSettings& settings, Progress& progress) {
  RenderReport report;
  StageTimer timer(report, progress);
  check_outputs(settings.outputs);  // before the long work, so a typo costs nothing
  const Canvas canvas = make_canvas(settings);
  check_image_size(canvas, settings);  // before any allocation

  bool need_shading = false, need_lines = settings.lines.enabled;
  for (const fs::path& out : settings.outputs) {
    const OutputKind kind = *output_kind(out);
    if (settings.shading && (kind != OutputKind::svg || settings.output.svg_shading)) need_shading = true;
  }

  timer.start("import");
  ShadeOptions shade = settings.shade;  // plus the scene's per-object looks
  const Mesh mesh = load_meshes(settings, shade.objects);
  report.triangles = mesh.triangle_count();
  report.vertices = mesh.vertex_count();

  // Topology and the BVH are independent: build them side by side.
  timer.start("topology+bvh");
  std::optional<Topology> topology;
  std::optional<RayScene> scene;
  tbb::parallel_invoke([&] { topology.emplace(build_topology(mesh)); }, [&] { scene.emplace(mesh); });

  const Camera camera = make_camera(settings.camera, mesh, canvas.width, canvas.height);
  // Normals once per mesh (its own, computed where missing): lines and shading share them.
  // --crease-angle splits them for both.
  std::vector<glm::vec3> normals;
  if (need_shading || (need_lines && settings.lines.extract.contours != ContourMode::mesh))
    normals = complete_corner_normals(mesh, *topology, settings.lines.extract.crease_degrees);

  std::vector<Stroke> strokes;
  if (need_lines && settings.backend == Backend::cpu) {
    timer.start("lines");
    const LineDrawing drawing = draw_lines(mesh, *topology, *scene, camera, settings.lines, normals);
    report.feature_edges = drawing.features.size();
    report.chains = drawing.chains.size();
    report.chain_stats = chain_statistics(drawing.chains);
    report.tidy = drawing.tidy;
    report.intersections = drawing.intersections;
    report.visible_px = drawing.visibility.stats.visible_px;
    report.visible_px_exact = drawing.visibility.stats.visible_px_exact;
    report.visibility_rays = drawing.visibility.stats.rays;
    StyleOptions style = settings.lines.style;
    // Default widths suit about 150 dpi; a print resolution keeps them the same on paper.
    if (canvas.dpi > 0) style.scale *= canvas.dpi / 150.0;
    strokes = stylize(drawing.chains, style);
    std::vector<std::vector<double>> widths = stroke_width_profiles(strokes, style);
    for (std::size_t i = 0; i < widths.size(); ++i) strokes[i].widths_px = std::move(widths[i]);
    if (settings.lines.curve_tolerance_px > 0) {
      BezierFitOptions fit;
      fit.tolerance = settings.lines.curve_tolerance_px;
      std::vector<std::vector<glm::dvec2>> curves = fit_stroke_curves(strokes, fit);
      for (std::size_t i = 0; i < curves.size(); ++i) strokes[i].curve = std::move(curves[i]);
    }
  }

  if (settings.backend == Backend::gl) {
    // The report's technique: geometry-shader quads on contour edges, over GL shading.
    timer.start("gl");
    for (const fs::path& out : settings.outputs)
      if (*output_kind(out) != OutputKind::raster)
        throw InputError(out.string() + ": --backend gl writes raster images only (.png, .tif, .exr, .jpg)");
#ifdef LINEWORK_HAVE_GL
    GlOptions gl;
    gl.shade = settings.shade;
    gl.outlines = need_lines;
    const Image image = render_gl(mesh, *topology, camera, gl);
    timer.start("write");
    ImageWriteOptions write;
    write.dpi = canvas.dpi;
    write.bits = settings.output.bits;
    write.alpha = settings.shade.transparent;
    for (const fs::path& out : settings.outputs) write_image(image, out, write);
    timer.stop();
    progress.finish();
    return report;
#else
    throw InputError("--backend gl: this linework was built without the OpenGL path (LINEWORK_GL=OFF)");
#endif
  }

  Image shading;
  if (need_shading) {
    timer.start("shade");
    shading = shade_image(mesh, *scene, camera, shade, normals);
    report.primary_rays = std::size_t(canvas.width) * std::size_t(canvas.height) * std::size_t(settings.shade.samples);
  }

  timer.start("write");
  // Raster outputs share one composited image; it takes the shading over (no 64 MB copy at
  // 2048x2048) unless a PDF or SVG still needs the shading alone.
  const bool shading_needed_alone = std::any_of(settings.outputs.begin(), settings.outputs.end(), [](const fs::path& out) {
    return *output_kind(out) != OutputKind::raster;
  });
  std::optional<Image> composited;
  for (const fs::path& out : settings.outputs) {
    switch (*output_kind(out)) {
      case OutputKind::raster: {
        if (!composited) {
          if (!need_shading) composited.emplace(canvas.width, canvas.height, glm::vec4(1.0f));
          else if (shading_needed_alone) composited.emplace(shading);
          else composited.emplace(std::move(shading));
          composite_strokes(*composited, strokes);
        }
        const Image& image = *composited;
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
          if (settings.output.svg_shading && need_shading) svg.underlay_png = encode_png(shading);
          write_svg(out, strokes, svg);
        }
        break;
      }
      case OutputKind::pdf: {
        PdfOptions pdf;
        pdf.layout = layout_for(canvas);
        pdf.embed_shading = need_shading;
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
