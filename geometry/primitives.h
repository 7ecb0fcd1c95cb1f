#pragma once
// Procedural meshes with known answers, for tests, the demo scene and benchmarks. All are
// closed and consistently oriented (outward normals) unless their name says otherwise.
#include <cstdint>

#include "geometry/mesh.h"

namespace lw {

// Axis-aligned box from lo to hi: 8 vertices, 12 triangles.
Mesh make_box(const glm::dvec3& lo, const glm::dvec3& hi);
// UV sphere: `rings` latitude bands and `segments` longitude slices, poles single vertices.
Mesh make_uv_sphere(const glm::dvec3& center, double radius, int rings, int segments);
// Icosphere: an icosahedron subdivided `level` times, 20*4^level triangles, all vertices on
// the sphere.
Mesh make_icosphere(const glm::dvec3& center, double radius, int level);
// Cylinder around +Y from y0 to y1; open = no caps (two border loops).
Mesh make_cylinder(double radius, double y0, double y1, int segments, bool open);
// Torus in the XZ plane.
Mesh make_torus(double major_radius, double minor_radius, int major_segments, int minor_segments);
// Square in the XY plane at z, centred on (cx, cy), facing +Z, subdivided n x n: an open mesh
// with one border loop.
Mesh make_plane(double cx, double cy, double z, double size, int n);
// A smooth, slightly noisy blob (sphere with low-frequency bumps) of about `triangles`
// triangles, for benchmarks: deterministic for a seed.
Mesh make_blob(std::uint64_t triangles, std::uint32_t seed = 1);

// A hex nut around +Y: a hexagonal prism (circumradius outer_radius) with a round hole of
// hole_radius, from y = 0 to height: sharp creases at the hexagon's corners and rims, and a hole.
Mesh make_hex_nut(double outer_radius, double hole_radius, double height, int points_per_side);

// Marks every triangle of `mesh` with one object id and material (name and diffuse colour).
void set_single_object(Mesh& mesh, const std::string& name, const glm::vec3& diffuse);

}  // namespace lw
