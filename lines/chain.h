#pragma once
// Chaining: joins edge pieces of one line type and one QI that share an end point into long
// image-space polylines, the strokes a stylizer draws.
//
// Rules:
//   - Two piece ends meet when they are the same 3D point: the same end (t = 0 or 1) of
//     features with bitwise-equal end points, or the same parameter of one feature.
//   - At a point where exactly two ends of a group (type, qi) meet, they are joined. Where
//     more meet (a junction), ends are paired greedily by straightest continuation in the
//     image (most opposite outgoing directions first); an odd one out ends its chain.
//   - A chain that comes back to its start is closed (Polyline::closed, last point not
//     repeated).
//   - With join_distance_px > 0, open chain ends of one group closer than that in the image
//     are joined afterwards, nearest pairs first (a chain's two ends can close it).
// Determinism: chains appear in the order of their first piece in `pieces`, and run in that
// piece's direction (t0 -> t1); a closed chain starts at that piece's t0 end.
// Points: x, y in pixels (image space, see camera.h), z = depth; one point per piece end,
// consecutive exact duplicates (pieces seen end-on) dropped.
#include <cstdint>
#include <span>
#include <vector>

#include "geometry/camera.h"
#include "geometry/polyline.h"

namespace lw {

struct ChainOptions {
  double join_distance_px = 0.0;  // 0 = off
};

std::vector<Polyline> chain_pieces(const Camera& camera, std::span<const FeatureEdge> features,
                                   std::span<const EdgePiece> pieces, const ChainOptions& options = {});

namespace detail {

// Walking items joined end to end (shared by chaining and visibility cleanup). Item i has ends
// 2i (start) and 2i+1 (end); partner[end] is the end it is joined to, or -1. Joins must be
// symmetric (partner[partner[x]] == x) and never join an item to itself except its start to
// its end (a closed single item).
struct LinkStep {
  std::uint32_t item = 0;
  bool reversed = false;  // traversed from its end to its start
};
struct LinkChain {
  std::vector<LinkStep> steps;
  bool closed = false;
};
// Every item in exactly one chain; chains in the order of their lowest item, each running in
// that item's forward direction (a closed chain starts with it).
std::vector<LinkChain> walk_links(std::span<const std::int64_t> partner);

}  // namespace detail

}  // namespace lw
