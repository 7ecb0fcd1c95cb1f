#pragma once
// Scene files and batches: `linework render --scene scene.json [options]`.
//
// A scene file is JSON (comments allowed) holding what one or many renders ask for: meshes
// with transforms and per-object looks, a light, named cameras, line sets and outputs. Every
// `linework render` option is also a scene key (its long name without the dashes: "size",
// "frame-margin" or "frame_margin", ...), at the top level or inside a camera or an output.
// Layers, weakest first: built-in defaults, top-level keys, the camera's keys, the output's
// keys, then the command line, which beats the file everywhere. Relative paths in the file
// resolve against the file's folder.
//
// A batch is every (camera or turntable frame) x (output entry) x (style of the entry): one
// job each, numbered in that order. File names are patterns: {camera}, {frame}, {frame:04d},
// {style}. Jobs are independent, so `--job K --jobs N` renders only the jobs i with
// i % N == K: N machines (a Slurm job array, a Kubernetes indexed Job) share a batch, each
// file written by exactly one of them.
//
// Errors name the file, the line and the key: "scene.json:12: unknown key 'colour' in
// lines[0] (did you mean 'color'?)".
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/pipeline.h"

namespace lw {

// ---- the `linework render` options as data (defined in render.cpp, beside the options) ----

struct RenderOptionInfo {
  std::string name;       // long name without dashes: "size", "frame-margin"
  bool flag = false;      // takes no value on the command line
  bool multiple = false;  // may be given several times (-o)
};
std::vector<RenderOptionInfo> render_options();

// Every option of a CLI11 command, those in its option groups included.
std::vector<const CLI::Option*> command_options(const CLI::App& command);

// `linework render` arguments (mesh files and options, without "render") parsed into settings
// exactly as the command does, without rendering. Throws InputError (CLI11's parse errors
// too), whose message names the option: "--size 12by5: expected WIDTHxHEIGHT ...".
RenderSettings parse_render_arguments(const std::vector<std::string>& arguments);
// The same for options alone, for a caller that brings its own mesh (the Python module):
// settings.meshes and settings.outputs stay empty.
RenderSettings parse_render_options(const std::vector<std::string>& arguments);

// ---- scene files ----

// One render option as the command line would give it: name without dashes, its values
// ("true"/"false" for flags), and where it was set ("scene.json:7", empty: command line).
struct SceneOption {
  std::string name;
  std::vector<std::string> values;
  std::string where;
};

// How some objects look. Looks are layered: the scene's "objects" (by name, any mesh), then
// each mesh's own look and its "objects", then the output's "objects"; the last that names an
// object wins. Unset fields of a mesh's object look fall back to the mesh's own look; all
// others to the job's style and parameters (an object given only a colour takes each job's
// style).
struct SceneLook {
  std::string object;                 // empty: every object of the mesh (the mesh's own look)
  std::optional<ShadeStyle> style;
  std::optional<glm::vec3> color;     // linear RGB
  std::optional<int> levels;          // toon bands
  std::string where;
};

struct SceneCamera {
  std::string name;
  std::vector<SceneOption> options;  // view, azimuth, elevation, eye, target, up, fov, ortho, ...
  std::string where;
};

struct SceneOutput {
  std::vector<std::string> files;    // patterns as written; relative ones go in the scene's folder
                                     // (or BatchOptions::output_dir)
  std::vector<std::string> styles;   // empty: the style the options give; several: one job each
  std::vector<SceneOption> options;  // any render option, for these files only
  std::vector<SceneLook> looks;      // "objects": looks for these files only (by object name)
  std::string where;
};


struct SceneMesh {
  std::filesystem::path file;         // resolved
  glm::dmat4 world_from_file{1.0};    // translate * rotate (X, then Y, then Z) * scale
  std::vector<SceneLook> looks;       // the mesh's own look first, then per object
  std::string where;
};

struct Scene {
  std::filesystem::path file;
  std::vector<SceneMesh> meshes;
  std::vector<SceneOption> options;           // top-level render options
  std::vector<SceneCamera> cameras;           // empty: one camera, "default", from the options
  std::vector<SceneOutput> outputs;           // empty: the command line's -o, or a default
  std::vector<LineSetRequest> line_sets;     // "lines": [...], drawn in order
  std::vector<SceneLook> looks;               // top-level "objects": by name, in every mesh
  int turntable = 0;                          // > 0: frames per camera
  std::string turntable_where;
};

// Parses scene text; `file` names it in errors and anchors relative paths. Throws InputError
// "FILE:LINE: message" for syntax errors, unknown keys (with the nearest known key), wrong
// types and bad option values.
Scene parse_scene(const std::string& text, const std::filesystem::path& file);
Scene read_scene(const std::filesystem::path& file);

// Colours in scene files: "#rrggbb" or [r, g, b] (optionally a 4th alpha), sRGB 0..1;
// returned linear. Throws InputError naming `where`.
glm::vec4 parse_scene_color(const std::string& text, const std::string& where);

// A --line-set value: fields "key=value" separated by ';' (name, types, visibility, qi,
// objects, color, width, dash, taper, depth-width); see the option's --help. Throws InputError
// "--line-set '...': ..." naming the bad field.
LineSetRequest parse_line_set(const std::string& text);

// A set's name when none is given: its types as written ("lines" for all drawn) and its range
// ("visible", "hidden", "all", "qi 1..2"): "contour,border visible".
std::string default_line_set_name(const std::string& types, int qi_min, int qi_max);

// ---- batches ----

struct BatchOptions {
  std::vector<SceneOption> command_line;  // options given on the command line (override all)
  std::vector<std::string> meshes;        // command-line mesh files: replace the scene's
  std::vector<std::string> outputs;       // command-line -o patterns: replace the scene's outputs
  int turntable = 0;                      // > 0: that many azimuths per camera (0: the scene's)
  std::filesystem::path output_dir;       // non-empty: relative output files of the scene go here
};

struct RenderJob {
  std::size_t index = 0;     // position in the batch
  std::string camera;        // camera name
  int frame = 0;             // turntable frame, or the camera's index without a turntable
  std::string style;         // shading style name, "none" for lines only
  RenderSettings settings;   // outputs expanded from the patterns
};

// The jobs of slice `job` of `jobs` (all of them by default), in order, each fully parsed and
// checked (outputs writable, no two jobs of the whole batch writing one file), so a mistake is
// found before any rendering. Jobs outside the slice are counted and their file names checked,
// not built: one slice of 100 cameras x 100,000 frames costs its own jobs.
std::vector<RenderJob> plan_batch(const Scene& scene, const BatchOptions& options, int job = 0, int jobs = 1);

// Job slicing for array schedulers: job i belongs to slice `job` of `jobs` when
// i % jobs == job. Throws InputError unless 0 <= job < jobs.
void check_slice(int job, int jobs);
bool in_slice(std::size_t index, int job, int jobs);

// {camera}, {frame}, {frame:04d} (any width, zero padded), {style}; throws InputError for any
// other {...} or an unmatched brace.
std::string expand_pattern(const std::string& pattern, const std::string& camera, int frame,
                           const std::string& style);

// The turntable's cameras: `frames` azimuths evenly around the vertical axis through the
// mesh's bounding-box centre, starting at the camera's own azimuth, all at one distance (and
// ortho height): the farthest any single frame needs to fit the mesh with the margin. An
// exact camera (eye given) turns its eye about the vertical through its target instead.
std::vector<CameraSettings> turntable_cameras(const CameraSettings& camera, const Mesh& mesh, int width,
                                              int height, int frames);

// Renders the jobs of one slice; a progress bar over the batch on stderr when `progress`, the
// time of every job at the end with `timings`. Returns the number of jobs rendered.
std::size_t run_batch(const std::vector<RenderJob>& jobs, int job, int jobs_total, bool progress,
                      bool timings = false);

// ---- the command line side ----

struct SceneCommandArgs {
  std::string scene;
  int turntable = 0;
  int job = 0, jobs = 1;
  std::string output_dir;
  bool list_jobs = false;
};
// Adds --scene, --turntable, --job, --jobs, --output-dir and --list-jobs to `linework render`.
void add_scene_options(CLI::App& render, SceneCommandArgs& args);
// The scene-file run of `linework render`: every other option given on `render` overrides the
// scene file.
void run_scene_command(const CLI::App& render, const SceneCommandArgs& args);

}  // namespace lw
