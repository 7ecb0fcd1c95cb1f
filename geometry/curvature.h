#pragma once
// Per-vertex curvature of a triangle mesh, by Rusinkiewicz, "Estimating curvatures and their
// derivatives on triangle meshes" (3DPVT 2004), the method of trimesh2 and rtsc: each face fits
// the second fundamental form (and then its derivative) to the change of the vertex normals
// (curvatures) along its edges by least squares; vertices average their faces' tensors, each
// rotated into the vertex's tangent frame and weighted by the vertex's Voronoi area in the face.
//
// A property of the mesh, computed once and shared by every view (lines and shading).
// Arrays are over the welded vertices (Mesh::positions), #V each:
//   normals[v]  unit vertex normal (Max's weights), or +Z for a vertex with no usable face
//   k1[v] >= k2[v]  principal curvatures; positive where the surface bends away from its normal
//                   (a sphere with outward normals has k = +1/r)
//   dir1[v], dir2[v]  unit principal directions (of k1, k2), tangent: dir2 = normals x dir1
//   dcurv[v]  the curvature-derivative tensor C in the (dir1, dir2) frame:
//             {C111, C112, C122, C222}; dk1/ddir1 = C111, dk2/ddir2 = C222
// Every value is finite, on any input (open, non-manifold, degenerate): a vertex whose faces
// give no estimate has zero curvature and derivative.
#include <array>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/mesh.h"
#include "geometry/topology.h"

namespace lw {

struct Curvature {
  std::vector<glm::vec3> normals;
  std::vector<float> k1, k2;
  std::vector<glm::vec3> dir1, dir2;
  std::vector<std::array<float, 4>> dcurv;
  // The median edge length: the length scale that makes thresholds scale-free (trimesh2's
  // feature_size). 0 for a mesh without edges.
  double feature_size = 0.0;

  std::size_t size() const { return k1.size(); }
  bool empty() const { return k1.empty(); }
};

Curvature compute_curvature(const Mesh& mesh, const Topology& topology);

// Curvature of the surface at vertex v in the unit tangent direction w (Euler's formula),
// and its derivative along w: C(w, w, w).
float normal_curvature(const Curvature& c, std::uint32_t v, const glm::dvec3& w);
float curvature_derivative(const Curvature& c, std::uint32_t v, const glm::dvec3& w);

}  // namespace lw
