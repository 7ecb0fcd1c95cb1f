#pragma once
// The plotter's path cleanup, one pen layer at a time (lines/plotter.h puts it in order): dashed
// strokes become one path per dash, runs lying on an earlier path within a tolerance are
// removed, chains whose ends meet are merged, and polylines are simplified (Ramer-Douglas-
// Peucker). Lengths and tolerances are image pixels. Near-linear: spatial grids, no pass over
// all pairs of paths.
#include <vector>

#include <glm/glm.hpp>

#include "geometry/polyline.h"

namespace lw {

// Where the pen goes down on a path and where it lifts (a closed path ends where it starts).
glm::dvec2 path_start(const Stroke& s);
glm::dvec2 path_end(const Stroke& s);

// Splits a dashed stroke into its dashes (the nominal pattern, from the start); solid strokes
// come back unchanged.
std::vector<Stroke> split_dashes(const Stroke& stroke);

// Drops what is drawn already: longest paths first, a run of a later path that lies within
// `tolerance_px` of an accepted path and parallel to it (|sin| of the angle at most
// `sin_angle`) goes when it is at least `min_overlap_px` long (crossings and junctions touch
// briefly and stay), and a path covered all along goes whatever its length. Returns the kept
// paths and pieces of paths, longest-first order.
std::vector<Stroke> remove_overlaps(std::vector<Stroke> strokes, double tolerance_px, double sin_angle,
                                    double min_overlap_px);

// Joins chains whose ends are closer than `tolerance_px`, nearest pairs first, each end at most
// once; the links form paths and cycles, which become single strokes (a cycle a closed one).
std::vector<Stroke> merge_chains(std::vector<Stroke> strokes, double tolerance_px);

// Ramer-Douglas-Peucker: keeps the ends (for closed lines, the first point and the one farthest
// from it) and every point needed so that no dropped point is farther than tolerance.
Polyline simplify_polyline(const Polyline& line, double tolerance_px);

}  // namespace lw
