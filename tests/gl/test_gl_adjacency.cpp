// The GL_TRIANGLES_ADJACENCY buffers built from the project's Topology (no GL context needed).
#include <algorithm>

#include <gtest/gtest.h>

#include "geometry/primitives.h"
#include "geometry/topology.h"
#include "shading/gl/adjacency.h"

namespace lw {
namespace {

// Position of adjacency slot s of triangle f.
glm::vec3 slot_position(const std::vector<GlVertex>& vertices, const std::vector<std::uint32_t>& indices,
                        std::size_t f, int s) {
  return vertices[indices[6 * f + std::size_t(s)]].position;
}

TEST(GlAdjacency, ClosedMeshSlotsAreTheNeighboursOppositeVertices) {
  const Mesh mesh = make_icosphere(glm::dvec3(0.0), 1.0, 2);
  const Topology topology = build_topology(mesh);
  const std::vector<GlVertex> vertices = build_gl_vertices(mesh, topology, 30.0);
  const std::vector<std::uint32_t> indices = build_adjacency_indices(mesh, topology);
  ASSERT_EQ(vertices.size(), 3 * mesh.triangle_count());
  ASSERT_EQ(indices.size(), 6 * mesh.triangle_count());
  for (std::size_t f = 0; f < mesh.triangle_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      // Slots 0, 2, 4: the triangle's own corners, in its winding.
      EXPECT_EQ(indices[6 * f + 2 * std::size_t(k)], 3 * f + std::size_t(k));
      const glm::vec3 e0 = slot_position(vertices, indices, f, 2 * k);
      const glm::vec3 e1 = slot_position(vertices, indices, f, (2 * k + 2) % 6);
      const glm::vec3 opposite = slot_position(vertices, indices, f, 2 * k + 1);
      // Slot 2k+1: a vertex off the edge, of the one other face around it.
      EXPECT_NE(opposite, e0);
      EXPECT_NE(opposite, e1);
      const std::uint32_t g = indices[6 * f + 2 * std::size_t(k) + 1] / 3;
      ASSERT_NE(g, f);
      const std::uint32_t e = topology.face_edges[f][std::size_t(k)];
      const auto faces = topology.faces_of(e);
      EXPECT_NE(std::find(faces.begin(), faces.end(), g), faces.end());
      // Read as (e0, opposite, e1) the neighbour has the winding of a consistent mesh: its
      // normal agrees with the neighbour's own.
      const glm::dvec3 n = glm::cross(glm::dvec3(opposite - e0), glm::dvec3(e1 - e0));
      EXPECT_GT(glm::dot(n, topology.face_normals[g]), 0.0);
    }
  }
}

TEST(GlAdjacency, BorderEdgesRepeatTheirFirstCorner) {
  const Mesh mesh = make_plane(0.0, 0.0, 0.0, 2.0, 3);  // 18 triangles, 12 border edges
  const Topology topology = build_topology(mesh);
  const std::vector<std::uint32_t> indices = build_adjacency_indices(mesh, topology);
  std::size_t border_slots = 0;
  for (std::size_t f = 0; f < mesh.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const bool border = topology.edges[topology.face_edges[f][std::size_t(k)]].is_border();
      const bool repeated = indices[6 * f + 2 * std::size_t(k) + 1] == indices[6 * f + 2 * std::size_t(k)];
      EXPECT_EQ(border, repeated) << "triangle " << f << " edge " << k;
      border_slots += repeated;
    }
  EXPECT_EQ(border_slots, topology.border_edge_count());
  EXPECT_EQ(border_slots, 12u);
}

TEST(GlAdjacency, NonManifoldEdgeTakesTheFirstOtherFace) {
  // Three triangles on one edge (0,1): a fin.
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1, 0}, {0.5f, 0, 1}};
  mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  mesh.object_ids.assign(3, 0);
  mesh.material_ids.assign(3, 0);
  mesh.materials.resize(1);
  mesh.object_names = {"fin"};
  const Topology topology = build_topology(mesh);
  ASSERT_EQ(topology.nonmanifold_edge_count(), 1u);
  const std::vector<std::uint32_t> indices = build_adjacency_indices(mesh, topology);
  const std::uint32_t e = topology.face_edges[0][0];
  const auto faces = topology.faces_of(e);
  const std::uint32_t first_other = faces[0] == 0 ? faces[1] : faces[0];
  EXPECT_EQ(indices[1] / 3, first_other);
  // Every triangle still gets its own corners (none is dropped).
  for (std::size_t f = 0; f < 3; ++f) EXPECT_EQ(indices[6 * f], 3 * f);
}

TEST(GlAdjacency, VerticesCarryCornerNormalsAndColours) {
  Mesh mesh = make_box({0, 0, 0}, {1, 1, 1});
  set_single_object(mesh, "box", {0.2f, 0.4f, 0.6f});
  const Topology topology = build_topology(mesh);
  const std::vector<GlVertex> vertices = build_gl_vertices(mesh, topology, 30.0);
  for (std::size_t f = 0; f < mesh.triangle_count(); ++f)
    for (std::size_t k = 0; k < 3; ++k) {
      const GlVertex& v = vertices[3 * f + k];
      EXPECT_EQ(v.position, mesh.positions[mesh.triangles[f][glm::length_t(k)]]);
      EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
      // A box's corners split at its 90-degree creases: each corner normal is its face's.
      EXPECT_NEAR(glm::dot(glm::dvec3(v.normal), topology.face_normals[f]), 1.0, 1e-5);
      EXPECT_EQ(v.color, glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
    }
}

}  // namespace
}  // namespace lw
