#pragma once
// Triangulation of large simple polygons in O(n log n): a constrained Delaunay triangulation
// of the ring, keeping the triangles inside it. Used by import for polygons too large for ear
// clipping (CGAL stays inside triangulate_polygon.cpp).
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace lw {

// Triangulates the simple polygon ring[0..n) (n >= 3, any winding) into exactly n-2 triangles
// of ring indices, each wound like the ring, appended to `out`. Returns false, leaving `out`
// as it was, when the ring is not a simple polygon: two corners at the same point, edges that
// cross or touch anywhere but at their shared corner, or no interior (zero area).
bool triangulate_simple_polygon(std::span<const glm::dvec2> ring, std::vector<glm::uvec3>& out);

}  // namespace lw
