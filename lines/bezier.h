#pragma once
// Cubic Bezier fitting of image-space polylines: Schneider, "An Algorithm for Automatically
// Fitting Digitized Curves", Graphics Gems (1990). The polyline is first cut at corners (turns
// sharper than corner_angle_degrees), then each smooth run is fitted by least squares with
// chord-length parameters refined by Newton-Raphson, and split at the worst point until every
// input point lies within `tolerance` of its curve. A 1000-segment circle becomes 4-8 curves.
#include <vector>

#include <glm/glm.hpp>

#include "geometry/polyline.h"

namespace lw {

struct CubicBezier {
  glm::dvec2 p0{0.0}, p1{0.0}, p2{0.0}, p3{0.0};  // p0, p3 on the curve; p1, p2 controls
};

glm::dvec2 bezier_point(const CubicBezier& curve, double t);

struct BezierFitOptions {
  double tolerance = 0.25;            // max distance from an input point to the curve (px)
  double corner_angle_degrees = 50.0; // a turn sharper than this between segments is a corner
};

// Fits `points` (at least 2; consecutive duplicates are ignored). For a closed polyline the
// result ends where it starts. The curves join end to start: curves[i].p3 == curves[i+1].p0.
std::vector<CubicBezier> fit_bezier(const std::vector<glm::dvec2>& points, bool closed,
                                    const BezierFitOptions& options = {});
std::vector<CubicBezier> fit_bezier(const Polyline& line, const BezierFitOptions& options = {});

// The curves as one control-point list p0 c c p1 c c p2 ... (3n+1 points, n >= 1), the form
// Stroke::curve holds (shading/ cannot link lines/, so curves cross as plain points).
std::vector<glm::dvec2> bezier_controls(const std::vector<CubicBezier>& curves);

// One control list per stroke (see bezier_controls), for Stroke::curve. Strokes with fewer
// than 2 points get an empty list.
std::vector<std::vector<glm::dvec2>> fit_stroke_curves(const std::vector<Stroke>& strokes,
                                                       const BezierFitOptions& options = {});

// Samples the curves into a polyline with at most `max_error` chordal deviation (for length
// measurements, plotters and tests).
std::vector<glm::dvec2> flatten_bezier(const std::vector<CubicBezier>& curves, double max_error);

}  // namespace lw
