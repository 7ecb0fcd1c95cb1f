#include "apps/pipeline.h"

#include <algorithm>
#include <array>
#include <utility>
#include <exception>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>

#include <unistd.h>

#include <tbb/task_group.h>
#include <tbb/parallel_invoke.h>

#include "apps/progress.h"
#include "geometry/atomic_file.h"
#include "geometry/file_policy.h"
#include "geometry/error.h"
#include "geometry/normals.h"
#include "geometry/suggest.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/bezier.h"
#include "lines/plotter_svg.h"
#include "lines/svg.h"
#include "shading/composite.h"
#include "shading/gbuffer.h"
#include "shading/hatch_field.h"
#include "shading/image.h"
#include "shading/page.h"
#include "shading/pdf.h"

namespace lw {
namespace fs = std::filesystem;

GlBackend& gl_backend() {
  static GlBackend backend;
  return backend;
}

namespace {

// CPU time of the whole process (every thread) so far.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

class StageTimer {
 public:
  StageTimer(RenderReport& report, Progress& progress) : report_(report), progress_(progress) {}
  ~StageTimer() { stop(); }
  void start(const std::string& name) {
    stop();
    name_ = name;
    progress_.stage(name);
    start_ = std::chrono::steady_clock::now();
    cpu_start_ = process_cpu_seconds();
  }
  void stop() {
    if (name_.empty()) return;
    report_.stage_seconds.emplace_back(name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    report_.stage_cpu_seconds.emplace_back(name_, process_cpu_seconds() - cpu_start_);
    name_.clear();
  }

 private:
  RenderReport& report_;
  Progress& progress_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
  double cpu_start_ = 0.0;
};

enum class OutputKind { raster, svg, pdf };

// By extension; "-" (standard output) by its format, "svg", "png" or "pdf".
std::optional<OutputKind> output_kind(const fs::path& path, const std::string& stdout_format = "svg") {
  const std::string ext = is_stdout_path(path) ? "." + stdout_format : lower_extension(path);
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

// Rasters and PDF are made in bands, so memory no longer grows with width x height; disk and
// time still do, and a typo such as --dpi 30000 must be refused, not start a day-long render
// of a 20 GB file.
void check_image_size(const Canvas& canvas, const RenderSettings& s) {
  const std::uint64_t pixels = std::uint64_t(canvas.width) * std::uint64_t(canvas.height);
  const std::string size = std::to_string(canvas.width) + "x" + std::to_string(canvas.height);
  char gigabytes[32];
  std::snprintf(gigabytes, sizeof gigabytes, "%.1f", double(pixels) * 4.0 / double(1u << 30));
  if (pixels > s.max_pixels)
    throw InputError("image size " + size + " is " + std::to_string(pixels) + " pixels, over --max-pixels " +
                     std::to_string(s.max_pixels) + " (" + gigabytes +
                     " GB of 8-bit RGBA before compression): use a smaller --size, --dpi or --page, or raise --max-pixels");
  const std::uint64_t samples = pixels * std::uint64_t(std::max(1, s.shade.samples));
  if (s.shading && samples > 16 * s.max_pixels)
    throw InputError("image size " + size + " with --samples " + std::to_string(s.shade.samples) + " is " +
                     std::to_string(samples) + " samples, over 16 x --max-pixels " + std::to_string(s.max_pixels) +
                     ": use fewer --samples or a smaller image, or raise --max-pixels");
}

namespace {

// Whether some look hatches in a space that follows the curvature (auto or curvature).
bool hatches_along_form(const ShadeOptions& shade) {
  const auto along = [](ShadeStyle style, const HatchParams& hatch) {
    return style == ShadeStyle::hatch && (hatch.space == HatchSpace::automatic || hatch.space == HatchSpace::curvature);
  };
  if (along(shade.style, shade.hatch)) return true;
  return std::any_of(shade.objects.begin(), shade.objects.end(),
                     [&](const ObjectShade& o) { return along(o.style, o.hatch); });
}

// Hatch strokes are sized, like the lines (draw_strokes), for about 150 dpi: a print resolution
// widens them and screen-space hatching's tiles by dpi / 150, so a 600 dpi page is the 150 dpi
// drawing made sharper, not a finer engraving of it.
void scale_hatching_to_dpi(ShadeOptions& shade, double dpi) {
  if (!(dpi > 0.0)) return;
  const float k = float(dpi / 150.0);
  const auto scale = [k](HatchParams& hatch) {
    hatch.stroke_width_px *= k;
    hatch.screen_tile_px *= k;
  };
  scale(shade.hatch);
  for (ObjectShade& object : shade.objects) scale(object.hatch);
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

void check_outputs(const std::vector<fs::path>& outputs, const std::string& stdout_format) {
  if (outputs.empty()) throw InputError("no output given (use -o FILE.png, .tif, .exr, .svg or .pdf)");
  if (std::count_if(outputs.begin(), outputs.end(), is_stdout_path) > 1)
    throw InputError("-o -: standard output can take one output only");
  for (const fs::path& out : outputs) {
    if (is_stdout_path(out)) {
      if (stdout_format != "svg" && stdout_format != "png" && stdout_format != "pdf")
        throw InputError("--format " + stdout_format + ": expected svg, png or pdf (the format of -o -)");
      // A terminal would show binary bytes as garbage and may take them as escape sequences.
      if (stdout_format != "svg" && ::isatty(STDOUT_FILENO))
        throw InputError("-o -: standard output is a terminal; pipe or redirect the " + stdout_format + " elsewhere");
      continue;
    }
    if (!output_kind(out))
      throw InputError(out.string() + ": unknown output format '" + lower_extension(out) +
                       "' (use .png, .tif, .exr, .jpg, .svg or .pdf)");
    check_output_writable(out);
  }
}

namespace {

// settings.file_camera by name (a node's or a glTF camera's own), else the first, else none.
const FileCamera* chosen_file_camera(const CameraSettings& s, const Mesh& mesh) {
  if (s.file_camera.empty()) return mesh.cameras.empty() ? nullptr : &mesh.cameras.front();
  for (const FileCamera& c : mesh.cameras)
    if (c.name == s.file_camera || c.camera_name == s.file_camera) return &c;
  std::vector<std::string_view> names;
  std::string list;
  for (const FileCamera& c : mesh.cameras) {
    names.push_back(c.name);
    list += (list.empty() ? "" : ", ") + c.name;
  }
  throw InputError("--camera " + s.file_camera + ": " +
                   (mesh.cameras.empty() ? std::string("the mesh files have no cameras (glTF cameras are read)")
                                         : "no camera of that name (there are: " + list + ")" +
                                               did_you_mean(s.file_camera, names)));
}

}  // namespace

double fov_y_from_focal_length(double focal_mm, double sensor_mm, int width, int height) {
  // Sensor fit auto: the sensor spans the larger side; the other side gets its share.
  const double half_larger = 0.5 * sensor_mm / focal_mm;
  const double half_y = width >= height ? half_larger * double(height) / double(width) : half_larger;
  return 2.0 * std::atan(half_y) * 180.0 / 3.14159265358979323846;
}

Camera make_camera(const CameraSettings& s, const Mesh& mesh, int width, int height) {
  Camera intrinsics;
  intrinsics.projection = s.projection;
  intrinsics.fov_y_degrees =
      s.focal_length_mm ? fov_y_from_focal_length(*s.focal_length_mm, s.sensor_mm, width, height) : s.fov_y_degrees;
  intrinsics.width = width;
  intrinsics.height = height;
  if (s.ortho_height > 0) intrinsics.ortho_height = s.ortho_height;
  const Bounds3 bounds = mesh_bounds(mesh);
  const FileCamera* file = chosen_file_camera(s, mesh);
  if (file && !s.lens_given()) {  // the file's lens: its vertical extent is kept at any image aspect
    intrinsics.projection = file->orthographic ? Projection::orthographic : Projection::perspective;
    if (file->orthographic) intrinsics.ortho_height = file->ortho_height;
    else intrinsics.fov_y_degrees = file->yfov_degrees;
  }
  if (file && !s.pose_given()) {
    Camera camera = intrinsics;
    camera.world_from_camera = file->world_from_camera;
    if (camera.projection == Projection::orthographic && camera.ortho_height <= 0)  // --ortho 0: fit
      camera.ortho_height = fit_about_pivot(mesh.positions, camera, camera_eye(camera) + camera_forward(camera), s.margin).ortho_height;
    fit_clip_planes(camera, bounds);
    return camera;
  }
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
  if (std::count_if(settings.meshes.begin(), settings.meshes.end(), is_stdin_path) > 1)
    throw InputError("-: standard input can bring one mesh only");
  LW_CHECK(settings.placements.empty() || settings.placements.size() == settings.meshes.size());
  Mesh mesh;
  std::vector<std::string> matched;
  for (std::size_t i = 0; i < settings.meshes.size(); ++i)
    place_mesh(mesh,
               is_stdin_path(settings.meshes[i]) ? load_mesh_from_stdin(settings.input_format, settings.import)
                                                 : load_mesh(settings.meshes[i], settings.import),
               i == 0,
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

void apply_line_sets(LineSettings& lines) {
  if (lines.sets.empty()) return;
  LineTypeSet types;
  int max_qi = 0;
  for (const LineSetRequest& r : lines.sets) {
    types.bits |= r.types_given ? r.set.types.bits : lines.extract.types.bits;
    max_qi = std::max(max_qi, r.set.qi_max);
  }
  lines.extract.types = types;
  // From QI 0 even when no set draws visible lines: tidying drops hidden strands lying along
  // visible ones (lines/chain.h), so a set's lines do not depend on which other sets there are.
  lines.visibility.min_qi = 0;
  lines.visibility.max_qi = max_qi;
}

std::vector<LineSet> resolve_line_sets(const std::vector<LineSetRequest>& requests, const Mesh& mesh) {
  std::vector<LineSet> sets;
  for (const LineSetRequest& r : requests) {
    LineSet set = r.set;
    set.objects.clear();
    for (const std::string& name : r.objects) {
      bool found = false;
      for (std::uint32_t id = 0; id < mesh.object_names.size(); ++id)
        if (mesh.object_names[id] == name) set.objects.push_back(id), found = true;
      if (found) continue;
      std::string names;
      for (const std::string& n : mesh.object_names) names += (names.empty() ? "" : ", ") + n;
      std::vector<std::string_view> candidates(mesh.object_names.begin(), mesh.object_names.end());
      throw InputError(r.where + ": no object named '" + name + "' (there are: " + names + ")" +
                       did_you_mean(name, candidates));
    }
    sets.push_back(std::move(set));
  }
  return sets;
}

namespace {

// Each feature's objects (Mesh::object_ids, lowest and highest): those of the faces around a
// mesh edge, else of FeatureEdge::faces (an intersection line's two, a smooth contour's one),
// through the view mesh to the input face each lies in. A line between two objects (their shared
// edge, where they pass through each other) belongs to both, as Freestyle draws it for each.
std::vector<ObjectPair> feature_objects(const Mesh& mesh, const ViewSurface& surface,
                                        std::span<const FeatureEdge> features) {
  std::vector<ObjectPair> objects(features.size(), kNoObjects);
  for (std::size_t i = 0; i < features.size(); ++i) {
    const FeatureEdge& f = features[i];
    ObjectPair& o = objects[i];
    const auto add = [&](std::uint32_t face) {
      if (face == kNoFace) return;
      const std::uint32_t input = surface.input_face(face);
      if (input >= mesh.object_ids.size()) return;
      const std::uint32_t id = mesh.object_ids[input];
      if (o[0] == kNoObject) o = {id, id};
      o = {std::min(o[0], id), std::max(o[1], id)};
    };
    if (f.edge != kNoEdge)
      for (std::uint32_t face : surface.faces_of(f.edge)) add(face);
    else
      for (std::uint32_t face : f.faces) add(face);
  }
  return objects;
}

bool selects_objects(const LineSettings& settings) {
  return std::any_of(settings.sets.begin(), settings.sets.end(),
                     [](const LineSetRequest& r) { return !r.objects.empty(); });
}

}  // namespace

namespace {

// The drawing on mesh, or, with a view mesh, on the view surface it makes of mesh (scene then
// the layered rays for it); features come back in the surface's ids. The curvature lines are
// always the input mesh's (curvature is per input vertex), across faces like intersection
// lines: on a face the view mesh replaced, visibility takes its new faces for their own.
// What extract_feature_lines is asked for: the drawn types and the occluders visibility needs,
// but not intersection lines (draw_lines_on searches those itself).
ExtractOptions extraction_options(const LineSettings& settings) {
  ExtractOptions all = settings.extract;
  all.types.bits |= occluder_types().bits;
  // Exact chains (--join 0) keep exact contours too.
  all.bridge_contour_cusps = settings.extract.bridge_contour_cusps && settings.chain.join_distance_px > 0;
  all.types.bits &= ~LineTypeSet{}.add(LineType::intersection).bits;
  return all;
}

// input_features: with a view mesh, the input's own lines when already found alongside its
// refinement (extract_input_features).
LineDrawing draw_lines_on(const Mesh& mesh, const Topology& topology, const RayScene& scene, const Camera& camera,
                          const LineSettings& settings, const Curvature* curvature, const ViewMesh* view = nullptr,
                          std::optional<std::vector<FeatureEdge>> input_features = std::nullopt) {
  LineDrawing drawing;
  const ExtractOptions all = extraction_options(settings);
  // Intersection lines come last in extract_feature_lines' order: searched here instead, they
  // keep that order and the search's figures are kept for --timings.
  const bool intersections = settings.extract.types.has(LineType::intersection);
  std::optional<Curvature> own_curvature;
  if (needs_curvature(all.types) && !curvature) curvature = &own_curvature.emplace(compute_curvature(mesh, topology));
  std::vector<FeatureEdge> extracted =
      !view            ? extract_feature_lines(mesh, topology, camera, all, curvature)
      : input_features ? extract_view_features(topology, *view, camera, all, std::move(*input_features))
                       : extract_view_features(mesh, topology, *view, camera, all, curvature);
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
  // Line sets that select objects need chains of one object each; others chain as ever.
  std::vector<ObjectPair> objects;
  if (selects_objects(settings)) objects = feature_objects(mesh, surface, drawing.features);
  drawing.chains = chain_pieces(camera, drawing.features, drawing.visibility.pieces, settings.chain,
                                &drawing.tidy, objects);
  // Callers get features of the mesh they gave (the pieces and chains keep their indices).
  if (view)
    for (FeatureEdge& f : drawing.features) f = input_feature(surface, *view, f);
  return drawing;
}

}  // namespace

LineDrawing draw_lines(const Mesh& mesh, const Topology& topology, const RayScene& scene, const Camera& camera,
                       const LineSettings& settings, std::span<const glm::vec3> corner_normals,
                       const Curvature* curvature) {
  if (settings.extract.contours == ContourMode::mesh)
    return draw_lines_on(mesh, topology, scene, camera, settings, curvature);
  const double crease = settings.extract.contours == ContourMode::smooth ? 180.0 : settings.extract.crease_degrees;
  LineSettings on_view = settings;
  std::optional<ViewMesh> view;
  std::vector<glm::vec3> own;
  // The input's own edge lines need only its facings: found while the view mesh is made. Its
  // curvature lines after it: their per-vertex fields touch tens of MB of fresh memory, and
  // page faults of two threads at once (the refinement's too) wait on each other (apparent
  // ridges took 3.5 times as long alongside as after it). They come after every edge type in
  // extraction's order, so appending them gives the same lines in the same order.
  std::optional<std::vector<FeatureEdge>> input_features;
  const AlongsideRefinement alongside = [&](std::span<const std::uint8_t> faceted, std::span<const std::int8_t> facings) {
    ExtractOptions options = extraction_options(settings);
    options.types.bits &= ~curvature_line_types().bits;
    options.corner_normals = corner_normals;  // (as draw_lines_on will have them: final by now)
    input_features = extract_input_features(mesh, topology, camera, options, faceted, facings);
  };
  if (corner_normals.empty() && !mesh.has_normals()) {
    // Nothing else needs this mesh's normals: compute them near its mesh contours only.
    ContourBand band;
    view = refine_for_view(mesh, topology, camera, contour_band_normals(mesh, topology, camera, crease, band), alongside);
    if (!view) own = compute_corner_normals(mesh, topology, crease);
  } else {
    // Forced smooth contours ignore creases where normals are computed: not the shared ones.
    if (corner_normals.empty() || (settings.extract.contours == ContourMode::smooth && !mesh.has_normals()))
      corner_normals = own = contour_normals(mesh, topology, settings.extract);
    CornerNormals all;
    all.all = corner_normals;
    view = refine_for_view(mesh, topology, camera, all, alongside);
  }
  if (!own.empty()) corner_normals = own;
  on_view.extract.corner_normals = corner_normals;
  if (!view) return draw_lines_on(mesh, topology, scene, camera, on_view, curvature);
  std::optional<Curvature> own_curvature;
  if (input_features && needs_curvature(settings.extract.types)) {
    if (!curvature) curvature = &own_curvature.emplace(compute_curvature(mesh, topology));
    const std::vector<FeatureEdge> across =
        extract_curvature_lines(mesh, topology, camera, extraction_options(settings), *curvature);
    input_features->insert(input_features->end(), across.begin(), across.end());
  }
  // The view mesh's own contour is the smooth contour: extraction and visibility run on it.
  const RayScene view_scene = view_rays(scene, *view);
  LineDrawing drawing = draw_lines_on(mesh, topology, view_scene, camera, on_view, curvature, &*view, std::move(input_features));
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
    if (settings.shading && (*output_kind(out, settings.output.stdout_format) != OutputKind::svg || settings.output.svg_shading))
      needed.shading = true;
  return needed;
}

// --backend gl draws into an image only: refuse vector outputs before any work is done.
void check_gl_outputs(const RenderSettings& settings) {
  if (settings.backend != Backend::gl) return;
  if (gl_backend().render == nullptr)
    throw InputError("--backend gl: the OpenGL path is in linework-gl, not in this program (give --backend gl on "
                     "linework's command line, or run linework-gl; LINEWORK_GL=OFF builds have none)");
  for (const fs::path& out : settings.outputs)
    if (*output_kind(out, settings.output.stdout_format) != OutputKind::raster)
      throw InputError(out.string() + ": --backend gl writes raster images only (.png, .tif, .exr, .jpg)");
}

}  // namespace

// The exact lines, styled for this canvas: widths suit about 150 dpi by default, so a print
// resolution scales them to keep their size on paper.
// corner_normals: the mesh's, shared with shading (draw_lines).
std::vector<Stroke> draw_strokes(const Mesh& mesh, const Topology& topology, const RayScene& scene,
                                 const Camera& camera, const LineSettings& settings, const Canvas& canvas,
                                 std::span<const glm::vec3> corner_normals, const Curvature* curvature,
                                 RenderReport& report) {
  LineDrawing drawing = draw_lines(mesh, topology, scene, camera, settings, corner_normals, curvature);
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
  style.sets = resolve_line_sets(settings.sets, mesh);
  return stylize(drawing.chains, style);
}

namespace {

// All of bytes to standard output, after every file is in place: a reader of the pipe gets a
// whole file or nothing (and a failed run writes nothing there).
void write_stdout(const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ::ssize_t n = ::write(STDOUT_FILENO, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(std::string("-o -: cannot write to standard output (") + std::strerror(errno) + ")");
    done += std::size_t(n);
  }
}

ImageWriteOptions image_write_options(const RenderSettings& settings, const Canvas& canvas) {
  ImageWriteOptions write;
  write.dpi = canvas.dpi;
  write.bits = settings.output.bits;
  write.alpha = settings.shade.transparent;
  return write;
}

// The report's technique: geometry-shader quads on contour edges, over GL shading (with the
// scene's per-object looks, as the CPU path), by linework-gl's backend.
void render_with_gl(const RenderSettings& settings, const Mesh& mesh, const Topology& topology, const Camera& camera,
                    const ShadeOptions& shade, const Canvas& canvas) {
  const Image image = gl_backend().render(mesh, topology, camera, shade, settings.lines.enabled);
  OutputTransaction outputs;  // every output complete before any is renamed into place
  std::string to_stdout;
  for (const fs::path& out : settings.outputs) {
    if (is_stdout_path(out)) to_stdout = encode_png_file(image, image_write_options(settings, canvas));
    else write_image(image, out, image_write_options(settings, canvas));
  }
  outputs.commit();
  if (!to_stdout.empty()) write_stdout(to_stdout);
}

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

std::vector<std::string> line_set_names(const LineSettings& lines) {
  std::vector<std::string> names;
  for (const LineSetRequest& r : lines.sets) names.push_back(r.set.name);
  return names;
}

// One SVG output: the strokes (plotter-ready when asked), over the shading when given.
// `to_stdout`: where the document goes when `out` is "-" (standard output, written last).
void write_svg_output(const RenderSettings& settings, const Canvas& canvas, const Camera& camera, const fs::path& out,
                      const std::vector<Stroke>& strokes, const Image* underlay, RenderReport& report,
                      std::string* to_stdout) {
  const bool piped = is_stdout_path(out);
  LW_CHECK(!piped || to_stdout != nullptr);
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
  svg.title = settings.meshes.empty() ? std::string("Linework drawing") : settings.meshes.front().stem().string();
  svg.description = drawing_description(settings, camera);
  svg.id_prefix = piped ? svg.title : out.stem().string();
  if (settings.output.plotter) {
    PlotterOptions plot = settings.output.plotter_options;
    plot.mm_per_px = canvas.mm_per_px;
    plot.set_names = line_set_names(settings.lines);  // --pens auto: a pen per line set
    PlotterReport plot_report;
    const PlotPlan plan = plan_plot(strokes, plot, &plot_report);
    report.plotter_summary = describe(plot_report);
    if (piped)
      *to_stdout = plotter_svg_document(plan, svg, settings.output.pen_width_mm);
    else
      write_plotter_svg(out, plan, svg, settings.output.pen_width_mm);
    return;
  }
  if (underlay != nullptr) svg.underlay_png = encode_png(*underlay);
  // Line sets: a layer each, named as the set, in set order; else a layer per type and visibility.
  const std::vector<SvgLayer> layers = settings.lines.sets.empty()
                                           ? layers_by_type_and_visibility(strokes)
                                           : layers_by_line_set(strokes, line_set_names(settings.lines));
  if (piped)
    *to_stdout = svg_document(strokes, layers, svg);
  else
    write_text_atomically(out, svg_document(strokes, layers, svg));
}

}  // namespace

// The outputs, each by its own writer. Raster outputs share one composited image; it takes
// the shading over (no 64 MB copy at 2048x2048) unless a PDF or SVG still needs the shading
// alone.
std::vector<std::string> plotter_leaves_out(const RenderSettings& settings) {
  std::vector<std::string> out;
  const StyleOptions& style = settings.lines.style;
  const bool set_widths = std::any_of(settings.lines.sets.begin(), settings.lines.sets.end(), [](const LineSetRequest& r) {
    return (r.set.taper_px && *r.set.taper_px > 0) || (r.set.far_factor && *r.set.far_factor != 1.0);
  });
  if (style.taper_px > 0 || style.near_factor != 1.0 || style.far_factor != 1.0 || set_widths)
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
  const std::string& stdout_format = settings.output.stdout_format;
  const bool shading_needed_alone = std::any_of(settings.outputs.begin(), settings.outputs.end(), [&](const fs::path& out) {
    return *output_kind(out, stdout_format) != OutputKind::raster;
  });
  std::string to_stdout;  // the bytes of "-", written last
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
        composite_strokes(*composited, strokes, settings.output.line_blend);
    }
    if (is_stdout_path(out)) to_stdout = encode_png_file(*composited, image_write_options(settings, canvas));
    else write_image(*composited, out, image_write_options(settings, canvas));
  };
  const auto write_svg_file = [&](const fs::path& out) {
    write_svg_output(settings, canvas, camera, out, strokes, settings.output.svg_shading && shaded ? &shading : nullptr,
                     report, &to_stdout);
  };
  const auto write_pdf_file = [&](const fs::path& out) {
    PdfOptions pdf;
    pdf.layout = layout_for(canvas);
    pdf.embed_shading = shaded;
    pdf.title = title;
    pdf.subject = description;
    if (is_stdout_path(out)) to_stdout = pdf_document(shaded ? shading : Image(), strokes, pdf);
    else write_pdf(out, shaded ? shading : Image(), strokes, pdf);
  };
  const bool plotter_svg = settings.output.plotter && std::any_of(settings.outputs.begin(), settings.outputs.end(),
                                                                  [](const fs::path& out) { return *output_kind(out) == OutputKind::svg; });
  if (plotter_svg)
    for (std::string& warning : plotter_leaves_out(settings)) report.warnings.push_back(std::move(warning));
  OutputTransaction outputs;  // every output complete before any is renamed into place
  for (const fs::path& out : settings.outputs) {
    switch (*output_kind(out, stdout_format)) {
      case OutputKind::raster: write_raster_file(out); break;
      case OutputKind::svg: write_svg_file(out); break;
      case OutputKind::pdf: write_pdf_file(out); break;
    }
  }
  outputs.commit();
  if (!to_stdout.empty()) write_stdout(to_stdout);
}

int band_rows_for(const RenderSettings& settings, const ShadeOptions& shade, int width, int height) {
  // About 2 million pixels: 32 MB of float shading and a few smaller buffers per band (two
  // bands live at once, one shaded while the other is written), enough rows that both cores
  // have tiles to shade and PNG bands (64 rows) to compress.
  constexpr std::int64_t kBandPixels = std::int64_t(1) << 21;
  int rows = settings.output.band_rows > 0 ? settings.output.band_rows
                                           : int(std::max<std::int64_t>(1, kBandPixels / std::max(width, 1)));
  // The pixel pass works on whole blocks: a band starts at a multiple of the block.
  const int block = settings.shading ? std::max(effective_pixel_block(shade), 1) : 1;
  rows = (rows + block - 1) / block * block;
  return std::clamp(rows, 1, std::max(height, 1));
}

namespace {

// Calls body() once each of `targets` from `i` on has a temporary (write_atomically, nested),
// its path in temporaries[k]: files written side by side, all renamed (or all removed) at the end.
void with_temporaries(const std::vector<fs::path>& targets, std::size_t i, std::vector<fs::path>& temporaries,
                      const std::function<void()>& body) {
  if (i == targets.size()) {
    body();
    return;
  }
  write_atomically(targets[i], [&](const fs::path& tmp) {
    temporaries[i] = tmp;
    with_temporaries(targets, i + 1, temporaries, body);
  });
}

}  // namespace

void write_outputs_in_bands(const RenderSettings& settings, const Canvas& canvas, const Camera& camera,
                            const RowShader* shader, const ShadeOptions& shade, const std::vector<Stroke>& strokes,
                            RenderReport& report, Progress* progress) {
  const int width = canvas.width, height = canvas.height;
  const int rows = band_rows_for(settings, shade, width, height);
  double shade_seconds = 0, shade_cpu = 0;
  const auto timed_shade = [&](int y0, int y1, Image& band) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_seconds();
    shader->shade_into(y0, y1, band, report.shading);
    shade_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    shade_cpu += process_cpu_seconds() - cpu_start;
  };
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  // The pixel pass (whole blocks over the paper, a palette, lines on its grid) is made whole:
  // render() does not band it.
  LW_CHECK(shader == nullptr || !has_pixel_pass(shade));
  // One band's memory, reused by every band (see RowShader::shade_into).
  const auto shading_rows = [&](int y0, int y1, Image& band) {
    if (shader != nullptr) return timed_shade(y0, y1, band);
    band.width = width;
    band.height = y1 - y0;
    band.pixels.assign(std::size_t(width) * std::size_t(y1 - y0), glm::vec4(1.0f));
  };

  std::vector<fs::path> banded, svgs;
  for (const fs::path& out : settings.outputs) (*output_kind(out) == OutputKind::svg ? svgs : banded).push_back(out);
  const std::string title = settings.meshes.empty() ? std::string("Linework drawing")
                                                    : settings.meshes.front().stem().string();
  const StrokeRows stroke_extent = stroke_rows(strokes);
  OutputTransaction outputs;  // every output complete before any is renamed into place
  std::vector<fs::path> temporaries(banded.size());
  with_temporaries(banded, 0, temporaries, [&] {
    std::vector<std::unique_ptr<ImageRowWriter>> rasters;
    std::vector<std::unique_ptr<PdfBandWriter>> pdfs;
    for (std::size_t i = 0; i < banded.size(); ++i) {
      if (*output_kind(banded[i]) == OutputKind::pdf) {
        PdfOptions pdf;
        pdf.layout = layout_for(canvas);
        pdf.embed_shading = shader != nullptr;
        pdf.title = title;
        pdf.subject = drawing_description(settings, camera);
        pdfs.push_back(std::make_unique<PdfBandWriter>(temporaries[i], pdf));
      } else {
        rasters.push_back(std::make_unique<ImageRowWriter>(temporaries[i], width, height,
                                                           image_write_options(settings, canvas)));
      }
    }
    // Lines-only PDFs and SVGs need no rows at all.
    const bool rows_needed = !rasters.empty() || (!pdfs.empty() && shader != nullptr);
    // A band is written while the next is shaded: the writers' steps that run on one core
    // (file writes, stroke drawing, the PDF's objects) fill the other core's idle time. Two
    // bands of memory. A write's exception is kept and rethrown here, on this thread, once the
    // write has ended; whatever ends this scope first waits for a write in flight (declared
    // after the bands, so it waits before they are freed).
    std::array<Image, 2> bands;
    tbb::task_group writing;
    std::exception_ptr write_error;
    struct WaitOnExit {
      tbb::task_group& group;
      ~WaitOnExit() { group.wait(); }
    } wait_on_exit{writing};
    const auto finish_write = [&] {
      writing.wait();
      if (write_error) std::rethrow_exception(std::exchange(write_error, nullptr));
    };
    for (int y0 = 0, k = 0; rows_needed && y0 < height; y0 += rows, ++k) {
      const int y1 = std::min(height, y0 + rows);
      Image& band = bands[std::size_t(k % 2)];
      shading_rows(y0, y1, band);
      if (progress != nullptr) progress->update(double(y1) / double(height));
      finish_write();  // bands are written in order, and the other buffer is free again
      writing.run([&, y0, &band = band] {
        try {
          for (auto& pdf : pdfs) pdf->add_shading_rows(band, y0);  // the shading alone, lines above it
          if (rasters.empty()) return;
          composite_strokes_rows(band, y0, strokes, stroke_extent, settings.output.line_blend);
          for (auto& raster : rasters) raster->write(band);
        } catch (...) {
          write_error = std::current_exception();
        }
      });
    }
    finish_write();
    for (auto& raster : rasters) raster->finish();
    for (auto& pdf : pdfs) pdf->finish(strokes);
  });
  // As write_outputs: the plotter SVG says what it leaves out (this path missed it before).
  if (settings.output.plotter && !svgs.empty())
    for (std::string& warning : plotter_leaves_out(settings)) report.warnings.push_back(std::move(warning));
  for (const fs::path& out : svgs) write_svg_output(settings, canvas, camera, out, strokes, nullptr, report, nullptr);
  outputs.commit();
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.stage_seconds.emplace_back("shade", shade_seconds);
  report.stage_seconds.emplace_back("write", total - shade_seconds);
  const double cpu_total = process_cpu_seconds() - cpu_start;
  report.stage_cpu_seconds.emplace_back("shade", shade_cpu);
  report.stage_cpu_seconds.emplace_back("write", cpu_total - shade_cpu);
}

RenderReport render(const RenderSettings& settings, Progress& progress) {
  RenderReport report;
  StageTimer timer(report, progress);
  // Every check that can fail does so before the long work, so a typo costs nothing.
  check_outputs(settings.outputs, settings.output.stdout_format);
  check_gl_outputs(settings);
  // Portrait until the mesh is loaded (a turned page has as many pixels).
  Canvas canvas = make_canvas(settings);
  check_image_size(canvas, settings);
  const StagesNeeded needed = stages_needed(settings);

  timer.start("import");
  ShadeOptions shade = settings.shade;  // plus the scene's per-object looks
  const Mesh mesh = load_meshes(settings, shade.objects);
  canvas = make_canvas(settings, mesh);  // a named page without --orientation turns to the drawing
  scale_hatching_to_dpi(shade, canvas.dpi);
  resolve_line_sets(settings.lines.sets, mesh);  // a set naming an object the mesh lacks: refused now, not after the BVH
  report.triangles = mesh.triangle_count();
  report.vertices = mesh.vertex_count();
  // A file camera made for an aspect (glTF aspectRatio, xmag/ymag) gets it, unless a size was asked for.
  if (const FileCamera* file = chosen_file_camera(settings.camera, mesh);
      file && file->aspect > 0 && !settings.size_given && !canvas.page && !settings.camera.pose_given()) {
    canvas.height = std::clamp(int(std::lround(canvas.width / file->aspect)), 1, kMaxImageSide);
    check_image_size(canvas, settings);
  }

  // Topology and the BVH are independent: build them side by side.
  timer.start("topology+bvh");
  std::optional<Topology> topology;
  std::optional<RayScene> scene;
  // Lines alone cast a few thousand visibility rays: Embree's low-quality (Morton) build costs
  // a fifth of the instructions of its default and the rays do not notice (callgrind, 200k
  // triangles: BVH 683 -> 291 M instructions, lines stage unchanged). Shading keeps the default
  // (medium; high built the same BVH here, Embree 3.13).
  const BvhQuality quality = settings.bvh_quality ? *settings.bvh_quality
                             : needed.shading     ? BvhQuality::medium
                                                  : BvhQuality::low;
  tbb::parallel_invoke([&] { topology.emplace(build_topology(mesh)); }, [&] { scene.emplace(mesh, quality); });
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

  if (settings.backend == Backend::gl) {
    if (!settings.lines.sets.empty())
      report.warnings.push_back("--backend gl draws the report's outlines, not exact lines: the line sets are not used");
    timer.start("gl");
    render_with_gl(settings, mesh, *topology, camera, shade, canvas);
    timer.stop();
    progress.finish();
    return report;
  }

  // Curvature is a property of the mesh: computed once, for the curvature lines and for
  // hatching along the form alike.
  const bool hatch_along_form = needed.shading && hatches_along_form(shade);
  std::optional<Curvature> curvature;
  if ((needed.lines && needs_curvature(settings.lines.extract.types)) || hatch_along_form) {
    timer.start("curvature");
    curvature.emplace(compute_curvature(mesh, *topology));
  }

  std::vector<Stroke> strokes;
  if (needed.lines) {
    timer.start("lines");
    strokes = draw_strokes(mesh, *topology, *scene, camera, settings.lines, canvas, normals,
                           curvature ? &*curvature : nullptr, report);
  }

  // Print sizes do not fit in memory whole: shade, composite and write in bands of rows.
  // (An SVG underlay is one embedded PNG of the whole shading: --svg-shading renders whole.)
  // Standard output is one file made in memory: the whole image.
  const bool piped = std::any_of(settings.outputs.begin(), settings.outputs.end(), is_stdout_path);
  // The pixel pass (whole blocks, a palette over all of them, lines on its grid) is made whole too.
  const bool banded = settings.output.band_rows >= 0 && !(settings.output.svg_shading && needed.shading) && !piped &&
                      !(needed.shading && has_pixel_pass(shade));
  if (banded) {
    // The shader's set-up (textures, looks, hatching's smooth faces) has its own stage; the
    // banded writer times shade and write itself.
    std::optional<HatchDirections> directions;
    std::optional<RowShader> shader;
    if (needed.shading) {
      timer.start("shade setup");
      if (hatch_along_form) directions.emplace(hatch_directions(mesh, *topology, *curvature));
      shader.emplace(mesh, *scene, camera, shade, normals, directions ? &*directions : nullptr);
    }
    timer.stop();
    progress.stage("shade+write");
    write_outputs_in_bands(settings, canvas, camera, shader ? &*shader : nullptr, shade, strokes, report, &progress);
    progress.finish();
    return report;
  }

  Image shading;
  std::vector<glm::vec3> palette;
  if (needed.shading) {
    timer.start("shade");
    // Pixel art with a counted palette keeps the lines' colours in it: the outline stays ink.
    if (pixel_grid(settings) > 0 && shade.pixelate.palette.empty()) shade.pixelate.keep_colors = stroke_colors(strokes);
    std::optional<HatchDirections> directions;
    if (hatch_along_form) directions.emplace(hatch_directions(mesh, *topology, *curvature));
    ShadeResult shaded = shade_image_with_stats(mesh, *scene, camera, shade, normals, directions ? &*directions : nullptr);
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
