#pragma once
// The corners (3f + k) at each vertex of a mesh, in ascending corner (hence face) order: a CSR
// layout shared by the per-vertex passes (normals, curvature).
#include <cstdint>
#include <vector>

#include "geometry/mesh.h"

namespace lw {

struct VertexCorners {
  std::vector<std::uint32_t> offsets;  // #V + 1
  std::vector<std::uint32_t> corners;  // #F*3
};

// Serial: a parallel version with atomic counts was four times slower (curvature, 1M faces).
inline VertexCorners corners_by_vertex(const Mesh& mesh) {
  VertexCorners vc;
  vc.offsets.assign(mesh.positions.size() + 1, 0);
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++vc.offsets[t[k] + 1];
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) vc.offsets[v + 1] += vc.offsets[v];
  vc.corners.resize(3 * mesh.triangles.size());
  std::vector<std::uint32_t> next(vc.offsets.begin(), vc.offsets.end() - 1);
  for (std::uint32_t c = 0; c < vc.corners.size(); ++c) vc.corners[next[mesh.triangles[c / 3][c % 3]]++] = c;
  return vc;
}

}  // namespace lw
