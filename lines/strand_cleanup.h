#pragma once
// Internals of lines/visibility.cpp (not a public contract): a feature's visibility pieces, and
// the cleanup along strands (features of one type joined end to end where exactly two meet)
// that bridges sub-pixel gaps and hides or drops sub-pixel specks (see VisibilityOptions).
#include <cstddef>
#include <span>
#include <vector>

#include "geometry/polyline.h"
#include "lines/visibility.h"

namespace lw::detail {

struct RawPiece {
  double t0 = 0, t1 = 1;
  int qi = 0;
  double length_px = 0;
};

struct FeatureResult {
  bool in_view = false;
  double t_lo = 0, t_hi = 0;  // clipped interval
  std::vector<RawPiece> pieces;
  std::size_t crossing_tests = 0, crossing_splits = 0, pierce_splits = 0, rays = 0, disagreements = 0;
  std::size_t crowded_splits = 0;  // at the sides of saturated squares
  std::size_t skipped = 0;         // known hidden without a ray
};

// Joins neighbouring pieces of equal QI and drops those marked qi < 0.
void merge_pieces(std::vector<RawPiece>& pieces);

// Cleans every strand of the features' results in place (pieces relabelled or dropped, then
// merged) and counts what it did into stats.
void clean_up(std::span<const FeatureEdge> features, std::vector<FeatureResult>& results,
              const VisibilityOptions& options, VisibilityStats& stats);

}  // namespace lw::detail
