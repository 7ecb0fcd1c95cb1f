#pragma once
// Shading normals for meshes that come without them (or to replace them).
#include "geometry/mesh.h"
#include "geometry/topology.h"

namespace lw {

// Per-corner normals: angle-weighted averages of the face normals around each vertex, split
// at edges whose dihedral angle exceeds crease_degrees (and at borders and non-manifold
// edges), so hard edges stay hard and smooth surfaces stay smooth. Returns #F*3 unit normals
// (a degenerate triangle gets its neighbours' normal, or +Z if it has none).
std::vector<glm::vec3> compute_corner_normals(const Mesh& mesh, const Topology& topology,
                                              double crease_degrees = 30.0);

}  // namespace lw
