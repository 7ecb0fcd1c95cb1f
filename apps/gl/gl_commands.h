#pragma once
// The GL path's subcommands (built with LINEWORK_GL): `linework preview` (a GLFW window with
// the report's geometry-shader outlines) and `linework compare` (the GL outlines measured
// against the exact lines). linework-gl (apps/gl/gl_main.cpp) adds them; `linework` hands
// these commands to it.
#include <vector>

#include <CLI/CLI.hpp>

#include "geometry/camera.h"
#include "geometry/mesh.h"
#include "geometry/polyline.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "apps/pipeline.h"
#include "lines/extract.h"

namespace lw {

void add_preview_command(CLI::App& app);
void add_compare_command(CLI::App& app);

// The camera options preview and compare share (named view, orbit angles, fov) and --scale.
void add_orbit_camera_options(CLI::App* cmd, RenderSettings& settings, const std::string& description);

// Says on stderr, once per process, that --samples `wanted` is more than the current GL
// context's GL_MAX_SAMPLES and what is used instead (`who`: "linework preview", ...).
void say_if_samples_capped(const char* who, int wanted);

// The line types the GL technique draws, for comparing like with like: contours (the report's
// front/back test) and borders (adjacency.h gives borders a degenerate neighbour).
LineTypeSet gl_comparable_line_types();

// The exact visible lines of `types` as image-space chains (apps/pipeline.h draw_lines with
// the default visibility and chaining), for compare and the preview's overlay.
std::vector<Polyline> exact_visible_lines(const Mesh& mesh, const Topology& topology, const RayScene& scene,
                                          const Camera& camera, LineTypeSet types,
                                          ContourMode contours = ContourMode::mesh);

}  // namespace lw
