#pragma once
// Intersection lines with a bound on the work (lines/intersections.cpp). extract.h declares
// find_intersection_lines, which runs search_intersection_lines with the default budget and
// keeps only the lines; a caller that must tell the user when the budget ran out (the pipeline)
// runs the search itself and words its warning with intersection_budget_warning.
#include <cstddef>
#include <string>
#include <vector>

#include "geometry/mesh.h"
#include "geometry/polyline.h"
#include "geometry/topology.h"

namespace lw {

struct IntersectionOptions {
  // Broad-phase budget, in work units (node pairs and face pairs compared, pairs handed to the
  // narrow phase, see lines/triangle_bvh.h): work_per_face * faces, and never less than
  // min_work. Measured on clean meshes: 30 to 38 units per face on those over 10k faces (the
  // 1M-triangle generated blob, rocker-arm, camelhead), up to 53 on small ones (suzanne,
  // teapots, beetle, spot), so the default leaves a margin of 5 or more, and the floor covers
  // any mesh under 16k faces with room to spare (a thousand triangles whose boxes all overlap
  // still fit).
  std::size_t work_per_face = 256;
  std::size_t min_work = std::size_t(1) << 22;
};

struct IntersectionStats {
  std::size_t faces = 0;            // faces searched (not degenerate, not stacked copies)
  std::size_t work = 0;             // broad-phase work units spent
  std::size_t work_budget = 0;      // the limit they were allowed
  std::size_t box_pairs = 0;        // face pairs the broad phase handed on
  std::size_t crossing_pairs = 0;   // of those, pairs that cross along a segment
  bool budget_exhausted = false;    // the search stopped early: lines may be incomplete
};

struct IntersectionSearch {
  std::vector<FeatureEdge> lines;  // as find_intersection_lines returns them
  IntersectionStats stats;
};

// find_intersection_lines with its statistics. When the budget runs out, the
// search is redone on one thread in a fixed order up to the same budget, so even then the
// lines found are the same from run to run and for any thread count.
IntersectionSearch search_intersection_lines(const Mesh& mesh, const Topology& topology,
                                             const IntersectionOptions& options = {});

// The one-line warning for a search whose budget ran out (without "linework: warning: ").
std::string intersection_budget_warning(const IntersectionStats& stats);

}  // namespace lw
