#pragma once
// The buffers the GL path draws, built on the CPU from the project's Mesh and Topology (the
// same edges the exact path uses), so they can be tested without a GL context.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/mesh.h"
#include "geometry/topology.h"

namespace lw {

// One vertex per triangle corner: vertex 3f+k is corner k of triangle f, so per-corner normals,
// uvs and colours survive seams while adjacency can still name any corner of any triangle.
struct GlVertex {
  glm::vec3 position{0.0f};  // world space
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  // world space shading normal, unit
  glm::vec2 uv{0.0f};
  glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f};  // diffuse colour k_d (linear), per triangle; a = 0: a
                                            // palette colour (the material has none)
};

// #F*3 vertices. Shading normals are the mesh's corner normals, computed with
// compute_corner_normals(mesh, topology, crease_degrees) where it has none (or zero ones), as
// the CPU shader does (shading/gbuffer.h shading_normals). Colours: the material's diffuse colour, or palette_color(object id) when it has none.
std::vector<GlVertex> build_gl_vertices(const Mesh& mesh, const Topology& topology, double crease_degrees);

// GL_TRIANGLES_ADJACENCY indices into build_gl_vertices' buffer, #F*6, in the report's order
// (its Figure 1): slots 0, 2, 4 are triangle f's corners 0, 1, 2; slot 1 is the vertex of the
// neighbouring triangle opposite edge 0-2, slot 3 opposite edge 2-4, slot 5 opposite edge 4-0.
//   neighbour = the first face around the edge other than f (topology.faces_of order), so a
//               non-manifold edge uses one of its other faces and ignores the rest;
//   border    = no neighbour: the slot repeats the edge's first corner (slot 2k+1 = slot 2k),
//               a degenerate adjacent triangle with n_z = 0, which the geometry shader's
//               "n_z > 0 is front facing" test calls not front facing, so a border edge of a
//               front-facing triangle gets an outline quad (the shader can also skip them);
//   degenerate edges of degenerate triangles (two equal indices) are treated as borders.
// The adjacent triangle is read as (e0, opposite, e1), i.e. with the winding a consistently
// oriented neighbour has; on inconsistently wound edges this differs from the neighbour's own
// winding (the exact path's Topology::consistent flag), a known difference of the GL path.
std::vector<std::uint32_t> build_adjacency_indices(const Mesh& mesh, const Topology& topology);

}  // namespace lw
