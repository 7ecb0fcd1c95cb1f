#pragma once
// Strokes for compositing, SVG and PDF tests, and the exact pixel mask they should cover.
#include <vector>

#include <glm/glm.hpp>

#include "geometry/polyline.h"

namespace lw::testing {

// A solid stroke through image points (depth 1).
Stroke make_stroke(const std::vector<glm::dvec2>& points, bool closed, double width);

// n points on the circle of centre c and radius r (pixels), counter-clockwise from +x.
std::vector<glm::dvec2> circle(glm::dvec2 c, double r, int n);

// Distance from q to the segment [a, b].
double segment_distance(glm::dvec2 q, glm::dvec2 a, glm::dvec2 b);

// Distance from image point q to the nearest of the polylines (their x and y), closed ones
// including their closing segment; infinity when there are none.
double distance_to_polylines(glm::dvec2 q, const std::vector<Polyline>& lines);

// Pixels whose centre lies within width/2 of a stroke: the exact round-capped, round-joined
// stroke, sampled at pixel centres (solid strokes only). Row-major from the top.
std::vector<bool> geometric_mask(const std::vector<Stroke>& strokes, int width, int height);

}  // namespace lw::testing
