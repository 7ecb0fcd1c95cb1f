// `linework bench`: the whole command as a user feels it (separate processes, wall time and
// peak memory) and stage by stage (in process), on generated meshes of growing size and on
// any meshes given. Medians of several runs, with the spread, because the machine is shared.
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <fstream>

#include "apps/commands.h"
#include "apps/pipeline.h"
#include "apps/progress.h"
#include "geometry/error.h"
#include "geometry/export.h"
#include "geometry/primitives.h"
#include "lines/line_types.h"

extern char** environ;

namespace lw {
namespace fs = std::filesystem;

namespace {

struct BenchArgs {
  std::vector<std::uint64_t> sizes{10'000, 100'000, 1'000'000};
  std::vector<std::string> meshes;
  int runs = 5;
  std::string image = "2048x2048";
  int samples = 4;  // per pixel, for the toon renders
  std::string work_dir;
  std::string json;
  std::vector<int> pixel_sweep;  // square image sides for the time-against-pixels sweep
  std::vector<std::string> pages;  // print rows: toon + lines at --print-dpi, PNG and PDF
  double print_dpi = 600;
};

struct Spread {
  double median = 0, min = 0, max = 0;
};

Spread spread(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {median, v.front(), v.back()};
}

struct ProcessRun {
  double seconds = 0;
  double peak_mb = 0;
  int exit_code = -1;
};

// Runs this same executable with the arguments; wall time and the child's peak memory.
ProcessRun run_self(const std::vector<std::string>& args) {
  std::vector<std::string> argv_strings = {"/proc/self/exe"};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) throw InputError("bench: cannot find its own executable");
  self[n] = 0;
  const auto start = std::chrono::steady_clock::now();
  pid_t pid;
  const int spawned = ::posix_spawn(&pid, self, nullptr, nullptr, argv.data(), environ);
  if (spawned != 0) throw InputError("bench: cannot start a render process");
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  ProcessRun run;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.peak_mb = double(usage.ru_maxrss) / 1024.0;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

// What one render process reported in its --timings-json file.
struct ProcessTimings {
  std::vector<std::pair<std::string, double>> stages;
  std::vector<std::pair<std::string, double>> stages_cpu;  // CPU seconds, all threads
  double visibility_rays = 0, primary_rays = 0;
  std::size_t triangles = 0;
};

// A stage's seconds (0 when the run had no such stage).
double stage_of(const std::vector<std::pair<std::string, double>>& stages, const std::string& name) {
  double seconds = 0.0;
  for (const auto& [stage, t] : stages)
    if (stage == name) seconds += t;
  return seconds;
}

ProcessTimings read_timings(const fs::path& path) {
  ProcessTimings t;
  std::ifstream in(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
    for (const nlohmann::json& stage : j.at("stages"))
    {
      t.stages.emplace_back(stage.at("name").get<std::string>(), stage.at("seconds").get<double>());
      t.stages_cpu.emplace_back(stage.at("name").get<std::string>(), stage.value("cpu_seconds", 0.0));
    }
    t.triangles = j.at("triangles").get<std::size_t>();
    t.visibility_rays = j.at("rays").at("visibility").get<double>();
    t.primary_rays = j.at("rays").at("primary").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": bench: the render's --timings-json is not as expected: " + e.what());
  }
  return t;
}

struct CaseResult {
  std::string name;
  std::size_t triangles = 0;
  Spread lines_svg, toon_png, peak_mb;
  std::map<std::string, Spread> stages;  // in-process, lines + toon, one run's stages
  int samples_per_pixel = 0;
  double primary_rays_per_s = 0, visibility_rays_per_s = 0;
  // The lines stage of the SVG run with the default contours (auto: smooth where the surface
  // is) and with --contours mesh, so the cost of smooth contours shows; and their CPU times,
  // which a shared machine's load changes much less.
  Spread lines_stage_auto, lines_stage_mesh, lines_cpu_auto, lines_cpu_mesh;
};

std::string fmt(const Spread& s, const char* unit = "s") {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%.3f %s (%.3f-%.3f)", s.median, unit, s.min, s.max);
  return buffer;
}

CaseResult bench_mesh(const std::string& name, const fs::path& mesh_path, const BenchArgs& args, const fs::path& dir) {
  CaseResult result;
  result.name = name;
  const fs::path svg = dir / "bench-out.svg", png = dir / "bench-out.png";
  const std::vector<std::string> lines_cmd = {"render", mesh_path.string(), "--style", "none", "--lines",
                                              "contour,crease,border", "--size", args.image, "-o", svg.string(), "--quiet"};
  const fs::path timings_path = dir / "bench-timings.json";
  const std::vector<std::string> toon_timed = {"render", mesh_path.string(), "--style", "toon", "--samples",
                                               std::to_string(args.samples), "--lines", "contour,crease,border",
                                               "--size", args.image, "-o", png.string(), "--quiet",
                                               "--timings-json", timings_path.string()};
  std::vector<double> lines_s, toon_s, peak, stage_auto, stage_mesh;
  // The lines stage alone, with the default contours and with --contours mesh.
  std::vector<std::string> auto_timed = lines_cmd, mesh_timed = lines_cmd;
  auto_timed.insert(auto_timed.end(), {"--timings-json", timings_path.string()});
  mesh_timed.insert(mesh_timed.end(), {"--contours", "mesh", "--timings-json", timings_path.string()});
  std::vector<double> cpu_auto, cpu_mesh;
  auto lines_stage = [&](const std::vector<std::string>& cmd, std::vector<double>& cpu) {
    if (run_self(cmd).exit_code != 0) throw InputError(mesh_path.string() + ": bench: the render failed");
    const ProcessTimings timings = read_timings(timings_path);
    cpu.push_back(stage_of(timings.stages_cpu, "lines"));
    return stage_of(timings.stages, "lines");
  };
  // Stages and rays come from the toon processes themselves (--timings-json), so they add up to
  // what the whole command costs, huge pages and all.
  std::map<std::string, std::vector<double>> stage_runs;
  double primary = 0, visibility = 0, shade_s = 0, lines_stage_s = 0;
  for (int r = 0; r < args.runs; ++r) {
    stage_auto.push_back(lines_stage(auto_timed, cpu_auto));
    stage_mesh.push_back(lines_stage(mesh_timed, cpu_mesh));
    const ProcessRun a = run_self(lines_cmd);
    const ProcessRun b = run_self(toon_timed);
    if (a.exit_code != 0 || b.exit_code != 0) throw InputError(mesh_path.string() + ": bench: the render failed");
    lines_s.push_back(a.seconds);
    toon_s.push_back(b.seconds);
    peak.push_back(std::max(a.peak_mb, b.peak_mb));
    const ProcessTimings timings = read_timings(timings_path);
    for (const auto& [stage, seconds] : timings.stages) {
      stage_runs[stage].push_back(seconds);
      if (stage == "shade") shade_s += seconds;
      if (stage == "lines") lines_stage_s += seconds;
    }
    result.triangles = timings.triangles;
    primary += timings.primary_rays;
    visibility += timings.visibility_rays;
  }
  result.lines_svg = spread(lines_s);
  result.lines_stage_auto = spread(stage_auto);
  result.lines_stage_mesh = spread(stage_mesh);
  result.lines_cpu_auto = spread(cpu_auto);
  result.lines_cpu_mesh = spread(cpu_mesh);
  result.toon_png = spread(toon_s);
  result.peak_mb = spread(peak);
  for (auto& [stage, runs] : stage_runs) result.stages[stage] = spread(runs);
  result.samples_per_pixel = args.samples;
  result.primary_rays_per_s = shade_s > 0 ? primary / shade_s : 0;
  result.visibility_rays_per_s = lines_stage_s > 0 ? visibility / lines_stage_s : 0;
  fs::remove(timings_path);
  fs::remove(svg);
  fs::remove(png);
  return result;
}

void print_result(const CaseResult& r) {
  std::printf("%-28s %9zu tris  lines->SVG %s  toon %dspp->PNG %s  peak %.0f MB\n", r.name.c_str(), r.triangles,
              fmt(r.lines_svg).c_str(), r.samples_per_pixel, fmt(r.toon_png).c_str(), r.peak_mb.max);
  std::printf("%-28s stages (median s):", "");
  for (const auto& [stage, s] : r.stages) std::printf(" %s %.3f", stage.c_str(), s.median);
  std::printf("\n%-28s primary rays %.1f M/s, visibility rays %.2f M/s\n", "", r.primary_rays_per_s / 1e6,
              r.visibility_rays_per_s / 1e6);
  const double extra = r.lines_stage_mesh.median > 0 ? 100.0 * (r.lines_stage_auto.median / r.lines_stage_mesh.median - 1.0) : 0.0;
  std::printf("%-28s lines stage: contours auto %s, mesh %s (%+.0f%%)\n", "", fmt(r.lines_stage_auto).c_str(),
              fmt(r.lines_stage_mesh).c_str(), extra);
  const double extra_cpu = r.lines_cpu_mesh.median > 0 ? 100.0 * (r.lines_cpu_auto.median / r.lines_cpu_mesh.median - 1.0) : 0.0;
  std::printf("%-28s lines stage CPU: contours auto %s, mesh %s (%+.0f%%)\n", "", fmt(r.lines_cpu_auto).c_str(),
              fmt(r.lines_cpu_mesh).c_str(), extra_cpu);
  std::fflush(stdout);
}

nlohmann::json to_json(const CaseResult& r) {
  auto s = [](const Spread& x) { return nlohmann::json{{"median", x.median}, {"min", x.min}, {"max", x.max}}; };
  nlohmann::json stages;
  for (const auto& [stage, x] : r.stages) stages[stage] = s(x);
  return {{"name", r.name},           {"triangles", r.triangles},     {"lines_svg_seconds", s(r.lines_svg)},
          {"lines_stage_auto_seconds", s(r.lines_stage_auto)}, {"lines_stage_mesh_seconds", s(r.lines_stage_mesh)},
          {"lines_stage_auto_cpu_seconds", s(r.lines_cpu_auto)}, {"lines_stage_mesh_cpu_seconds", s(r.lines_cpu_mesh)},
          {"toon_png_seconds", s(r.toon_png)}, {"peak_mb", s(r.peak_mb)}, {"stages_seconds", stages},
          {"samples_per_pixel", r.samples_per_pixel},
          {"primary_rays_per_second", r.primary_rays_per_s}, {"visibility_rays_per_second", r.visibility_rays_per_s}};
}

// Curvature (once per mesh) and what suggestive contours and apparent ridges add to the lines
// stage: the lines command without them, with suggestive contours, with apparent ridges, stages
// from --timings, medians of the runs. Against two drawings: contours, creases and borders alone
// (the strict base), and the default line types (intersections too), which a user who adds
// suggestive contours to the default drawing gets.
struct CurvatureResult {
  Spread curvature, lines, lines_suggestive, lines_apparent;
  Spread curvature_cpu, lines_cpu, lines_suggestive_cpu, lines_apparent_cpu;  // CPU seconds, all threads
  Spread default_lines, default_suggestive, default_lines_cpu, default_suggestive_cpu;
};

// The set as --lines spells it ("contour,border,ridge,valley,intersection").
std::string line_types_argument(LineTypeSet types) {
  std::string out;
  for (int t = 0; t < kLineTypeCount; ++t)
    if (types.has(LineType(t))) out += (out.empty() ? "" : ",") + std::string(line_type_name(LineType(t)));
  return out;
}

CurvatureResult bench_curvature(const fs::path& mesh_path, const BenchArgs& args, const fs::path& dir) {
  const fs::path svg = dir / "bench-curv.svg", timings_path = dir / "bench-curv-timings.json";
  const auto command = [&](const std::string& lines) {
    return std::vector<std::string>{"render", mesh_path.string(), "--style", "none", "--lines",    lines,
                                    "--size", args.image,         "-o",      svg.string(), "--quiet", "--timings-json",
                                    timings_path.string()};
  };
  std::vector<double> curvature, lines, lines_suggestive, lines_apparent, curvature_cpu, lines_cpu,
      lines_suggestive_cpu, lines_apparent_cpu, default_lines, default_suggestive, default_lines_cpu,
      default_suggestive_cpu;
  for (int r = 0; r < args.runs; ++r) {
    if (run_self(command("contour,crease,border")).exit_code != 0)
      throw InputError(mesh_path.string() + ": bench: the render failed");
    const ProcessTimings plain = read_timings(timings_path);
    lines.push_back(stage_of(plain.stages, "lines"));
    lines_cpu.push_back(stage_of(plain.stages_cpu, "lines"));
    if (run_self(command("contour,crease,border,suggestive")).exit_code != 0)
      throw InputError(mesh_path.string() + ": bench: the render failed");
    const ProcessTimings t = read_timings(timings_path);
    curvature.push_back(stage_of(t.stages, "curvature"));
    lines_suggestive.push_back(stage_of(t.stages, "lines"));
    curvature_cpu.push_back(stage_of(t.stages_cpu, "curvature"));
    lines_suggestive_cpu.push_back(stage_of(t.stages_cpu, "lines"));
    if (run_self(command("contour,crease,border,apparent-ridge")).exit_code != 0)
      throw InputError(mesh_path.string() + ": bench: the render failed");
    const ProcessTimings a = read_timings(timings_path);
    lines_apparent.push_back(stage_of(a.stages, "lines"));
    lines_apparent_cpu.push_back(stage_of(a.stages_cpu, "lines"));
    const std::string defaults = line_types_argument(default_line_types());
    for (const bool suggestive : {false, true}) {
      if (run_self(command(suggestive ? defaults + ",suggestive" : defaults)).exit_code != 0)
        throw InputError(mesh_path.string() + ": bench: the render failed");
      const ProcessTimings d = read_timings(timings_path);
      (suggestive ? default_suggestive : default_lines).push_back(stage_of(d.stages, "lines"));
      (suggestive ? default_suggestive_cpu : default_lines_cpu).push_back(stage_of(d.stages_cpu, "lines"));
    }
  }
  fs::remove(svg);
  fs::remove(timings_path);
  return {spread(curvature),     spread(lines),     spread(lines_suggestive),     spread(lines_apparent),
          spread(curvature_cpu), spread(lines_cpu), spread(lines_suggestive_cpu), spread(lines_apparent_cpu),
          spread(default_lines), spread(default_suggestive), spread(default_lines_cpu), spread(default_suggestive_cpu)};
}

void print_curvature(const std::string& name, const CurvatureResult& r) {
  const auto added = [](const Spread& with, const Spread& without) {
    return without.median > 0 ? 100.0 * (with.median / without.median - 1.0) : 0.0;
  };
  std::printf("%-28s curvature %s  lines %s, with suggestive contours %s (%+.0f%%), with apparent ridges %s (%+.0f%%)\n",
              name.c_str(), fmt(r.curvature).c_str(), fmt(r.lines).c_str(), fmt(r.lines_suggestive).c_str(),
              added(r.lines_suggestive, r.lines), fmt(r.lines_apparent).c_str(), added(r.lines_apparent, r.lines));
  std::printf("%-28s CPU: curvature %s  lines %s, with suggestive contours %s (%+.0f%%), with apparent ridges %s (%+.0f%%)\n",
              "", fmt(r.curvature_cpu).c_str(), fmt(r.lines_cpu).c_str(), fmt(r.lines_suggestive_cpu).c_str(),
              added(r.lines_suggestive_cpu, r.lines_cpu), fmt(r.lines_apparent_cpu).c_str(),
              added(r.lines_apparent_cpu, r.lines_cpu));
  std::printf("%-28s default lines (intersections too) %s, with suggestive contours %s (%+.0f%%); CPU %s and %s (%+.0f%%)\n",
              "", fmt(r.default_lines).c_str(), fmt(r.default_suggestive).c_str(),
              added(r.default_suggestive, r.default_lines), fmt(r.default_lines_cpu).c_str(),
              fmt(r.default_suggestive_cpu).c_str(), added(r.default_suggestive_cpu, r.default_lines_cpu));
  std::fflush(stdout);
}

// What line sets cost the lines stage: the lines command without sets, and with one set that
// selects the mesh's one object (objects are then carried through chaining, which splits
// chains where the object changes). Both draw the same lines; CPU seconds, medians of the runs.
struct LineSetsResult {
  Spread plain_cpu, object_set_cpu;
};

LineSetsResult bench_line_sets(const fs::path& mesh_path, const BenchArgs& args, const fs::path& dir) {
  const fs::path svg = dir / "bench-sets.svg", timings_path = dir / "bench-sets-timings.json";
  std::vector<std::string> plain = {"render", mesh_path.string(), "--style", "none", "--lines", "contour,crease,border",
                                    "--size", args.image, "-o", svg.string(), "--quiet", "--timings-json",
                                    timings_path.string()};
  std::vector<std::string> with_set = plain;
  // A PLY file's one object is named after the file.
  with_set.insert(with_set.end(), {"--line-set", "name=object;objects=" + mesh_path.stem().string()});
  std::vector<double> plain_cpu, set_cpu;
  const auto lines_cpu = [&](const std::vector<std::string>& cmd, std::vector<double>& out) {
    if (run_self(cmd).exit_code != 0) throw InputError(mesh_path.string() + ": bench: the render failed");
    out.push_back(stage_of(read_timings(timings_path).stages_cpu, "lines"));
  };
  for (int r = 0; r < args.runs; ++r) {
    lines_cpu(plain, plain_cpu);
    lines_cpu(with_set, set_cpu);
  }
  fs::remove(svg);
  fs::remove(timings_path);
  return {spread(plain_cpu), spread(set_cpu)};
}

// Time against pixels: the whole toon command on one mesh at growing square image sizes.
nlohmann::json sweep_pixels(const fs::path& mesh_path, const BenchArgs& args, const fs::path& dir) {
  nlohmann::json rows = nlohmann::json::array();
  const fs::path png = dir / "bench-sweep.png";
  for (const int side : args.pixel_sweep) {
    const std::string size = std::to_string(side) + "x" + std::to_string(side);
    const std::vector<std::string> cmd = {"render", mesh_path.string(), "--style", "toon", "--samples",
                                          std::to_string(args.samples),
                                          "--lines", "contour,crease,border", "--size", size, "-o", png.string(),
                                          "--quiet"};
    std::vector<double> seconds;
    for (int r = 0; r < args.runs; ++r) {
      const ProcessRun run = run_self(cmd);
      if (run.exit_code != 0) throw InputError(mesh_path.string() + ": bench: the render failed");
      seconds.push_back(run.seconds);
    }
    const Spread t = spread(seconds);
    std::printf("%-28s %9s  toon %dspp->PNG %s  %.1f ns per pixel\n", mesh_path.filename().string().c_str(),
                size.c_str(), args.samples, fmt(t).c_str(), 1e9 * t.median / (double(side) * side));
    std::fflush(stdout);
    rows.push_back({{"kind", "pixel_sweep"}, {"name", mesh_path.filename().string()}, {"side", side},
                    {"toon_png_seconds", {{"median", t.median}, {"min", t.min}, {"max", t.max}}}});
  }
  fs::remove(png);
  return rows;
}

// Growth against the 1M-triangle case (or the smallest of at least 1M): time and peak memory
// per triangle, as a percentage of linear (100% = linear; 120% = 20% worse than linear).
nlohmann::json report_growth(const std::vector<CaseResult>& results) {
  nlohmann::json rows = nlohmann::json::array();
  for (const char* format : {".obj", ".ply"}) {
    const CaseResult* base = nullptr;
    for (const CaseResult& r : results)
      if (r.name.ends_with(format) && r.triangles >= 1'000'000 && (!base || r.triangles < base->triangles)) base = &r;
    if (!base) continue;
    for (const CaseResult& r : results) {
      if (!r.name.ends_with(format) || r.triangles <= base->triangles) continue;
      const double n = double(r.triangles) / double(base->triangles);
      const auto percent = [&](double now, double then) { return then > 0 ? 100.0 * now / then / n : 0.0; };
      const double lines = percent(r.lines_svg.median, base->lines_svg.median);
      const double toon = percent(r.toon_png.median, base->toon_png.median);
      const double peak = percent(r.peak_mb.max, base->peak_mb.max);
      std::printf("%-28s growth against %s (x%.1f triangles): lines->SVG x%.2f (%.0f%% of linear), toon x%.2f "
                  "(%.0f%%), peak x%.2f (%.0f%%)\n",
                  r.name.c_str(), base->name.c_str(), n, r.lines_svg.median / base->lines_svg.median, lines,
                  r.toon_png.median / base->toon_png.median, toon, r.peak_mb.max / base->peak_mb.max, peak);
      std::map<std::string, double> stages;
      for (const auto& [stage, x] : r.stages)
        if (const auto it = base->stages.find(stage); it != base->stages.end() && it->second.median > 0)
          stages[stage] = percent(x.median, it->second.median);
      std::printf("%-28s stage growth (%% of linear):", "");
      for (const auto& [stage, pct] : stages) std::printf(" %s %.0f%%", stage.c_str(), pct);
      std::printf("\n");
      rows.push_back({{"kind", "growth"}, {"name", r.name}, {"against", base->name}, {"triangle_ratio", n},
                      {"lines_svg_percent_of_linear", lines}, {"toon_png_percent_of_linear", toon},
                      {"peak_percent_of_linear", peak}, {"stages_percent_of_linear", stages}});
    }
  }
  std::fflush(stdout);
  return rows;
}

// Print sizes: toon + lines on a page at print_dpi, to PNG and PDF in one run; wall time and
// peak memory (the rasters and PDF are made in bands, so memory should not follow the page).
nlohmann::json bench_pages(const fs::path& mesh_path, const BenchArgs& args, const fs::path& dir) {
  nlohmann::json rows = nlohmann::json::array();
  const fs::path png = dir / "bench-page.png", pdf = dir / "bench-page.pdf";
  for (const std::string& page : args.pages) {
    char dpi[32];
    std::snprintf(dpi, sizeof dpi, "%g", args.print_dpi);
    const std::vector<std::string> cmd = {"render", mesh_path.string(), "--style", "toon", "--view", "front",
                                          "--page", page, "--dpi", dpi, "--max-pixels", "10000000000",
                                          "-o", png.string(), "-o", pdf.string(), "--quiet"};
    std::vector<double> seconds, peak;
    for (int r = 0; r < args.runs; ++r) {
      const ProcessRun run = run_self(cmd);
      if (run.exit_code != 0) throw InputError(mesh_path.string() + ": bench: the page render failed");
      seconds.push_back(run.seconds);
      peak.push_back(run.peak_mb);
    }
    const Spread t = spread(seconds), m = spread(peak);
    std::printf("%-28s page %s at %s dpi, toon + lines -> PNG + PDF %s  peak %.0f MB\n",
                mesh_path.filename().string().c_str(), page.c_str(), dpi, fmt(t).c_str(), m.max);
    std::fflush(stdout);
    rows.push_back({{"kind", "page"}, {"name", mesh_path.filename().string()}, {"page", page}, {"dpi", args.print_dpi},
                    {"seconds", {{"median", t.median}, {"min", t.min}, {"max", t.max}}}, {"peak_mb", m.max}});
  }
  fs::remove(png);
  fs::remove(pdf);
  return rows;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time whole renders (median of runs, separate processes) and each stage, on generated and given meshes.");
  cmd->add_option("--sizes", args->sizes, "Generated blob sizes in triangles (default 10000 100000 1000000)");
  cmd->add_option("--mesh", args->meshes, "Also benchmark these mesh files");
  cmd->add_option("--runs", args->runs, "Runs per case (default 5)")->check(CLI::Range(1, 100));
  cmd->add_option("--size", args->image, "Image size (default 2048x2048)");
  cmd->add_option("--samples", args->samples, "Samples per pixel of the toon renders (default 4)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--work-dir", args->work_dir, "Where generated meshes are kept (default: a temporary folder)");
  cmd->add_option("--json", args->json, "Also write the results as JSON");
  cmd->add_option("--pixel-sweep", args->pixel_sweep,
                  "Also time the toon render of the largest generated blob at these square image sides, "
                  "e.g. 512 1024 2048 4096 (time against pixels)");
  cmd->add_option("--pages", args->pages,
                  "Also time toon + lines to PNG and PDF on these pages (e.g. A3 A1) at --print-dpi, on the "
                  "largest generated blob: wall time and peak memory");
  cmd->add_option("--print-dpi", args->print_dpi, "Resolution of the --pages rows (default 600)")
      ->check(CLI::Range(10.0, 2400.0));
  cmd->callback([args]() {
    const bool temporary = args->work_dir.empty();
    const fs::path dir = temporary ? fs::temp_directory_path() / ("linework-bench-" + std::to_string(::getpid()))
                                   : fs::path(args->work_dir);
    fs::create_directories(dir);
    std::printf("linework bench: %s, %d runs per case, %ld cores\n", args->image.c_str(), args->runs,
                ::sysconf(_SC_NPROCESSORS_ONLN));
    nlohmann::json all = nlohmann::json::array();
    std::vector<CaseResult> generated;
    for (std::uint64_t n : args->sizes) {
      const fs::path obj = dir / ("blob-" + std::to_string(n) + ".obj");
      const fs::path ply = dir / ("blob-" + std::to_string(n) + ".ply");
      if (!fs::exists(obj) || !fs::exists(ply)) {
        const Mesh blob = make_blob(n, 1);
        write_obj(obj, blob);
        write_ply(ply, blob);
      }
      for (const fs::path& path : {obj, ply}) {
        const CaseResult r = bench_mesh(path.filename().string(), path, *args, dir);
        print_result(r);
        all.push_back(to_json(r));
        generated.push_back(r);
      }
      const CurvatureResult c = bench_curvature(ply, *args, dir);
      print_curvature(ply.filename().string(), c);
      auto s = [](const Spread& x) { return nlohmann::json{{"median", x.median}, {"min", x.min}, {"max", x.max}}; };
      all.push_back({{"kind", "curvature"}, {"name", ply.filename().string()}, {"curvature_seconds", s(c.curvature)},
                     {"lines_seconds", s(c.lines)}, {"lines_with_suggestive_seconds", s(c.lines_suggestive)},
                     {"curvature_cpu_seconds", s(c.curvature_cpu)}, {"lines_cpu_seconds", s(c.lines_cpu)},
                     {"lines_with_suggestive_cpu_seconds", s(c.lines_suggestive_cpu)},
                     {"lines_with_apparent_ridges_seconds", s(c.lines_apparent)},
                     {"lines_with_apparent_ridges_cpu_seconds", s(c.lines_apparent_cpu)},
                     {"default_lines_seconds", s(c.default_lines)},
                     {"default_lines_with_suggestive_seconds", s(c.default_suggestive)},
                     {"default_lines_cpu_seconds", s(c.default_lines_cpu)},
                     {"default_lines_with_suggestive_cpu_seconds", s(c.default_suggestive_cpu)}});
      const LineSetsResult l = bench_line_sets(ply, *args, dir);
      const double added = l.plain_cpu.median > 0 ? 100.0 * (l.object_set_cpu.median / l.plain_cpu.median - 1.0) : 0.0;
      std::printf("%-28s lines stage CPU: no line sets %s, a set selecting the object %s (%+.0f%%)\n",
                  ply.filename().string().c_str(), fmt(l.plain_cpu).c_str(), fmt(l.object_set_cpu).c_str(), added);
      std::fflush(stdout);
      all.push_back({{"kind", "line_sets"}, {"name", ply.filename().string()}, {"lines_cpu_seconds", s(l.plain_cpu)},
                     {"lines_with_object_set_cpu_seconds", s(l.object_set_cpu)}});
    }
    for (const nlohmann::json& row : report_growth(generated)) all.push_back(row);
    if (!args->pages.empty() && !args->sizes.empty()) {
      const std::uint64_t largest = *std::max_element(args->sizes.begin(), args->sizes.end());
      for (const nlohmann::json& row : bench_pages(dir / ("blob-" + std::to_string(largest) + ".obj"), *args, dir))
        all.push_back(row);
    }
    if (!args->pixel_sweep.empty() && !args->sizes.empty()) {
      const std::uint64_t largest = *std::max_element(args->sizes.begin(), args->sizes.end());
      for (const nlohmann::json& row : sweep_pixels(dir / ("blob-" + std::to_string(largest) + ".obj"), *args, dir))
        all.push_back(row);
    }
    for (const std::string& mesh : args->meshes) {
      const CaseResult r = bench_mesh(fs::path(mesh).filename().string(), mesh, *args, dir);
      print_result(r);
      all.push_back(to_json(r));
    }
    if (!args->json.empty()) {
      std::ofstream out(args->json);
      out << all.dump(2) << "\n";
    }
    if (temporary) fs::remove_all(dir);
  });
}

}  // namespace lw
