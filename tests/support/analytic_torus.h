#pragma once
// Known answers for smooth contours: the contour of the implicit torus and of a sphere, in
// closed form, with visibility decided against the implicit surface itself (no mesh).
#include <vector>

#include <glm/glm.hpp>

#include "geometry/camera.h"

namespace lw::testing {

// The torus around +Y through the origin: (sqrt(x^2 + z^2) - R)^2 + y^2 = r^2.
struct Torus {
  double R = 1.0, r = 0.4;
};

// Sample of a contour curve: the world point, its image point and whether it is visible.
struct ContourSample {
  glm::dvec3 world{0.0};
  glm::dvec2 image{0.0};
  bool visible = false;
};

// The torus's contour seen from a perspective eye, as closed loops sampled at `samples`
// values of the angle around the axis. A point c(u) + r n(u, v), c(u) = R (cos u, 0, sin u),
// n = (cos v cos u, sin v, cos v sin u), is on the contour where n.(eye - p) = 0:
//   A cos v + B sin v = -r,  A = R - (ex cos u + ez sin u),  B = -ey,
// so v = atan2(B, A) +- acos(-r / hypot(A, B)), two loops (the eye must see the torus
// with hypot(A, B) > r for every u, e.g. from above the tube: |ey| > r). A point is visible
// when the segment from it to the eye stays outside the torus (found by fine steps along it
// and bisection, after leaving the point's own tangent neighbourhood).
std::vector<std::vector<ContourSample>> torus_contour(const Torus& torus, const Camera& camera, int samples);

// Image lengths of the visible and hidden parts of sampled loops (a segment whose ends
// disagree counts half to each).
struct ContourLengths {
  double visible_px = 0, hidden_px = 0;
};
ContourLengths contour_lengths(const std::vector<std::vector<ContourSample>>& loops);

// Distance from image point q to the nearest segment of the loops (closed).
double distance_to_loops(glm::dvec2 q, const std::vector<std::vector<ContourSample>>& loops);

}  // namespace lw::testing
