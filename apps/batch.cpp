// Batches from a scene file: jobs as layered option lists (scene, camera, output, command
// line) parsed by the render command's own parser, turntables at one framing distance, file
// name patterns, slicing for array schedulers, and a progress bar over the batch.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include <tbb/parallel_sort.h>

#include "apps/progress.h"
#include "apps/scene.h"
#include "geometry/error.h"
#include "geometry/math.h"
#include "shading/page.h"

namespace lw {
namespace fs = std::filesystem;

namespace {

// ---- layering ----

// A layer that sets one of these takes the whole group from the layers below: an output that
// says "size" is not also given the scene's "page"; a camera with a "view" drops the scene's
// "azimuth" (which would otherwise turn the view).
const std::map<std::string, std::vector<std::string>>& replaced_below() {
  static const std::map<std::string, std::vector<std::string>> table = {
      {"size", {"width", "height", "page"}},
      {"width", {"size", "height", "page"}},
      {"height", {"size", "width", "page"}},
      {"page", {"size", "width", "height"}},
      {"view", {"azimuth", "elevation", "eye", "target"}},
      {"azimuth", {"eye", "target"}},
      {"elevation", {"eye", "target"}},
      {"eye", {"view", "azimuth", "elevation"}},
  };
  return table;
}

std::vector<SceneOption> merge_layers(const std::vector<const std::vector<SceneOption>*>& layers) {
  std::vector<SceneOption> merged;
  for (const std::vector<SceneOption>* layer : layers) {
    std::set<std::string> replaced;
    for (const SceneOption& option : *layer) {
      replaced.insert(option.name);
      const auto it = replaced_below().find(option.name);
      if (it != replaced_below().end()) replaced.insert(it->second.begin(), it->second.end());
    }
    std::erase_if(merged, [&](const SceneOption& o) { return replaced.count(o.name) > 0; });
    for (const SceneOption& option : *layer) {
      std::erase_if(merged, [&](const SceneOption& o) { return o.name == option.name; });  // last one wins
      merged.push_back(option);
    }
  }
  return merged;
}

std::vector<std::string> to_arguments(const std::vector<SceneOption>& options, const std::vector<fs::path>& meshes) {
  std::vector<std::string> args;
  for (const SceneOption& option : options)
    for (const std::string& value : option.values) args.push_back("--" + option.name + "=" + value);
  args.push_back("--");  // mesh paths after this are never taken for options
  for (const fs::path& mesh : meshes) args.push_back(mesh.string());
  return args;
}

// Which option an error message is about: the longest "--name" it mentions.
const SceneOption* option_named_in(const std::string& message, const std::vector<SceneOption>& options) {
  const SceneOption* found = nullptr;
  for (const SceneOption& option : options) {
    const std::string flag = "--" + option.name;
    for (std::size_t at = message.find(flag); at != std::string::npos; at = message.find(flag, at + 1)) {
      const std::size_t end = at + flag.size();
      const bool whole = end == message.size() || !(std::isalnum(static_cast<unsigned char>(message[end])) || message[end] == '-');
      if (whole && (found == nullptr || option.name.size() > found->name.size())) found = &option;
    }
  }
  return found;
}

RenderSettings parse_job(const std::vector<SceneOption>& options, const std::vector<fs::path>& meshes,
                         const std::string& context) {
  try {
    return parse_render_arguments(to_arguments(options, meshes));
  } catch (const InputError& e) {
    const std::string message = e.what();
    const SceneOption* culprit = option_named_in(message, options);
    if (culprit == nullptr) throw InputError(context + ": " + message);
    if (culprit->where.empty()) throw;  // from the command line: the message says it all
    throw InputError(culprit->where + ": key '" + culprit->name + "': " + message);
  }
}

// ---- what options cannot say: placements, looks, line sets, light ----

ObjectShade object_shade(const RenderSettings& settings, const SceneLook* mesh_look, const SceneLook& look) {
  ObjectShade shade;
  shade.style = look.style ? *look.style : (mesh_look && mesh_look->style) ? *mesh_look->style : settings.shade.style;
  if (look.color)
    shade.color = look.color;
  else if (mesh_look && mesh_look->color)
    shade.color = mesh_look->color;
  shade.toon = settings.shade.toon;
  if (look.levels)
    shade.toon.levels = *look.levels;
  else if (mesh_look && mesh_look->levels)
    shade.toon.levels = *mesh_look->levels;
  shade.gooch = settings.shade.gooch;
  shade.hatch = settings.shade.hatch;
  return shade;
}

void apply_scene(RenderSettings& settings, const Scene& scene, const SceneOutput& output, bool scene_meshes,
                 bool command_line_lines) {
  // Scene-wide and per-output looks name objects of any mesh: each must be in one of them.
  const auto add_named_looks = [&](MeshPlacement& placement, const std::vector<SceneLook>& looks) {
    for (const SceneLook& look : looks)
      placement.looks.push_back({look.object, object_shade(settings, nullptr, look), look.where, true});
  };
  settings.placements.clear();
  const std::size_t mesh_count = scene_meshes ? scene.meshes.size() : settings.meshes.size();
  for (std::size_t i = 0; i < mesh_count; ++i) {
    MeshPlacement placement;
    add_named_looks(placement, scene.looks);
    if (scene_meshes) {
      const SceneMesh& mesh = scene.meshes[i];
      placement.world_from_file = mesh.world_from_file;
      const SceneLook* mesh_look = nullptr;
      for (const SceneLook& look : mesh.looks) {
        if (look.object.empty()) mesh_look = &look;
        placement.looks.push_back({look.object, object_shade(settings, look.object.empty() ? nullptr : mesh_look, look),
                                   look.where, false});
      }
    }
    add_named_looks(placement, output.looks);
    settings.placements.push_back(std::move(placement));
  }
  // --lines or --line-set on the command line replaces the scene's line sets, and so does a
  // "line-set" key (in --line-set's syntax) of the output or camera.
  if (command_line_lines || scene.line_sets.empty() || !settings.lines.sets.empty()) return;
  settings.lines.sets = scene.line_sets;
  apply_line_sets(settings.lines);
}

std::string style_name(const RenderSettings& s) { return s.shading ? shade_style_name(s.shade.style) : "none"; }

// ---- patterns ----

constexpr int kMaxFrameWidth = 20;  // a 64-bit number has 20 digits

// The name two jobs must not share: the normal form of base / name, made cheaply for the
// common case of a name without "." or ".." parts or doubled separators.
// `base_prefix` is base_prefix_of(base), made once per batch.
std::string base_prefix_of(const fs::path& base) {
  std::string prefix = base.lexically_normal().string();
  if (prefix == ".") return {};
  if (!prefix.empty() && prefix.back() != '/') prefix += '/';
  return prefix;
}
std::string file_key(const fs::path& base, const std::string& base_prefix, const std::string& name) {
  const bool plain = !name.empty() && name[0] != '/' && name[0] != '.' && name.find("/.") == std::string::npos &&
                     name.find("//") == std::string::npos && name.back() != '/';
  if (plain) return base_prefix + name;
  const fs::path p(name);
  return (p.is_absolute() || base.empty() ? p : base / p).lexically_normal().string();
}

std::string pad(int value, int width) {
  std::string digits = std::to_string(std::abs(value));
  if (int(digits.size()) < width) digits.insert(0, std::size_t(width) - digits.size(), '0');
  return (value < 0 ? "-" : "") + digits;
}

}  // namespace

std::string expand_pattern(const std::string& pattern, const std::string& camera, int frame, const std::string& style) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] == '}') throw InputError(pattern + ": unmatched '}' in the file name pattern");
    if (pattern[i] != '{') {
      out += pattern[i];
      continue;
    }
    const std::size_t close = pattern.find('}', i);
    if (close == std::string::npos) throw InputError(pattern + ": unmatched '{' in the file name pattern");
    const std::string field = pattern.substr(i + 1, close - i - 1);
    if (field == "camera") {
      out += camera;
    } else if (field == "style") {
      out += style;
    } else if (field == "frame") {
      out += std::to_string(frame);
    } else if (field.rfind("frame:", 0) == 0 && field.size() >= 8 && field[6] == '0' && field.back() == 'd' &&
               std::all_of(field.begin() + 7, field.end() - 1, [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
      // The width is a few digits; {frame:0999999999d} must not build a 1 GB file name.
      const std::string digits = field.substr(7, field.size() - 8);
      const int width = digits.empty() ? 0 : digits.size() > 2 ? kMaxFrameWidth + 1 : std::stoi(digits);
      if (width > kMaxFrameWidth)
        throw InputError(pattern + ": frame width in {" + field + "} is over " + std::to_string(kMaxFrameWidth) +
                         " digits");
      out += pad(frame, width);
    } else {
      throw InputError(pattern + ": unknown field {" + field + "} (use {camera}, {frame}, {frame:04d} or {style})");
    }
    i = close;
  }
  return out;
}

void check_slice(int job, int jobs) {
  if (jobs < 1) throw InputError("--jobs " + std::to_string(jobs) + ": must be at least 1");
  if (job < 0 || job >= jobs)
    throw InputError("--job " + std::to_string(job) + ": must be in 0.." + std::to_string(jobs - 1) + " (with --jobs " +
                     std::to_string(jobs) + ")");
}

bool in_slice(std::size_t index, int job, int jobs) { return index % std::size_t(jobs) == std::size_t(job); }

std::vector<CameraSettings> turntable_cameras(const CameraSettings& camera, const Mesh& mesh, int width, int height,
                                              int frames) {
  LW_CHECK(frames >= 1 && width > 0 && height > 0);
  // The orbit is framed with the settings' own lens (a focal length as its field of view), and
  // every frame keeps it, not a file camera's.
  const double fov = camera.focal_length_mm ? fov_y_from_focal_length(*camera.focal_length_mm, camera.sensor_mm, width, height)
                                            : camera.fov_y_degrees;
  glm::dvec3 pivot = mesh_bounds(mesh).center();
  double azimuth = 0, elevation = 0, distance = 0;
  glm::dvec3 up;
  if (camera.eye) {
    if (camera.target) pivot = *camera.target;
    const glm::dvec3 offset = *camera.eye - pivot;
    distance = glm::length(offset);
    if (!(distance > 0)) throw InputError("--turntable: the eye is at the target");
    azimuth = degrees(std::atan2(offset.x, offset.z));
    elevation = degrees(std::atan2(offset.y, std::hypot(offset.x, offset.z)));
    up = camera.up;
  } else {
    ViewAngles angles = named_view(camera.view);
    if (camera.azimuth_degrees) angles.azimuth_degrees = *camera.azimuth_degrees;
    if (camera.elevation_degrees) angles.elevation_degrees = *camera.elevation_degrees;
    azimuth = angles.azimuth_degrees;
    elevation = angles.elevation_degrees;
  }
  // One distance (and ortho height) for all frames: the largest any frame needs.
  double fitted_distance = 0, ortho_height = 0, depth = 0;
  for (int f = 0; f < frames; ++f) {
    const double a = azimuth + 360.0 * f / frames;
    const glm::dvec3 toward_eye = orbit_direction({a, elevation});
    Camera oriented;
    oriented.fov_y_degrees = fov;
    oriented.width = width;
    oriented.height = height;
    oriented = look_at(pivot + toward_eye, pivot, camera.eye ? up : orbit_up({a, elevation}), oriented);
    const PivotFit fit = fit_about_pivot(mesh.positions, oriented, pivot, camera.margin);
    fitted_distance = std::max(fitted_distance, fit.distance);
    ortho_height = std::max(ortho_height, fit.ortho_height);
    depth = std::max(depth, fit.depth);
  }
  const bool ortho = camera.projection == Projection::orthographic;
  if (!camera.eye) distance = ortho ? depth + 2.0 * std::max(mesh_bounds(mesh).radius(), 1e-30) : fitted_distance;
  std::vector<CameraSettings> cameras;
  for (int f = 0; f < frames; ++f) {
    const double a = azimuth + 360.0 * f / frames;
    CameraSettings c = camera;
    c.eye = pivot + distance * orbit_direction({a, elevation});
    c.target = pivot;
    c.up = camera.eye ? up : orbit_up({a, elevation});
    c.azimuth_degrees.reset();
    c.elevation_degrees.reset();
    c.fov_y_degrees = fov;
    c.fov_given = true;
    c.focal_length_mm.reset();
    if (ortho && camera.ortho_height <= 0) c.ortho_height = ortho_height;
    cameras.push_back(c);
  }
  return cameras;
}

std::vector<RenderJob> plan_batch(const Scene& scene, const BatchOptions& options, int job, int jobs_total) {
  check_slice(job, jobs_total);
  const std::string file = scene.file.string();
  std::vector<SceneCamera> cameras = scene.cameras;
  if (cameras.empty()) cameras.push_back({"default", {}, file});

  const bool scene_meshes = options.meshes.empty();
  std::vector<fs::path> meshes;
  for (const std::string& m : options.meshes) meshes.emplace_back(m);
  if (scene_meshes)
    for (const SceneMesh& m : scene.meshes) meshes.push_back(m.file);
  if (meshes.empty()) throw InputError(file + ": no meshes (add \"meshes\": [\"model.obj\"], or give mesh files)");

  const int turntable = options.turntable > 0 ? options.turntable : scene.turntable;
  const bool command_line_style = std::any_of(options.command_line.begin(), options.command_line.end(),
                                              [](const SceneOption& o) { return o.name == "style"; });
  const bool command_line_lines = std::any_of(options.command_line.begin(), options.command_line.end(),
                                              [](const SceneOption& o) { return o.name == "lines" || o.name == "line-set"; });

  // Outputs: the command line's -o, else the scene's, else one PNG per camera (and frame).
  const fs::path scene_folder = scene.file.parent_path();
  std::vector<SceneOutput> outputs;
  fs::path output_base = scene_folder;
  if (!options.outputs.empty()) {
    outputs.push_back({options.outputs, {}, {}, {}, "command line"});
    output_base.clear();
  } else if (!scene.outputs.empty()) {
    outputs = scene.outputs;
    if (!options.output_dir.empty()) output_base = options.output_dir;
  } else {
    std::string pattern = scene.file.stem().string();
    if (cameras.size() > 1) pattern += "-{camera}";
    if (turntable > 0) pattern += "-{frame:04d}";
    outputs.push_back({{pattern + ".png"}, {}, {}, {}, file});
    output_base = options.output_dir;
  }

  // Job numbers follow (camera, frame, output, style): with F frames per camera and T
  // (output, style) pairs per frame, job = (camera * F + frame) * T + pair. So a slice is
  // planned without building the others: every (camera, output, style) is parsed once (its
  // style names the files), but only the slice's jobs are made; for the rest only a hash of
  // each file name is kept, for the check that no two jobs write one file.
  const std::size_t frames = turntable > 0 ? std::size_t(turntable) : 1;
  std::vector<std::size_t> pair_offset;  // first pair number of each output entry
  std::size_t pairs = 0;
  const auto styles_of = [&](const SceneOutput& output) {
    return output.styles.empty() || command_line_style ? std::vector<std::string>{""} : output.styles;
  };
  for (const SceneOutput& output : outputs) {
    pair_offset.push_back(pairs);
    pairs += styles_of(output).size();
  }
  struct NamedFile {
    std::size_t hash, job;
    bool operator<(const NamedFile& o) const { return std::tie(hash, job) < std::tie(o.hash, o.job); }
  };
  std::vector<NamedFile> names;
  std::size_t files_per_frame = 0;
  for (const SceneOutput& output : outputs) files_per_frame += output.files.size() * styles_of(output).size();
  names.reserve(cameras.size() * frames * files_per_frame);
  const std::string base_prefix = base_prefix_of(output_base);
  std::vector<RenderJob> jobs;
  std::optional<Mesh> framing_mesh;  // loaded once, only for turntables
  const auto expand_outputs = [&](const SceneOutput& output, const std::string& camera, int frame,
                                  const std::string& style) {
    std::vector<fs::path> files;
    for (const std::string& pattern : output.files) {
      const fs::path expanded = expand_pattern(pattern, camera, frame, style);
      files.push_back(expanded.is_absolute() || output_base.empty() ? expanded : output_base / expanded);
    }
    return files;
  };
  for (std::size_t ci = 0; ci < cameras.size(); ++ci)
    for (std::size_t oi = 0; oi < outputs.size(); ++oi) {
      const SceneOutput& output = outputs[oi];
      const std::vector<std::string> styles = styles_of(output);
      for (std::size_t si = 0; si < styles.size(); ++si) {
        std::vector<SceneOption> style_layer;
        if (!styles[si].empty()) style_layer.push_back({"style", {styles[si]}, output.where});
        const std::vector<SceneOption> merged =
            merge_layers({&scene.options, &cameras[ci].options, &output.options, &style_layer, &options.command_line});
        RenderSettings settings = parse_job(merged, meshes, cameras[ci].where + ": camera '" + cameras[ci].name + "'");
        apply_scene(settings, scene, output, scene_meshes, command_line_lines);
        const std::string style = style_name(settings);
        std::vector<CameraSettings> views;
        for (std::size_t f = 0; f < frames; ++f) {
          const std::size_t index = (ci * frames + f) * pairs + pair_offset[oi] + si;
          const int frame = turntable > 0 ? int(f) : int(ci);
          // 10^7 of these for a big batch: strings only, no paths.
          for (const std::string& pattern : output.files)
            names.push_back(
                {std::hash<std::string>{}(file_key(output_base, base_prefix, expand_pattern(pattern, cameras[ci].name, frame, style))),
                 index});
          if (!in_slice(index, job, jobs_total)) continue;
          const std::vector<fs::path> files = expand_outputs(output, cameras[ci].name, frame, style);
          if (views.empty()) {
            views = {settings.camera};
            if (turntable > 0) {
              if (!framing_mesh) framing_mesh = load_meshes(settings);
              const Canvas canvas = make_canvas(settings);
              views = turntable_cameras(settings.camera, *framing_mesh, canvas.width, canvas.height, turntable);
            }
          }
          RenderJob& made = jobs.emplace_back();
          made.index = index;
          made.camera = cameras[ci].name;
          made.frame = frame;
          made.style = style;
          made.settings = settings;
          made.settings.camera = views[f];
          made.settings.outputs = files;
        }
      }
    }
  std::sort(jobs.begin(), jobs.end(), [](const RenderJob& a, const RenderJob& b) { return a.index < b.index; });
  for (const RenderJob& made : jobs) check_outputs(made.settings.outputs);

  // Equal hashes are rare; only for those are the names made again and compared.
  tbb::parallel_sort(names.begin(), names.end());
  const auto files_of_job = [&](std::size_t index) {
    const std::size_t pair = index % pairs, f = (index / pairs) % frames, ci = index / pairs / frames;
    const std::size_t oi = std::size_t(std::upper_bound(pair_offset.begin(), pair_offset.end(), pair) - pair_offset.begin()) - 1;
    std::vector<SceneOption> style_layer;
    const std::vector<std::string> styles = styles_of(outputs[oi]);
    if (!styles[pair - pair_offset[oi]].empty()) style_layer.push_back({"style", {styles[pair - pair_offset[oi]]}, ""});
    const std::vector<SceneOption> merged = merge_layers(
        {&scene.options, &cameras[ci].options, &outputs[oi].options, &style_layer, &options.command_line});
    const RenderSettings settings = parse_job(merged, meshes, cameras[ci].where);
    std::vector<std::string> keys;
    for (const std::string& pattern : outputs[oi].files)
      keys.push_back(file_key(output_base, base_prefix, expand_pattern(pattern, cameras[ci].name, turntable > 0 ? int(f) : int(ci),
                                                          style_name(settings))));
    return keys;
  };
  for (std::size_t i = 1; i < names.size(); ++i) {
    if (names[i].hash != names[i - 1].hash) continue;
    const std::size_t a = names[i - 1].job, b = names[i].job;
    const std::vector<std::string> first = files_of_job(a), second = files_of_job(b);
    for (std::size_t x = 0; x < first.size(); ++x)
      for (std::size_t y = 0; y < second.size(); ++y)
        if ((a != b || x < y) && first[x] == second[y])
          throw InputError(file + ": jobs " + std::to_string(a) + " and " + std::to_string(b) + " would both write " +
                           first[x] + " (put {camera}, {frame} or {style} in the file name)");
  }
  return jobs;
}

namespace {

// One line on stderr over the whole batch, redrawn as jobs start and finish.
class BatchProgress {
 public:
  BatchProgress(bool enabled, std::size_t total)
      : enabled_(enabled && total > 0), total_(total), start_(std::chrono::steady_clock::now()) {}
  ~BatchProgress() { finish(); }
  void draw(std::size_t done, const std::string& label) {
    if (!enabled_) return;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    constexpr int kWidth = 24;
    const int filled = int(double(kWidth) * double(done) / double(total_));
    std::string bar = std::string(std::size_t(filled), '#') + std::string(std::size_t(kWidth - filled), '.');
    char eta[48] = "";
    if (done > 0 && done < total_)
      std::snprintf(eta, sizeof eta, ", ~%.0f s left", seconds / double(done) * double(total_ - done));
    std::fprintf(stderr, "\r\033[Klinework: [%s] %zu/%zu  %s  (%.1f s%s)", bar.c_str(), done, total_, label.c_str(),
                 seconds, eta);
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (enabled_ && drawn_) std::fprintf(stderr, "\r\033[K");
    drawn_ = false;
  }

 private:
  bool enabled_;
  bool drawn_ = false;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_;
};

std::string job_label(const RenderJob& job) {
  return job.camera + " #" + std::to_string(job.frame) + " " + job.style;
}

}  // namespace

std::size_t run_batch(const std::vector<RenderJob>& jobs, int job, int jobs_total, bool progress, bool timings) {
  check_slice(job, jobs_total);
  std::vector<const RenderJob*> mine;
  for (const RenderJob& j : jobs)
    if (in_slice(j.index, job, jobs_total)) mine.push_back(&j);
  BatchProgress bar(progress, mine.size());
  std::vector<std::string> times;
  double total = 0;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    bar.draw(i, job_label(*mine[i]));
    Progress silent(false);  // the batch bar speaks for the job
    const RenderReport report = render(mine[i]->settings, silent);
    for (const std::string& warning : report.warnings) std::fprintf(stderr, "linework: warning: %s\n", warning.c_str());
    bar.draw(i + 1, job_label(*mine[i]));
    double seconds = 0;
    for (const auto& stage : report.stage_seconds) seconds += stage.second;
    total += seconds;
    char line[256];
    std::snprintf(line, sizeof line, "job %-4zu %-28s %8.3f s", mine[i]->index, job_label(*mine[i]).c_str(), seconds);
    times.push_back(line);
  }
  bar.finish();
  if (timings) {
    for (const std::string& line : times) std::fprintf(stderr, "%s\n", line.c_str());
    std::fprintf(stderr, "%zu jobs %32.3f s\n", mine.size(), total);
  }
  return mine.size();
}

std::vector<const CLI::Option*> command_options(const CLI::App& command) {
  std::vector<const CLI::Option*> options = command.get_options();
  // Option groups are nameless subcommands holding their own options.
  for (const CLI::App* group : command.get_subcommands([](const CLI::App* sub) { return sub->get_name().empty(); })) {
    const std::vector<const CLI::Option*> inner = command_options(*group);
    options.insert(options.end(), inner.begin(), inner.end());
  }
  return options;
}

void add_scene_options(CLI::App& render, SceneCommandArgs& a) {
  auto* group = render.add_option_group("Scenes and batches", "A scene file holds meshes, cameras, lights, line sets and outputs");
  auto* scene = group->add_option("--scene", a.scene,
                                  "Scene file (JSON) to render; options given here override it, mesh files and -o "
                                  "replace its meshes and outputs")
                    ->check(CLI::ExistingFile);
  group->add_option("--turntable", a.turntable,
                    "Render N azimuths evenly around each camera's view, all at one framing distance")
      ->check(CLI::Range(1, 100000))
      ->needs(scene);
  group->add_option("--job", a.job, "Render only the batch jobs i with i % JOBS == JOB (0-based; e.g. $SLURM_ARRAY_TASK_ID)")
      ->check(CLI::NonNegativeNumber)
      ->needs(scene);
  group->add_option("--jobs", a.jobs, "Number of slices the batch is split into (default 1)")
      ->check(CLI::PositiveNumber)
      ->needs(scene);
  group->add_option("--output-dir", a.output_dir,
                    "Write the scene's relative output files here instead of beside the scene file (created)")
      ->needs(scene);
  group->add_flag("--list-jobs", a.list_jobs, "Print this slice's jobs (index, camera, frame, style, files) and exit")
      ->needs(scene);
}

void run_scene_command(const CLI::App& render, const SceneCommandArgs& args) {
  check_slice(args.job, args.jobs);
  const Scene scene = read_scene(args.scene);
  BatchOptions batch;
  batch.turntable = args.turntable;
  batch.output_dir = args.output_dir;
  bool quiet = false, timings = false;
  static const std::set<std::string> kSceneOnly = {"help", "scene", "turntable", "job", "jobs", "output-dir", "list-jobs", "confine"};
  for (const CLI::Option* option : command_options(render)) {
    if (option->count() == 0) continue;
    if (option->get_positional()) {
      batch.meshes.insert(batch.meshes.end(), option->results().begin(), option->results().end());
      continue;
    }
    const std::string name = option->get_lnames().empty() ? option->get_name() : option->get_lnames()[0];
    if (kSceneOnly.count(name)) continue;
    if (name == "output") {
      batch.outputs = option->results();
      continue;
    }
    if (name == "quiet") quiet = option->as<bool>();
    if (name == "timings") timings = option->as<bool>();
    batch.command_line.push_back({name, option->results(), ""});
  }
  if (!batch.output_dir.empty()) fs::create_directories(batch.output_dir);
  const std::vector<RenderJob> jobs = plan_batch(scene, batch, args.job, args.jobs);
  if (args.list_jobs) {
    for (const RenderJob& job : jobs) {
      if (!in_slice(job.index, args.job, args.jobs)) continue;
      std::printf("%zu\t%s\t%d\t%s\t", job.index, job.camera.c_str(), job.frame, job.style.c_str());
      for (std::size_t i = 0; i < job.settings.outputs.size(); ++i)
        std::printf("%s%s", i ? " " : "", job.settings.outputs[i].string().c_str());
      std::printf("\n");
    }
    return;
  }
  run_batch(jobs, args.job, args.jobs, !quiet && stderr_is_terminal(), timings);
}

}  // namespace lw
