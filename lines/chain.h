#pragma once
// Chaining: joins edge pieces of one line type and one QI that share an end point into long
// image-space polylines, the strokes a stylizer draws.
//
// Rules:
//   - Two piece ends meet when they are the same 3D point: the same end (t = 0 or 1) of
//     features with bitwise-equal end points, or the same parameter of one feature.
//   - At a point where exactly two ends of a group (type, qi, and object when given) meet, they are joined. Where
//     more meet (a junction), ends are paired greedily by straightest continuation in the
//     image (most opposite outgoing directions first); an odd one out ends its chain. Above 32
//     ends (a fan around one vertex) each end is paired with the one half way round in order
//     of leaving angle instead, so a junction costs O(k log k), not O(k^2).
//   - A chain that comes back to its start is closed (Polyline::closed, last point not
//     repeated).
//   - With join_distance_px > 0 the chains are then tidied for drawing (tidy_chains below):
//     overlapping strand ends trimmed, strands lying wholly along others dropped, and open
//     ends within the distance joined, straightest continuation first.
// Determinism: chains appear in the order of their first piece in `pieces`, and run in that
// piece's direction (t0 -> t1); a closed chain starts at that piece's t0 end.
// Points: x, y in pixels (image space, see camera.h), z = depth; one point per piece end,
// consecutive exact duplicates (pieces seen end-on) dropped.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/polyline.h"

namespace lw {

struct ChainOptions {
  double join_distance_px = 0.0;  // 0 = exact chaining only (no tidying)
};

// What tidying did (all lengths image pixels).
struct TidyReport {
  std::size_t trimmed_ends = 0;    // strand ends cut back where they lay along another strand
  std::size_t dropped_chains = 0;  // chains lying wholly along kept strands
  std::size_t joins = 0;           // end-to-end joins across a gap
  double trimmed_px = 0, dropped_px = 0, joined_px = 0;  // length cut, dropped, and bridged
  double seconds = 0;
};

// feature_objects (#features, or empty): each feature's objects (Mesh::object_ids of its faces);
// given, pieces of different objects are never joined (nor tidied into one another) and every
// chain carries them (Polyline::objects), for line sets that select objects. Empty: chains as
// ever, objects kNoObjects.
std::vector<Polyline> chain_pieces(const Camera& camera, std::span<const FeatureEdge> features,
                                   std::span<const EdgePiece> pieces, const ChainOptions& options = {},
                                   TidyReport* report = nullptr, std::span<const ObjectPair> feature_objects = {});

// Drawing cleanup of exact chains. A mesh contour of a fine smooth mesh zigzags: seen at
// pixel scale it folds back on itself, visibility hides the folded-back stretch, and the
// visible remainder is a run of strands whose ends overlap their neighbours' side by side, a
// pixel or so apart. With d = distance_px (0 returns the chains unchanged):
//   - A point lies along a strand when it is within d of one of its segments, not counting
//     points beyond the strand's own end points (a strand that merely continues where another
//     ends, or a line going on behind a visible one, does not lie along it).
//   - Chains are visited visible first (lowest QI), then longest first (ties: input order).
//     A chain whose points, and samples at most d/4 apart along its segments, all lie along
//     strands kept before it, of its type and of a QI no higher than its own, is dropped: it
//     is drawn already. Otherwise
//     each open end is cut back to where it stops lying along them (the tail also against
//     the chain's own segments more than max(4, 4 d) px of arc before it, so a loop whose ends
//     overlap can close), when the cut is at least d long. Closed chains are kept whole.
//   - Then open ends of one type and QI are joined, cheapest first: those within d of each
//     other, and those within 2 d whose gap runs on in both ends' directions (within 30
//     degrees: a fold hid a pixel or two of a line); never where the stroke would turn by more
//     than 120 degrees. Cost: gap / d + (1 + cos of the angle between the two leaving
//     directions, each taken over the last max(2, 2 d) px), so a straight continuation beats a
//     nearer bend. A chain's two ends can close it when the gap is at most 1/4 of its length.
//   - Joined ends become interior points, beside which strands in the notch between the two
//     end caps now lie: the steps repeat (at most 4 rounds) while they still merge chains.
// Deterministic (independent of thread count); about linear in the number of points.
std::vector<Polyline> tidy_chains(std::vector<Polyline> chains, double distance_px, TidyReport* report = nullptr);

// Chain figures of one line type and visibility (qi = 0 visible, >= 1 any hidden level), for
// judging whether a drawing is made of long strokes. Lengths are image-space pixels
// (polyline_length_2d: a closed chain includes its closing segment).
struct ChainStats {
  LineType type = LineType::contour;
  bool visible = true;
  std::size_t chains = 0, closed = 0;
  double total_px = 0, median_px = 0, longest_px = 0;
  double long_share = 0;  // fraction of total_px in chains longer than long_px
};
// One entry per (type, visible) present, in type order, visible first.
std::vector<ChainStats> chain_statistics(std::span<const Polyline> chains, double long_px = 50.0);
// A small table, one line per entry, with a header line.
std::string describe(std::span<const ChainStats> stats, double long_px = 50.0);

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
