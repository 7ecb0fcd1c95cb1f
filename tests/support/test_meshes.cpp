#include "test_meshes.h"

#include <cmath>
#include <numbers>

#include "geometry/primitives.h"

namespace lw::testing {

Mesh make_tube(double r, double y0, double y1, int segments, int rings) {
  Mesh m = make_plane(0, 0, 0, 1.0, 1);  // for the defaults (ids, materials)
  m.positions.clear();
  m.triangles.clear();
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / segments;
      m.positions.push_back(glm::vec3(r * std::sin(phi), y0 + (y1 - y0) * j / rings, r * std::cos(phi)));
    }
  auto v = [&](int i, int j) { return std::uint32_t(j * segments + i % segments); };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  m.object_ids.assign(m.triangles.size(), 0);
  m.material_ids.assign(m.triangles.size(), 0);
  return m;
}

}  // namespace lw::testing
