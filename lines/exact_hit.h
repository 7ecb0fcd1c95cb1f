#pragma once
// Internals of lines/visibility.cpp (not a public contract): the exact second opinion on
// Embree's float hits (see visibility.h, "grazing rays"), as a RayScene HitCheck.
#include <cstdint>
#include <span>

#include "geometry/mesh.h"
#include "geometry/ray_scene.h"
#include "geometry/topology.h"
#include "lines/view_surface.h"

namespace lw::detail {

// What a query ignores, for the check: a sorted list of faces and the hub vertices whose faces
// are ignored too (see IgnoreSets).
struct ExactHitContext {
  const ViewSurface* surface = nullptr;
  std::span<const std::uint32_t> ignored;  // sorted
  std::span<const std::uint32_t> hubs;
};

// Embree tests triangles in float, so a ray that runs along a surface (leaving a contour edge
// in the plane of an edge-on face next to it) can "hit" the far edge of the next face when in
// exact terms it passes over that edge, inside a face the query ignores, or over a contour
// edge without crossing the surface. The exact test decides which face the ray meets near the
// hit: a hit stands unless the ray passes outside f across exactly one edge and every face
// beyond that edge is ignored or is passed over across that same edge. Near a vertex (outside
// across two edges) or past a border the hit stands: a surface may be there.
bool accept_exact_hit(const void* context, const Ray& ray, const RayHit& hit);

}  // namespace lw::detail
