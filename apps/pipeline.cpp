#include "apps/pipeline.h"

#include <algorithm>
#include <optional>

#include <tbb/parallel_invoke.h>

#include "apps/progress.h"
#include "geometry/atomic_file.h"
#include "geometry/file_policy.h"
#include "geometry/error.h"
#include "geometry/normals.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/bezier.h"
#include "lines/plotter_svg.h"
#include "lines/svg.h"
#include "shading/composite.h"
#include "shading/gbuffer.h"
#include "shading/image.h"
#include "shading/page.h"
#include "shading/pdf.h"
#ifdef LINEWORK_HAVE_GL
#include "geometry/math.h"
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

}  // namespace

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

namespace {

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

bool page_turns_to_drawing(const RenderSettings& s) {
  return !s.output.page.empty() && s.output.orientation.empty() &&
         s.output.page.find_first_of("xX") == std::string::npos;  // a custom size is WxH
}

bool drawing_is_wide(const CameraSettings& settings, const Mesh& mesh) {
  // Framed in a square image, the drawing's own aspect shows in its projected extents.
  const Camera camera = make_camera(settings, mesh, 1000, 1000);
  const Projector projector(camera);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const glm::vec3& p : mesh.positions) {
    const ImagePoint q = projector.project(glm::dvec3(p));
    if (!(q.depth > 0)) continue;
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  }
  return x1 - x0 > y1 - y0;
}

Canvas make_canvas(const RenderSettings& s, const Mesh& mesh) {
  if (!page_turns_to_drawing(s)) return make_canvas(s);
  RenderSettings turned = s;
  turned.output.orientation = drawing_is_wide(s.camera, mesh) ? "landscape" : "portrait";
  return make_canvas(turned);
}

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

void check_outputs(const std::vector<fs::path>& outputs) {
  if (outputs.empty()) throw InputError("no output given (use -o FILE.png, .tif, .exr, .svg or .pdf)");
  for (const fs::path& out : outputs) {
    if (!output_kind(out))
      throw InputError(out.string() + ": unknown output format '" + lower_extension(out) +
                       "' (use .png, .tif, .exr, .jpg, .svg or .pdf)");
    check_output_writable(out);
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
    // Fit the height to the mesh as seen along this exact view, about the target.
    if (s.projection == Projection::orthographic && s.ortho_height <= 0)
      camera.ortho_height = fit_about_pivot(mesh.positions, camera, target, s.margin).ortho_height;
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
    check_input_file(settings.texture, "--texture");
    for (Material& m : mesh.materials) m.diffuse_texture = settings.texture;
  }
  if (mesh.triangle_count() > settings.import.max_triangles)
    throw InputError("the meshes have " + std::to_string(mesh.triangle_count()) + " triangles together, over --max-triangles " +
                     std::to_string(settings.import.max_triangles));
  return mesh;
}

namespace {

// The drawing on mesh, or, with a view mesh, on the view surface it makes of mesh (scene then
// the layered rays for it); features come back in the surface's ids.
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
  std::vector<FeatureEdge> extracted = view ? extract_view_features(mesh, topology, *view, camera, all)
                                            : extract_feature_lines(mesh, topology, camera, all);
  if (intersections) {
    IntersectionSearch search = search_intersection_lines(mesh, topology, settings.intersections);
    extracted.insert(extracted.end(), search.lines.begin(), search.lines.end());
    if (search.stats.budget_exhausted) drawing.warnings.push_back(intersection_budget_warning(search.stats));
    drawing.intersections = search.stats;
  }
  std::vector<FeatureEdge> occluders;
  for (FeatureEdge& f : extracted) {
    if (occluder_types().has(f.type)) occluders.push_back(f);
    if (settings.extract.types.has(f.type)) drawing.features.push_back(f);
  }
  const ViewSurface surface = view ? view_surface(mesh, topology, *view) : ViewSurface(mesh, topology);
  VisibilityOptions visibility = settings.visibility;
  std::vector<std::uint8_t> smooth;
  if (view) smooth = smooth_contour_flags(surface, drawing.features);
  visibility.smooth_features = smooth;
  drawing.visibility = resolve_visibility(surface, scene, camera, drawing.features, occluders, visibility);
  if (const std::size_t squares = drawing.visibility.stats.squares_saturated_by_budget; squares > 0)
    drawing.warnings.push_back("visibility: the lines lie too densely to test crossings pairwise in " +
                               std::to_string(squares) + " image squares; there their visibility is decided by rays alone");
  drawing.chains = chain_pieces(camera, drawing.features, drawing.visibility.pieces, settings.chain,
                                &drawing.tidy);
  // Callers get features of the mesh they gave (the pieces and chains keep their indices).
  if (view)
    for (FeatureEdge& f : drawing.features) f = input_feature(surface, *view, f);
  return drawing;
}

}  // namespace

LineDrawing draw_lines(const Mesh& mesh, const Topology& topology, const RayScene& scene, const Camera& camera,
                       const LineSettings& settings, std::span<const glm::vec3> corner_normals) {
  if (settings.extract.contours == ContourMode::mesh) return draw_lines_on(mesh, topology, scene, camera, settings);
  const double crease = settings.extract.contours == ContourMode::smooth ? 180.0 : settings.extract.crease_degrees;
  LineSettings on_view = settings;
  std::optional<ViewMesh> view;
  std::vector<glm::vec3> own;
  if (corner_normals.empty() && !mesh.has_normals()) {
    // Nothing else needs this mesh's normals: compute them near its mesh contours only.
    ContourBand band;
    view = refine_for_view(mesh, topology, camera, contour_band_normals(mesh, topology, camera, crease, band));
    if (!view) own = compute_corner_normals(mesh, topology, crease);
  } else {
    // Forced smooth contours ignore creases where normals are computed: not the shared ones.
    if (corner_normals.empty() || (settings.extract.contours == ContourMode::smooth && !mesh.has_normals()))
      corner_normals = own = contour_normals(mesh, topology, settings.extract);
    view = refine_for_view(mesh, topology, camera, corner_normals);
  }
  if (!own.empty()) corner_normals = own;
  on_view.extract.corner_normals = corner_normals;
  if (!view) return draw_lines_on(mesh, topology, scene, camera, on_view);
  // The view mesh's own contour is the smooth contour: extraction and visibility run on it.
  const RayScene view_scene = view_rays(scene, *view);
  LineDrawing drawing = draw_lines_on(mesh, topology, view_scene, camera, on_view, &*view);
  drawing.view_mesh = view->stats;
  return drawing;
}

namespace {

// Which stages the outputs need: shading for every raster and PDF (and an SVG that embeds it)
// unless the style is none; lines unless --lines none.
struct StagesNeeded {
  bool shading = false, lines = false;
};

StagesNeeded stages_needed(const RenderSettings& settings) {
  StagesNeeded needed;
  needed.lines = settings.lines.enabled;
  for (const fs::path& out : settings.outputs)
    if (settings.shading && (*output_kind(out) != OutputKind::svg || settings.output.svg_shading)) needed.shading = true;
  return needed;
}

// --backend gl draws into an image only: refuse vector outputs before any work is done.
void check_gl_outputs(const RenderSettings& settings) {
  if (settings.backend != Backend::gl) return;
#ifndef LINEWORK_HAVE_GL
  throw InputError("--backend gl: this linework was built without the OpenGL path (LINEWORK_GL=OFF)");
#endif
  for (const fs::path& out : settings.outputs)
    if (*output_kind(out) != OutputKind::raster)
      throw InputError(out.string() + ": --backend gl writes raster images only (.png, .tif, .exr, .jpg)");
}

}  // namespace

// The exact lines, styled for this canvas: widths suit about 150 dpi by default, so a print
// resolution scales them to keep their size on paper.
// corner_normals: the mesh's, shared with shading (draw_lines).
std::vector<Stroke> draw_strokes(const Mesh& mesh, const Topology& topology, const RayScene& scene,
                                 const Camera& camera, const LineSettings& settings, const Canvas& canvas,
                                 std::span<const glm::vec3> corner_normals, RenderReport& report) {
  LineDrawing drawing = draw_lines(mesh, topology, scene, camera, settings, corner_normals);
  report.view_mesh = drawing.view_mesh;
  report.feature_edges = drawing.features.size();
  report.chains = drawing.chains.size();
  report.chain_stats = chain_statistics(drawing.chains);
  report.visibility = drawing.visibility.stats;
  report.tidy = drawing.tidy;
  report.intersections = drawing.intersections;
  report.warnings.insert(report.warnings.end(), drawing.warnings.begin(), drawing.warnings.end());
  StyleOptions style = settings.style;
  if (canvas.dpi > 0) style.scale *= canvas.dpi / 150.0;
  return stylize(drawing.chains, style);
}

namespace {

ImageWriteOptions image_write_options(const RenderSettings& settings, const Canvas& canvas) {
  ImageWriteOptions write;
  write.dpi = canvas.dpi;
  write.bits = settings.output.bits;
  write.alpha = settings.shade.transparent;
  return write;
}

#ifdef LINEWORK_HAVE_GL
// The report's technique: geometry-shader quads on contour edges, over GL shading (with the
// scene's per-object looks, as the CPU path).
void render_with_gl(const RenderSettings& settings, const Mesh& mesh, const Topology& topology, const Camera& camera,
                    const ShadeOptions& shade, const Canvas& canvas) {
  GlOptions gl;
  gl.shade = shade;
  gl.outlines = settings.lines.enabled;
  const Image image = render_gl(mesh, topology, camera, gl);
  OutputTransaction outputs;  // every output complete before any is renamed into place
  for (const fs::path& out : settings.outputs) write_image(image, out, image_write_options(settings, canvas));
  outputs.commit();
}
#endif

std::string vec3_text(const glm::dvec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "%.6g,%.6g,%.6g", v.x, v.y, v.z);
  return text;
}

// What a vector file says about how it was made: the command and the exact camera, so the
// drawing can be made again (the camera as --eye/--target/--up/--fov or --ortho options).
std::string drawing_description(const RenderSettings& settings, const Camera& camera) {
  const glm::dvec3 eye(camera.world_from_camera[3]), forward(-camera.world_from_camera[2]),
      up(camera.world_from_camera[1]);
  std::string camera_text = "--eye " + vec3_text(eye) + " --target " + vec3_text(eye + forward) + " --up " + vec3_text(up);
  char lens[64];
  if (camera.projection == Projection::orthographic)
    std::snprintf(lens, sizeof lens, " --ortho %.6g", camera.ortho_height);
  else
    std::snprintf(lens, sizeof lens, " --fov %.6g", camera.fov_y_degrees);
  camera_text += lens;
  std::string text = "Drawn by Linework";
  if (!settings.output.command_line.empty()) text += ": " + settings.output.command_line;
  return text + ". Camera: " + camera_text;
}

}  // namespace

// The outputs, each by its own writer. Raster outputs share one composited image; it takes
// the shading over (no 64 MB copy at 2048x2048) unless a PDF or SVG still needs the shading
// alone.
std::vector<std::string> plotter_leaves_out(const RenderSettings& settings) {
  std::vector<std::string> out;
  const StyleOptions& style = settings.lines.style;
  if (style.taper_px > 0 || style.near_factor != 1.0 || style.far_factor != 1.0)
    out.push_back("--plotter: the SVG leaves out --taper and --depth-width: a pen draws one width (--pen-width); "
                  "the PNG, PDF and plain SVG keep them");
  if (style.curve_tolerance_px > 0)
    out.push_back("--plotter: the SVG leaves out --curves: its paths are merged, cut and simplified as polylines, "
                  "which a pen follows point to point");
  if (settings.output.svg_shading)
    out.push_back("--plotter: the SVG leaves out --svg-shading: a plotter draws lines only");
  return out;
}

int pixel_grid(const RenderSettings& settings) {
  const int block = settings.shading ? effective_pixel_block(settings.shade) : 0;
  return block > 1 ? block : 0;
}

std::vector<glm::vec3> stroke_colors(const std::vector<Stroke>& strokes) {
  std::vector<glm::vec3> colors;
  for (const Stroke& s : strokes) {
    const glm::vec3 c(s.style.color);
    if (std::find(colors.begin(), colors.end(), c) == colors.end()) colors.push_back(c);
  }
  return colors;
}

void write_outputs(const RenderSettings& settings, const Canvas& canvas, const Camera& camera, Image shading,
                   bool shaded, const std::vector<Stroke>& strokes, RenderReport& report,
                   const std::vector<glm::vec3>& palette) {
  const std::string title = settings.meshes.empty() ? std::string("Linework drawing")
                                                    : settings.meshes.front().stem().string();
  const std::string description = drawing_description(settings, camera);
  const bool shading_needed_alone = std::any_of(settings.outputs.begin(), settings.outputs.end(), [](const fs::path& out) {
    return *output_kind(out) != OutputKind::raster;
  });
  std::optional<Image> composited;
  const auto write_raster_file = [&](const fs::path& out) {
    if (!composited) {
      if (!shaded) composited.emplace(canvas.width, canvas.height, glm::vec4(1.0f));
      else if (shading_needed_alone) composited.emplace(shading);
      else composited.emplace(std::move(shading));
      // Pixel art: the outline on the blocks' grid, one block wide, in palette colours.
      if (const int block = pixel_grid(settings); block > 0 && shaded)
        composite_strokes_on_grid(*composited, strokes, block, palette);
      else
        composite_strokes(*composited, strokes);
    }
    write_image(*composited, out, image_write_options(settings, canvas));
  };
  const auto write_svg_file = [&](const fs::path& out) {
    SvgOptions svg;
    svg.width_px = canvas.width;
    svg.height_px = canvas.height;
    svg.mm_per_px = canvas.mm_per_px;
    if (canvas.page) {  // the whole page, the drawing inside its margins, as in the PDF
      const PageLayout layout = layout_for(canvas);
      svg.page_width_mm = layout.page.width_mm;
      svg.page_height_mm = layout.page.height_mm;
      svg.image_x_mm = layout.image_x_mm;
      svg.image_y_mm = layout.image_y_mm;
    }
    svg.title = title;
    svg.description = description;
    svg.id_prefix = out.stem().string();
    if (settings.output.plotter) {
      PlotterOptions plot = settings.output.plotter_options;
      plot.mm_per_px = canvas.mm_per_px;
      PlotterReport plot_report;
      const PlotPlan plan = plan_plot(strokes, plot, &plot_report);
      report.plotter_summary = describe(plot_report);
      write_plotter_svg(out, plan, svg, settings.output.pen_width_mm);
      return;
    }
    if (settings.output.svg_shading && shaded) svg.underlay_png = encode_png(shading);
    write_svg(out, strokes, svg);
  };
  const auto write_pdf_file = [&](const fs::path& out) {
    PdfOptions pdf;
    pdf.layout = layout_for(canvas);
    pdf.embed_shading = shaded;
    pdf.title = title;
    pdf.subject = description;
    write_pdf(out, shaded ? shading : Image(), strokes, pdf);
  };
  const bool plotter_svg = settings.output.plotter && std::any_of(settings.outputs.begin(), settings.outputs.end(),
                                                                  [](const fs::path& out) { return *output_kind(out) == OutputKind::svg; });
  if (plotter_svg)
    for (std::string& warning : plotter_leaves_out(settings)) report.warnings.push_back(std::move(warning));
  OutputTransaction outputs;  // every output complete before any is renamed into place
  for (const fs::path& out : settings.outputs) {
    switch (*output_kind(out)) {
      case OutputKind::raster: write_raster_file(out); break;
      case OutputKind::svg: write_svg_file(out); break;
      case OutputKind::pdf: write_pdf_file(out); break;
    }
  }
  outputs.commit();
}

RenderReport render(const RenderSettings& settings, Progress& progress) {
  RenderReport report;
  StageTimer timer(report, progress);
  // Every check that can fail does so before the long work, so a typo costs nothing.
  check_outputs(settings.outputs);
  check_gl_outputs(settings);
  // Portrait until the mesh is loaded (a turned page has as many pixels).
  Canvas canvas = make_canvas(settings);
  check_image_size(canvas, settings);
  const StagesNeeded needed = stages_needed(settings);

  timer.start("import");
  ShadeOptions shade = settings.shade;  // plus the scene's per-object looks
  const Mesh mesh = load_meshes(settings, shade.objects);
  canvas = make_canvas(settings, mesh);  // a named page without --orientation turns to the drawing
  report.triangles = mesh.triangle_count();
  report.vertices = mesh.vertex_count();

  // Topology and the BVH are independent: build them side by side.
  timer.start("topology+bvh");
  std::optional<Topology> topology;
  std::optional<RayScene> scene;
  tbb::parallel_invoke([&] { topology.emplace(build_topology(mesh)); }, [&] { scene.emplace(mesh); });
  const Camera camera = make_camera(settings.camera, mesh, canvas.width, canvas.height);
  // Normals once per mesh (its own, computed where missing): lines and shading share them.
  // --crease-angle splits them for both (and for the GL path's shading).
  shade.crease_degrees = settings.lines.extract.crease_degrees;
  // Lines alone on a mesh without normals compute them only near its contours (draw_lines).
  std::vector<glm::vec3> computed;
  std::span<const glm::vec3> normals;
  const bool smooth_lines = needed.lines && settings.lines.extract.contours != ContourMode::mesh;
  if (needed.shading || (smooth_lines && mesh.has_normals())) {
    if (has_complete_normals(mesh))
      normals = mesh.corner_normals;
    else
      normals = computed = complete_corner_normals(mesh, *topology, shade.crease_degrees);
  }

#ifdef LINEWORK_HAVE_GL
  if (settings.backend == Backend::gl) {
    timer.start("gl");
    render_with_gl(settings, mesh, *topology, camera, shade, canvas);
    timer.stop();
    progress.finish();
    return report;
  }
#endif

  std::vector<Stroke> strokes;
  if (needed.lines) {
    timer.start("lines");
    strokes = draw_strokes(mesh, *topology, *scene, camera, settings.lines, canvas, normals, report);
  }

  Image shading;
  std::vector<glm::vec3> palette;
  if (needed.shading) {
    timer.start("shade");
    // Pixel art with a counted palette keeps the lines' colours in it: the outline stays ink.
    if (pixel_grid(settings) > 0 && shade.pixelate.palette.empty()) shade.pixelate.keep_colors = stroke_colors(strokes);
    ShadeResult shaded = shade_image_with_stats(mesh, *scene, camera, shade, normals);
    shading = std::move(shaded.image);
    report.shading = shaded.stats;
    palette = std::move(shaded.palette);
  }

  timer.start("write");
  write_outputs(settings, canvas, camera, std::move(shading), needed.shading, strokes, report, palette);
  timer.stop();
  progress.finish();
  return report;
}

}  // namespace lw
