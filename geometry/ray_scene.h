#pragma once
// RayScene: a move-only owner of an Embree 3 device and BVH over a Mesh's triangles.
// Internally the mesh is translated and scaled to a unit box (the ray parameter t is unchanged
// by that map), so precision does not depend on the mesh's units: 1e-3 and 1e3 behave alike.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "geometry/camera.h"
#include "geometry/mesh.h"

namespace lw {

struct RayHit {
  double t = 0;            // along the query ray's own direction (world units if unit length)
  std::uint32_t triangle = 0;
  double u = 0, v = 0;     // barycentrics of corners 1 and 2 (corner 0 has 1-u-v)
};

// A second opinion on a hit Embree found in float precision: return false to pass over it
// (the traversal then goes on). Called from inside Embree: must not throw.
struct HitCheck {
  bool (*accept)(const void* context, const Ray& ray, const RayHit& hit) = nullptr;
  const void* context = nullptr;
};

// How much work Embree puts into the BVH: low (Morton build, fastest to build, slower rays) for a
// handful of visibility rays, high (SAH with spatial splits) when millions of shading rays use it.
enum class BvhQuality { low, medium, high };

class RayScene {
 public:
  explicit RayScene(const Mesh& mesh, BvhQuality quality = BvhQuality::medium);
  ~RayScene();
  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Nearest hit in [ray.tmin, ray.tmax], skipping the triangles in `ignore`. Thread-safe.
  std::optional<RayHit> intersect(const Ray& ray, std::span<const std::uint32_t> ignore = {}) const;
  // Nearest hits of up to kPacketSize coherent rays (neighbouring primary rays) at once, with
  // Embree's packet traversal: cheaper per ray than intersect when the rays take the same path
  // through the BVH (the shading stage of a 1M-triangle image ran a quarter faster). No faces
  // are ignored. hits[i] answers rays[i]; rays.size() <= kPacketSize, hits.size() >= rays.size().
  static constexpr std::size_t kPacketSize = 16;
  void intersect_packet(std::span<const Ray> rays, std::span<std::optional<RayHit>> hits) const;
  // Any hit in [ray.tmin, ray.tmax], skipping `ignore`. Thread-safe.
  bool occluded(const Ray& ray, std::span<const std::uint32_t> ignore = {}) const;
  // Number of distinct triangles hit in [ray.tmin, ray.tmax], skipping `ignore`, stopping at
  // max_count: quantitative invisibility for a point seen along the ray.
  int count_hits(const Ray& ray, std::span<const std::uint32_t> ignore, int max_count) const;
  // The same two with every hit that is not ignored put to `check` first.
  std::optional<RayHit> intersect(const Ray& ray, std::span<const std::uint32_t> ignore, const HitCheck& check) const;
  int count_hits(const Ray& ray, std::span<const std::uint32_t> ignore, int max_count, const HitCheck& check) const;
  // count_hits of the part (ray.tmin, split] skipping near_ignore and put to near_check, plus
  // count_hits of the part (split, ray.tmax] skipping `ignore` and put to `check`, together at
  // most max_count, with one walk of the BVH instead of two: each part's surfaces are counted
  // apart, as the two queries count them (a hit is in the near part when its distance, as
  // Embree reports it in float, is at most split's). For rays whose faces to skip change along
  // them (visibility's neighbour rule).
  int count_hits_split(const Ray& ray, double split, std::span<const std::uint32_t> near_ignore,
                       const HitCheck& near_check, std::span<const std::uint32_t> ignore, const HitCheck& check,
                       int max_count) const;

  // This scene with some of its triangles replaced, without rebuilding its BVH: the triangles
  // flagged in `replaced` (#triangles, or empty) are never hit, and `extra_triangles` (indices
  // into extra_positions) are hit as triangles first_extra, first_extra + 1, ... (a small BVH of
  // their own, queried after this one's). The result shares this scene's BVH (Embree counts the
  // references) and reads `replaced`, which must outlive it (a per-view array of the mesh's
  // size: copying it would cost as much as the layer); intersect_packet is not available on it.
  RayScene layered(std::span<const std::uint8_t> replaced, std::span<const glm::vec3> extra_positions,
                   std::span<const glm::uvec3> extra_triangles, std::uint32_t first_extra) const;

  // Scale of the scene (radius of its bounds), for tolerances relative to its size.
  double scene_radius() const;

  // Hits closer together than this fraction of the scene radius along a ray are one surface
  // (count_hits counts them once; a caller walking hits one by one must step past it).
  static constexpr double kSameSurfaceRelative = 1e-6;
  double same_surface_distance() const { return kSameSurfaceRelative * scene_radius(); }

 private:
  RayScene();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lw
