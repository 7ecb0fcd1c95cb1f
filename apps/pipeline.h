#pragma once
// The whole render as one function: load, build, frame, extract, resolve, chain, stylize,
// shade, composite, write. RenderSettings is what the command line (or a scene file) asks for.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/camera.h"
#include "geometry/curvature.h"
#include "geometry/import.h"
#include "geometry/ray_scene.h"
#include "geometry/polyline.h"
#include "geometry/topology.h"
#include "shading/composite.h"
#include "shading/image.h"
#include "lines/chain.h"
#include "lines/extract.h"
#include "lines/intersections.h"
#include "lines/plotter.h"
#include "lines/stylize.h"
#include "lines/view_mesh.h"
#include "lines/visibility.h"
#include "shading/page.h"
#include "shading/shade.h"

namespace lw {

class Progress;

struct CameraSettings {
  Projection projection = Projection::perspective;
  double fov_y_degrees = 30.0;
  double ortho_height = 0.0;  // 0: fit to the mesh
  std::string view = "iso";   // named view, used unless azimuth/elevation or eye are given
  std::optional<double> azimuth_degrees, elevation_degrees;
  std::optional<glm::dvec3> eye, target;
  glm::dvec3 up{0.0, 1.0, 0.0};
  double margin = 0.05;       // auto-framing margin per side, fraction of the image
  // Blender-like lens (--focal-length, --sensor): the sensor spans the larger image side
  // (Blender's sensor fit "auto"); replaces fov_y_degrees.
  std::optional<double> focal_length_mm;
  double sensor_mm = 36.0;
  // A camera of the mesh file (glTF): by name (--camera), else the first the file has. What the
  // settings say explicitly overrides it: a pose (view, azimuth, elevation, eye, up vector)
  // replaces its pose, a lens (fov, ortho, focal length) its lens.
  std::string file_camera;
  bool view_given = false, up_given = false, fov_given = false;
  bool pose_given() const { return view_given || up_given || eye || azimuth_degrees || elevation_degrees; }
  bool lens_given() const { return fov_given || projection == Projection::orthographic || focal_length_mm.has_value(); }
};

// A line set as asked for (--line-set, a scene file's "lines"): objects by name, resolved
// against the loaded mesh (resolve_line_sets).
struct LineSetRequest {
  LineSet set;                         // set.objects is filled by resolve_line_sets
  bool types_given = false;            // false: the types --lines draws
  std::vector<std::string> objects;    // object names (Mesh::object_names); empty: every object
  std::string where;                   // for errors: "scene.json:12: lines[1]", "--line-set 'name=a;...'"
};

struct LineSettings {
  bool enabled = true;                 // false: shading only (--lines none)
  // Non-empty: these sets draw the lines (StyleOptions::sets), one SVG layer, PDF group and
  // plotter pen each; apply_line_sets makes extraction and visibility find what they select.
  std::vector<LineSetRequest> sets;
  // Types, crease angle, contours (automatic: smooth ones where the surface is smooth, see
  // ContourMode); cusp bridges (one-edge gaps where a fold of a fine mesh vanishes) for
  // drawing, while tidying is on (chain.join_distance_px > 0).
  ExtractOptions extract{.contours = ContourMode::automatic, .corner_normals = {}, .faceted_faces = {}, .facings = {}, .bridge_contour_cusps = true};
  VisibilityOptions visibility;        // cleanup, QI range
  // Mesh contours of fine meshes fold into overlapping branches 0.7-2 px apart: tidying within
  // 2 px (less than a default line's width) gives the long strokes people and plotters want.
  ChainOptions chain{2.0};
  // Widths, dashes, taper, depth width, curves. Specks shorter than a contour is wide (3 px)
  // read as dots, not lines: scans fray into them at creases and holes.
  StyleOptions style{.min_length_px = 3.0};
  IntersectionOptions intersections;   // the intersection search's work budget
};

// With line sets: the drawn types become those the sets name (with --lines' own for a set that
// names none), and visibility counts QI from 0 up to the largest max a set asks for, so a range
// [1, 1] gets exactly the lines behind one surface. Without sets: unchanged.
void apply_line_sets(LineSettings& lines);
// The sets with their objects' ids in `mesh` (every object of that name, in any file). Throws
// InputError naming the set's place and the objects there are, for a name the mesh lacks.
std::vector<LineSet> resolve_line_sets(const std::vector<LineSetRequest>& requests, const Mesh& mesh);

struct OutputSettings {
  std::string page;                    // "A4", "200x150mm", ...; empty: --size decides
  std::string orientation;             // portrait, landscape or empty
  double dpi = 0;                      // 0: 300 with a page, unset otherwise
  double margin_mm = 0;                // page margin
  int bits = 8;
  bool svg_shading = false;            // embed the shading under the SVG line art
  bool plotter = false;                // plotter-ready SVG (merged, simplified, ordered)
  PlotterOptions plotter_options;
  double pen_width_mm = 0.3;
  std::string command_line;            // for the metadata of SVG and PDF files; empty: none
  // Rasters and PDF are shaded, composited and written this many rows at a time (--band-rows),
  // so memory does not grow with the image. 0: chosen, about 2 million pixels a band
  // (band_rows_for); -1: the whole image at once (as write_outputs; --svg-shading does so too).
  int band_rows = 0;
  std::string stdout_format = "svg";   // the output "-" (standard output): svg, png or pdf
  LineBlend line_blend = LineBlend::srgb;  // how raster line edges mix with the shading
};

// "-" as an output: standard output (OutputSettings::stdout_format), written once every file
// output is complete and renamed into place.
inline bool is_stdout_path(const std::filesystem::path& path) { return path == "-"; }

// "cpu": exact lines over CPU shading; "gl": the report's geometry-shader technique.
enum class Backend { cpu, gl };

// Where one mesh file goes in a scene and how its objects look (scene files, apps/scene.h;
// the command line leaves files where they are). Looks name objects of this file
// (Mesh::object_names, e.g. OBJ `o` groups); an empty name means every object of the file.
struct ObjectLook {
  std::string object;
  ObjectShade shade;    // object_id is set when the meshes are loaded
  std::string where;    // prefix for errors, e.g. "scene.json:14: meshes[0].objects.ball"
  bool any_file = false;  // may be missing from this file if another file has it (scene-wide looks)
};
struct MeshPlacement {
  glm::dmat4 world_from_file{1.0};
  std::vector<ObjectLook> looks;  // later entries win
};

struct RenderSettings {
  std::vector<std::filesystem::path> meshes;
  std::vector<MeshPlacement> placements;  // empty, or one per mesh (same order)
  std::vector<std::filesystem::path> outputs;
  ImportOptions import;
  std::string input_format;            // a mesh "-" (standard input): obj, ply, ...; empty: sniffed
  std::filesystem::path texture;       // overrides the materials' diffuse texture
  int width = 1600, height = 1200;
  // false: width x height are the defaults, and a file camera made for another aspect (glTF
  // aspectRatio, xmag/ymag) sets the height from the width (render()).
  bool size_given = false;
  CameraSettings camera;
  bool shading = true;                 // false: --style none, lines on white paper
  ShadeOptions shade;
  LineSettings lines;
  OutputSettings output;
  Backend backend = Backend::cpu;
  bool quiet = false;
  // The BVH's build quality (--bvh-quality); unset: low for lines alone, medium when shading.
  std::optional<BvhQuality> bvh_quality;
  // Refused above this: width x height (disk and time: rasters and PDF are made in bands, so
  // memory stays a few bands whatever the size), and width x height x samples above 16 times
  // it (time).
  std::uint64_t max_pixels = 600'000'000;  // A0 at 600 dpi is 558 million
};

// What a render did, for --timings and --line-stats; the command decides what to print.
struct RenderReport {
  std::size_t triangles = 0, vertices = 0;
  std::size_t feature_edges = 0, chains = 0;
  VisibilityStats visibility;           // rays cast, visible lengths before and after cleanup
  ShadeStats shading;                   // the primary rays really cast (most samples cast none)
  std::vector<ChainStats> chain_stats;  // per line type and visibility (--line-stats)
  TidyReport tidy;
  std::optional<IntersectionStats> intersections;
  std::optional<ViewMeshStats> view_mesh;  // smooth contours: the view mesh (--timings)
  std::vector<std::pair<std::string, double>> stage_seconds;
  // The process's CPU time in each stage (all threads), same order: on a shared machine wall
  // time depends on the load, CPU time much less, so benchmarks can compare stages by it.
  std::vector<std::pair<std::string, double>> stage_cpu_seconds;
  std::string plotter_summary;
  std::vector<std::string> warnings;    // one line each, e.g. an intersection search cut short
};

// Image size and physical scale: a page fixes both; otherwise --size and --dpi.
struct Canvas {
  int width = 0, height = 0;
  double dpi = 0;          // written into raster metadata; 0 = unset
  double mm_per_px = 25.4 / 96.0;
  std::optional<PageLayout> page;
};
Canvas make_canvas(const RenderSettings& settings);
// The same, where a named page (A4, letter, ...) without --orientation turns to the drawing:
// landscape when the mesh, framed by the settings' camera, is wider than tall. A custom size
// (200x150mm) keeps the order it was written in.
Canvas make_canvas(const RenderSettings& settings, const Mesh& mesh);
// Throws InputError when the canvas, or the canvas times the samples when shading, is over
// settings.max_pixels: before any allocation.
void check_image_size(const Canvas& canvas, const RenderSettings& settings);

// The camera the settings describe for this mesh (auto-framed, named view, orbit angles, or
// exact eye/target/up), or the mesh file's own camera (settings.file_camera; the first of
// mesh.cameras by default) where the settings give no pose or lens of their own. Throws
// InputError when a named file camera is not there.
Camera make_camera(const CameraSettings& settings, const Mesh& mesh, int width, int height);

// The vertical field of view in degrees of a lens of focal_mm on a sensor of sensor_mm that
// spans the image's larger side (Blender's sensor fit "auto"): 50 mm on 36 mm at 1920x1080
// is 39.6 deg across, 22.9 deg up.
double fov_y_from_focal_length(double focal_mm, double sensor_mm, int width, int height);

// Loads every mesh of the settings into one, ids renumbered per file.
Mesh load_meshes(const RenderSettings& settings);
// The same, placing each file by settings.placements and appending their object looks,
// resolved to object ids of the combined mesh, to `object_shades`. Throws InputError for a
// look naming an object its file does not have.
Mesh load_meshes(const RenderSettings& settings, std::vector<ObjectShade>& object_shades);

// Throws InputError for an output whose format is unknown or whose folder does not exist,
// before any work is done; "-" (standard output) takes stdout_format, at most once.
void check_outputs(const std::vector<std::filesystem::path>& outputs, const std::string& stdout_format = "svg");

// The visible (and, if asked, hidden) feature lines as image-space chains.
struct LineDrawing {
  std::vector<FeatureEdge> features;
  VisibilityResult visibility;
  std::vector<Polyline> chains;
  TidyReport tidy;  // what drawing cleanup of the chains did (--join)
  // The intersection-line search, when intersection lines were asked for (--timings).
  std::optional<IntersectionStats> intersections;
  std::vector<std::string> warnings;  // one line each, for the command to print
  // Smooth contours: the view mesh the lines were found on (lines/view_mesh.h), when the
  // smooth contour crossed any face.
  std::optional<ViewMeshStats> view_mesh;
};
// Smooth and automatic contours are drawn on the view mesh for this camera (refine_for_view),
// with its own topology and BVH; corner_normals (#F*3, e.g. the shading's, computed once) are
// interpolated, or, when empty, the mesh's own completed by contour_normals.
// `curvature` is the mesh's (compute_curvature), for the curvature line types; computed for
// this call when they are asked for and it is null.
LineDrawing draw_lines(const Mesh& mesh, const Topology& topology, const RayScene& scene,
                       const Camera& camera, const LineSettings& settings,
                       std::span<const glm::vec3> corner_normals = {}, const Curvature* curvature = nullptr);

// render's two last steps, for callers that keep the drawing in memory (the Python module):
// the lines styled for the canvas (widths scaled by its dpi), their figures into `report`; and
// every one of settings.outputs written from those strokes and the shading (`shaded`: whether
// `shading` holds one), all or none of them.
// corner_normals as for draw_lines (empty: the mesh's own, completed where the lines need them).
std::vector<Stroke> draw_strokes(const Mesh& mesh, const Topology& topology, const RayScene& scene,
                                 const Camera& camera, const LineSettings& settings, const Canvas& canvas,
                                 std::span<const glm::vec3> corner_normals, const Curvature* curvature,
                                 RenderReport& report);
// `camera` goes into the metadata of SVG and PDF files. With the pixel pass (style pixel or
// --pixel-size), raster outputs draw the lines on its block grid in `palette` colours (the
// palette the shading was quantized to, ShadeResult::palette; empty: the strokes' colours).
void write_outputs(const RenderSettings& settings, const Canvas& canvas, const Camera& camera, Image shading,
                   bool shaded, const std::vector<Stroke>& strokes, RenderReport& report,
                   const std::vector<glm::vec3>& palette = {});

// What --plotter's SVG cannot hold of what the settings ask for, one warning each (a pen draws
// one width along polylines, and no image): --taper, --depth-width, --curves, --svg-shading.
std::vector<std::string> plotter_leaves_out(const RenderSettings& settings);

// The pixel pass's block size for these settings (> 1: lines go on its grid), or 0.
int pixel_grid(const RenderSettings& settings);
// The distinct colours (linear RGB) of the strokes, in order, for the palette to keep.
std::vector<glm::vec3> stroke_colors(const std::vector<Stroke>& strokes);

// Rows per band for this canvas and settings: band_rows when given, else about 2 million
// pixels' worth (at least one row); a multiple of the pixel pass's block.
int band_rows_for(const RenderSettings& settings, const ShadeOptions& shade, int width, int height);

// write_outputs, band by band: each band of rows is shaded (by `shader`, null: white paper, or
// by expanding the pixel pass's blocks), added to every PDF, composited with the strokes that
// reach it and appended to every raster, then dropped. The files are those write_outputs makes
// (PNG byte for byte; see composite_strokes_rows for the one-level tolerance on stroke edges).
// `progress` (may be null) hears the share of rows shaded after each band.
void write_outputs_in_bands(const RenderSettings& settings, const Canvas& canvas, const Camera& camera,
                            const RowShader* shader, const ShadeOptions& shade, const std::vector<Stroke>& strokes,
                            RenderReport& report, Progress* progress = nullptr);

RenderReport render(const RenderSettings& settings, Progress& progress);

// The OpenGL path (--backend gl) lives in linework-gl, so that `linework` itself needs no GL,
// EGL, GLFW or X11 library: linework-gl sets it (apps/gl_main.cpp) before running the command.
// Unset, --backend gl is refused.
struct GlBackend {
  Image (*render)(const Mesh& mesh, const Topology& topology, const Camera& camera, const ShadeOptions& shade,
                  bool outlines) = nullptr;
};
GlBackend& gl_backend();

}  // namespace lw
