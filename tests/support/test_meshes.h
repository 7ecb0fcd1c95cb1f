#pragma once
// Meshes the tests build that the library's primitives (geometry/primitives.h) do not.
#include "geometry/mesh.h"

namespace lw::testing {

// An open tube of radius r around +Y from y0 to y1, with `rings` rings of `segments` vertices
// along its length (the library's cylinder has only its two rims, too coarse for curvature).
Mesh make_tube(double r, double y0, double y1, int segments, int rings);

}  // namespace lw::testing
