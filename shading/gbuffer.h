#pragma once
// G-buffer: what the primary rays see, per sample (SurfaceSample, used while shading a tile,
// never stored for the whole image) and per pixel (GBuffer, for compositing and tests).
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/camera.h"
#include "geometry/mesh.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"

namespace lw {

inline constexpr std::uint32_t kNoSurface = 0xffffffffu;

// One primary-ray sample. Directions are camera space; positions are world space.
struct SurfaceSample {
  bool hit = false;
  float depth = 0;                   // camera-space -z of the hit, world units
  glm::vec3 normal{0.0f};            // shading normal, unit, turned towards the viewer's side
  glm::vec3 geometric_normal{0.0f};  // unit, facing the viewer
  glm::vec3 view{0.0f, 0.0f, 1.0f};  // unit, from the hit towards the eye
  glm::dvec3 position{0.0};          // world
  glm::vec2 uv{0.0f};                // (0,0) when the mesh has no uvs
  // Change per output pixel along image x and y (ray differentials against the hit triangle's
  // plane), filled only when the caller asks for them: the footprint for filtered textures.
  glm::vec2 duv_dx{0.0f}, duv_dy{0.0f};
  glm::vec3 dpos_dx{0.0f}, dpos_dy{0.0f};
  std::uint32_t triangle = kNoSurface;
  std::uint32_t object_id = kNoSurface;
  std::uint32_t material_id = kNoSurface;
};

// What sample tracing needs, gathered once per image. `corner_normals` is the mesh's own or
// computed ones (#F*3); it must outlive the context.
struct SampleContext {
  const Mesh* mesh = nullptr;
  const RayScene* scene = nullptr;
  Camera camera;
  Projector projector{camera};  // the camera's rays
  glm::dmat4 camera_from_world{1.0};
  glm::dmat3 camera_from_world_rotation{1.0};
  std::span<const glm::vec3> corner_normals;
};

// The mesh's corner normals, or computed ones (split at crease_degrees) when it has none.
std::vector<glm::vec3> shading_normals(const Mesh& mesh, double crease_degrees);
// The same with the mesh's topology already built (the pipeline has it from the lines stage).
std::vector<glm::vec3> shading_normals(const Mesh& mesh, const Topology& topology, double crease_degrees);

SampleContext make_sample_context(const Mesh& mesh, const RayScene& scene, const Camera& camera,
                                  std::span<const glm::vec3> corner_normals);

// Traces the primary ray through continuous image point (x, y) (pixels, camera.h convention).
SurfaceSample trace_sample(const SampleContext& context, double x, double y,
                           bool with_differentials);

// trace_sample for up to RayScene::kPacketSize neighbouring points at once (one packet query):
// out[i] is the sample at points[i].
void trace_sample_packet(const SampleContext& context, std::span<const glm::dvec2> points,
                         std::span<SurfaceSample> out, bool with_differentials);

// The sample seen along `ray` at a hit found by Embree (or by hit_triangle_plane).
SurfaceSample surface_from_hit(const SampleContext& context, const Ray& ray, const RayHit& hit,
                               double x, double y, bool with_differentials);

// Where `ray` meets triangle f's plane, with barycentrics, if inside the triangle (edges
// included) and within [tmin, tmax]; no BVH query. Used to give a pixel's other samples the
// triangle its first sample hit, when nothing else can be in front (see shade_image).
std::optional<RayHit> hit_triangle_plane(const Mesh& mesh, const Ray& ray, std::uint32_t f);

// Sample k of n inside pixel (px, py): stratified over a ceil(sqrt n) grid, jittered by a hash
// of (px, py, k, seed), so images are deterministic and tiles independent. n == 1 gives the
// pixel centre.
glm::dvec2 sample_position(int px, int py, int k, int n, std::uint32_t seed);
// The same with the per-image terms computed once (tens of millions of calls).
struct SamplePattern {
  int n = 1, cols = 1, rows = 1;
  double inv_cols = 1, inv_rows = 1;
  std::uint32_t seed_hash = 0;
};
SamplePattern make_sample_pattern(int n, std::uint32_t seed);
glm::dvec2 sample_position(int px, int py, int k, const SamplePattern& pattern);

// Per-pixel G-buffer: geometry from the pixel-centre ray, coverage from `samples` rays.
struct GBuffer {
  int width = 0;
  int height = 0;
  std::vector<float> depth;               // camera-space depth; +inf where nothing is hit
  std::vector<glm::vec3> normal;          // camera-space shading normal; zero where no hit
  std::vector<glm::vec2> uv;
  std::vector<std::uint32_t> triangle;    // kNoSurface where no hit
  std::vector<std::uint32_t> object_id;   // kNoSurface where no hit
  std::vector<std::uint32_t> material_id; // kNoSurface where no hit
  std::vector<float> coverage;            // fraction of the pixel's samples that hit

  std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(width) + std::size_t(x); }
};

GBuffer build_gbuffer(const Mesh& mesh, const RayScene& scene, const Camera& camera,
                      int samples = 1, std::uint32_t seed = 1, double crease_degrees = 30.0);

}  // namespace lw
