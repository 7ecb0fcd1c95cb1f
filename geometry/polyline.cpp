#include "geometry/polyline.h"

namespace lw {

double polyline_length_2d(const Polyline& line) {
  double length = 0.0;
  const std::size_t n = line.points.size();
  for (std::size_t i = 1; i < n; ++i)
    length += glm::length(glm::dvec2(line.points[i]) - glm::dvec2(line.points[i - 1]));
  if (line.closed && n > 2) length += glm::length(glm::dvec2(line.points[0]) - glm::dvec2(line.points[n - 1]));
  return length;
}

}  // namespace lw
