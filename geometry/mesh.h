#pragma once
// Mesh: flat arrays, immutable after import.
//   positions      #V   welded by exact position, so topology sees one vertex per point
//   triangles      #F   indices into positions, counter-clockwise seen from the front
//   corner_normals #F*3 or empty: per-corner shading normals (seams keep their own)
//   corner_uvs     #F*3 or empty: per-corner texture coordinates
//   object_ids     #F   index into object_names (OBJ o/g groups, glTF nodes, ...)
//   material_ids   #F   index into materials
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace lw {

struct Material {
  std::string name = "default";
  glm::vec3 diffuse{0.8f, 0.8f, 0.8f};  // linear RGB
  std::filesystem::path diffuse_texture;  // empty: none; otherwise resolved against the mesh file
  bool has_diffuse = false;              // false: the shader picks a palette colour per object
};

struct Bounds3 {
  glm::dvec3 lo{1e300, 1e300, 1e300};
  glm::dvec3 hi{-1e300, -1e300, -1e300};
  void extend(const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  bool empty() const { return lo.x > hi.x; }
  glm::dvec3 center() const { return 0.5 * (lo + hi); }
  glm::dvec3 extent() const { return hi - lo; }
  double radius() const { return 0.5 * glm::length(hi - lo); }
};

// A camera a file defines (glTF), in the mesh's coordinates. Camera space is Camera's (and
// glTF's): +X right, +Y up, looking down -Z. world_from_camera is rigid (the node's scale is
// dropped, as glTF asks), so lens sizes stay in world units.
struct FileCamera {
  std::string name;           // the node's name, else the camera's, else "camera<N>"
  std::string camera_name;    // the glTF camera's own name (may be empty)
  glm::dmat4 world_from_camera{1.0};
  bool orthographic = false;
  double yfov_degrees = 0;    // perspective: full vertical field of view
  double ortho_height = 0;    // orthographic: world units across the image height (2 ymag)
  double aspect = 0;          // width / height the file made it for (aspectRatio, xmag/ymag); 0: none
};

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;
  std::vector<glm::vec3> corner_normals;
  std::vector<glm::vec2> corner_uvs;
  std::vector<std::uint32_t> object_ids;
  std::vector<std::uint32_t> material_ids;
  std::vector<Material> materials;      // at least one
  std::vector<std::string> object_names;  // at least one
  std::filesystem::path source;
  std::vector<FileCamera> cameras;      // the file's cameras in file order (glTF); often none

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  bool has_normals() const { return !corner_normals.empty(); }
  bool has_uvs() const { return !corner_uvs.empty(); }
  glm::dvec3 position(std::uint32_t v) const { return glm::dvec3(positions[v]); }
  glm::dvec3 corner(std::uint32_t f, int k) const { return glm::dvec3(positions[triangles[f][k]]); }
};

Bounds3 mesh_bounds(const Mesh& mesh);

// Geometric normal of triangle f (unit length, or zero for a degenerate triangle).
glm::dvec3 face_normal(const Mesh& mesh, std::uint32_t f);
double face_area(const Mesh& mesh, std::uint32_t f);

// Marks (1) every triangle whose three welded vertices are those of an earlier triangle, in
// any order: a stacked copy of the same surface. Ray queries and the intersection search skip
// them, because a ray through a stack of a million copies would test every one; drawing and
// shading are unchanged (the first copy stands for them all).
std::vector<std::uint8_t> duplicate_triangles(const Mesh& mesh);

// The rotation and translation of m (columns orthonormalized from its -Z and +Y axes; a
// mirror is undone): a camera's pose from a node transform that may scale.
glm::dmat4 rigid_part(const glm::dmat4& m);

// Appends b to a (ids renumbered after a's, cameras after a's), for scenes with several meshes.
void append_mesh(Mesh& a, const Mesh& b);

// Applies world_from_object to positions and normals, and to the cameras (their orientation
// kept rigid, an orthographic height scaled by the transform's mean scale).
void transform_mesh(Mesh& mesh, const glm::dmat4& world_from_object);

}  // namespace lw
