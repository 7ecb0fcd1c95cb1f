// Smooth contours, the field rule (Hertzmann and Zorin 2000): g = n.(eye - p) interpolated
// from corner normals decides which side of the contour a face is on. On a view mesh
// (lines/view_mesh.h) the faces the contour crossed have been split along it, so the edges
// between faces of opposite g are the smooth contour itself.
#include <cmath>

#include <tbb/parallel_for.h>

#include "geometry/error.h"
#include "lines/extract_detail.h"
#include "lines/view_mesh.h"

namespace lw::detail {

std::vector<Facing> field_facings(const Mesh& mesh, const Topology& topology, const Camera& camera,
                                  std::span<const glm::vec3> corner_normals, std::span<const std::uint8_t> faceted) {
  LW_CHECK(corner_normals.size() == 3 * mesh.triangle_count());
  LW_CHECK(faceted.empty() || faceted.size() == mesh.triangle_count());
  std::vector<Facing> out = face_facings(mesh, topology, camera);
  const ViewField field(camera);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 4096), [&](const auto& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      if (faceted.empty() ? is_faceted(mesh, topology, corner_normals, std::uint32_t(f)) : faceted[f] != 0) continue;
      double strongest = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double g = field(glm::dvec3(corner_normals[3 * f + std::size_t(k)]), mesh.corner(std::uint32_t(f), k));
        if (std::abs(g) > std::abs(strongest)) strongest = g;
      }
      out[f] = strongest > 0.0 ? 1 : (strongest < 0.0 ? -1 : 0);
    }
  });
  return out;
}

}  // namespace lw::detail
