// `linework generate SHAPE -o FILE`: procedural meshes with known answers, for trying the
// program, the demo scene and benchmarks (written as OBJ or binary PLY).
#include <cstdio>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>

#include "apps/commands.h"
#include "apps/numbers.h"
#include "geometry/error.h"
#include "geometry/export.h"
#include "geometry/primitives.h"

namespace lw {

Mesh make_demo_scene() {
  // Something smooth: a bumpy blob.
  Mesh scene = make_blob(24000, 7);
  transform_mesh(scene, glm::translate(glm::dmat4(1.0), glm::dvec3(-2.6, 1.0, 0.0)));
  set_single_object(scene, "blob", {0.80f, 0.33f, 0.22f});
  // Something mechanical, with creases and a hole: a hex nut.
  Mesh nut = make_hex_nut(1.05, 0.55, 0.7, 6);
  set_single_object(nut, "hex_nut", {0.55f, 0.60f, 0.68f});
  append_mesh(scene, nut);
  // Two objects passing through each other: a ball pierced by a rod.
  Mesh ball = make_uv_sphere({2.6, 0.9, 0.0}, 0.9, 32, 64);
  set_single_object(ball, "ball", {0.25f, 0.55f, 0.35f});
  append_mesh(scene, ball);
  Mesh rod = make_cylinder(0.25, -1.3, 1.3, 48, false);
  transform_mesh(rod, glm::translate(glm::dmat4(1.0), glm::dvec3(2.6, 0.9, 0.0)) *
                          glm::rotate(glm::dmat4(1.0), glm::radians(60.0), glm::dvec3(0.0, 0.0, 1.0)));
  set_single_object(rod, "rod", {0.85f, 0.72f, 0.25f});
  append_mesh(scene, rod);
  return scene;
}

namespace {

struct GenerateArgs {
  std::string shape, output;
  std::uint64_t triangles = 100000;
  std::uint32_t seed = 1;
};

Mesh generate(const GenerateArgs& a) {
  const auto n = a.triangles;
  if (a.shape == "blob") return make_blob(n, a.seed);
  if (a.shape == "sphere") return make_uv_sphere({0, 0, 0}, 1.0, 32, 64);
  if (a.shape == "icosphere") return make_icosphere({0, 0, 0}, 1.0, 4);
  if (a.shape == "box") return make_box({-1, -1, -1}, {1, 1, 1});
  if (a.shape == "torus") return make_torus(1.0, 0.35, 96, 48);
  if (a.shape == "cylinder") return make_cylinder(0.5, -1.0, 1.0, 64, false);
  if (a.shape == "tube") return make_cylinder(0.5, -1.0, 1.0, 64, true);
  if (a.shape == "hex-nut") return make_hex_nut(1.0, 0.5, 0.6, 6);
  if (a.shape == "demo") return make_demo_scene();
  throw InputError("generate " + a.shape + ": unknown shape");
}

}  // namespace

void add_generate_command(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app.add_subcommand("generate", "Write a procedural mesh (OBJ or binary PLY) to try or benchmark.");
  cmd->add_option("shape", args->shape, "blob, sphere, icosphere, box, torus, cylinder, tube, hex-nut or demo")
      ->required()
      ->check(one_of({"blob", "sphere", "icosphere", "box", "torus", "cylinder", "tube", "hex-nut", "demo"}));
  cmd->add_option("-o,--output", args->output, "Output mesh: .obj (with .mtl) or .ply")->required();
  cmd->add_option("--triangles", args->triangles, "blob: about this many triangles (default 100000)")
      ->check(CLI::Range(std::uint64_t(100), std::uint64_t(50'000'000)));
  cmd->add_option("--seed", args->seed, "blob: shape variation");
  cmd->callback([args]() {
    const Mesh mesh = generate(*args);
    write_mesh(args->output, mesh);
    std::fprintf(stderr, "%s: %zu vertices, %zu triangles\n", args->output.c_str(), mesh.vertex_count(),
                 mesh.triangle_count());
  });
}

}  // namespace lw
