// Drawing cleanup of chains: overlapping strand ends trimmed, covered strands dropped, near
// ends joined by tangent continuation (see tidy_chains in chain.h for the rules).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <tuple>

#include "geometry/error.h"
#include "lines/chain.h"
#include "lines/segment_grid.h"

namespace lw {

namespace {

using glm::dvec2;
using glm::dvec3;

dvec2 xy(const dvec3& p) { return {p.x, p.y}; }

// One segment of a chain, as the cover test sees it. The cover of a segment is the set of
// points within the distance of it, except past an end that is an open chain's end point: a
// strand that merely continues beyond another's end (end to end, or a hidden line going on
// behind a visible one) is not lying along it.
struct Segment {
  dvec2 a, b;
  std::uint32_t chain = 0;
  // The chain's type, QI and objects, beside the segment: the cover test reads them for every
  // segment it meets, and looking them up through the chain missed the cache.
  LineType type = LineType::contour;
  int qi = 0;
  ObjectPair objects = kNoObjects;
  double arc_b = 0;                         // arc length along the chain at b (before trimming)
  bool a_is_end = false, b_is_end = false;  // a (b) is an open chain's end point
  bool accepted = false;                    // kept for drawing: covers the chains after it
  bool removed = false;                     // trimmed away
};

bool covers(const Segment& s, dvec2 q, double distance2) {
  const dvec2 ab = s.b - s.a;
  const double len2 = glm::dot(ab, ab);
  double u = len2 > 0 ? glm::dot(q - s.a, ab) / len2 : 0.0;
  if (u < 0) {
    if (s.a_is_end) return false;
    u = 0;
  } else if (u > 1) {
    if (s.b_is_end) return false;
    u = 1;
  }
  const dvec2 off = q - (s.a + u * ab);
  return glm::dot(off, off) <= distance2;
}

// Segments (or chain ends) around a point worth testing: past it (a point where thousands of
// strands meet) the cover test says "not covered" and joining leaves the ends alone, which keeps
// the drawing as it is and the work linear.
constexpr std::size_t kMaxNearby = 512;

// Arc length at every point of an open-form point list.
std::vector<double> arc_lengths(const std::vector<dvec3>& points) {
  std::vector<double> arc(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) arc[i] = arc[i - 1] + glm::length(xy(points[i]) - xy(points[i - 1]));
  return arc;
}

// Halvings that place a trimmed end within 2^-24 of its segment (6e-8: under 0.0001 px on a
// 1000 px segment), below what any output writes; each costs one cover test.
constexpr int kCutBisections = 24;

struct Trimmer {
  std::vector<Polyline>& chains;
  std::vector<Segment> segments;
  std::vector<std::size_t> first_segment;  // per chain, into segments
  double distance = 1, distance2 = 1;
  double self_gap = 4;  // own segments count for the tail only this far back along the chain
  // Cover tests along a segment are at most this far apart (distance / 4, see tidy_round).
  // Testing only a segment's ends and midpoint misses a stretch in the middle of a long
  // segment that lies along no kept strand: a 14 px contour segment of the demo blob (azimuth
  // 300), the only visible line over 6 px where the outline steps from one fold to the next,
  // had its midpoint 1 px before the end of the strand beside it, and was dropped as drawn
  // already. With samples this dense an uncovered stretch longer than the step is always
  // found; a shorter one leaves less than a quarter of the cover distance undrawn.
  double sample_step = 0.5;
  const StaticSegmentGrid* grid = nullptr;
  TidyReport report;

  // Whether q (on chain c, at arc length arc_q) lies along a kept strand of c's type and object
  // whose QI is at most c's. With self, c's own segments ending more than self_gap before arc_q count too.
  bool covered(std::uint32_t c, dvec2 q, double arc_q, bool self) const {
    const Polyline& line = chains[c];
    bool hit = false;
    grid->for_each_near(q, [&](std::uint32_t id) {
      const Segment& s = segments[id];
      if (s.chain == c) {
        if (!self || s.removed || s.arc_b > arc_q - self_gap) return false;
      } else {
        if (!s.accepted) return false;
        if (s.type != line.type || s.qi > line.qi || s.objects[0] != line.objects[0] || s.objects[1] != line.objects[1])
          return false;
      }
      hit = covers(s, q, distance2);
      return hit;
    }, kMaxNearby);
    return hit;
  }

  // Samples at fractions (k + 1/2) / m of a segment, k = 0 .. m-1: no farther than the step
  // apart or from the segment's ends, and the midpoint alone for segments shorter than it.
  int samples_on(dvec2 a, dvec2 b) const { return std::max(1, int(std::ceil(glm::length(b - a) / sample_step))); }

  // The run of covered points (and samples between them) at one end of an open chain, walking
  // from `from` by `step`: returns how many points are covered, and where the cover ends on
  // the next segment (fraction from the last covered point), found by bisection between the
  // last covered sample and the first uncovered one.
  struct Run {
    std::size_t points = 0;
    double fraction = 0;
  };
  Run covered_run(std::uint32_t c, const std::vector<dvec3>& p, const std::vector<double>& arc, std::ptrdiff_t from,
                  std::ptrdiff_t step, std::ptrdiff_t stop, bool self) const {
    Run run;
    auto at = [&](std::ptrdiff_t i, std::ptrdiff_t j, double u) {
      return std::make_pair(xy(p[std::size_t(i)]) + u * (xy(p[std::size_t(j)]) - xy(p[std::size_t(i)])),
                            arc[std::size_t(i)] + u * (arc[std::size_t(j)] - arc[std::size_t(i)]));
    };
    auto covered_at = [&](std::ptrdiff_t i, std::ptrdiff_t j, double u) {
      const auto [q, s] = at(i, j, u);
      return covered(c, q, s, self);
    };
    std::ptrdiff_t i = from;
    if (!covered_at(i, i, 0)) return run;
    run.points = 1;
    double lo = 0, hi = 1;  // on the segment (i, i + step): last covered and first uncovered fraction
    for (; i + step != stop; i += step) {
      const int m = samples_on(xy(p[std::size_t(i)]), xy(p[std::size_t(i + step)]));
      bool all = true;
      lo = 0;
      for (int k = 0; k <= m && all; ++k) {
        const double u = k < m ? (k + 0.5) / m : 1.0;
        if (covered_at(i, i + step, u))
          lo = u;
        else
          hi = u, all = false;
      }
      if (!all) break;
      ++run.points;
    }
    if (i + step == stop) return run;  // covered to the last point allowed
    for (int k = 0; k < kCutBisections; ++k) {
      const double mid = 0.5 * (lo + hi);
      (covered_at(i, i + step, mid) ? lo : hi) = mid;
    }
    run.fraction = lo;
    return run;
  }

  bool all_covered(std::uint32_t c, const std::vector<dvec3>& p, const std::vector<double>& arc, bool closed) const {
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (!covered(c, xy(p[i]), arc[i], false)) return false;
      if (i + 1 < n || closed) {
        const dvec2 a = xy(p[i]), b = xy(p[(i + 1) % n]);
        const int m = samples_on(a, b);
        for (int k = 0; k < m; ++k)
          if (!covered(c, a + ((k + 0.5) / m) * (b - a), arc[i], false)) return false;
      }
    }
    return true;
  }

  void process(std::uint32_t c, double min_trim) {
    Polyline& line = chains[c];
    std::vector<dvec3>& p = line.points;
    const std::size_t n = p.size();
    const std::size_t s0 = first_segment[c], s1 = first_segment[c + 1];
    const std::vector<double> arc = arc_lengths(p);
    const double length = polyline_length_2d(line);
    if (all_covered(c, p, arc, line.closed)) {
      ++report.dropped_chains;
      report.dropped_px += length;
      for (std::size_t s = s0; s < s1; ++s) segments[s].removed = true;
      p.clear();
      return;
    }
    if (!line.closed && n >= 2) {
      // The head against the kept strands; then the tail against those and the head.
      std::size_t first = 0, last = n - 1;  // kept original points, plus cut points before/after
      dvec3 head_cut{}, tail_cut{};
      bool cut_head = false, cut_tail = false;
      const Run head = covered_run(c, p, arc, 0, +1, std::ptrdiff_t(n), false);
      if (head.points > 0 && head.points < n) {
        const std::size_t k = head.points - 1;
        const double trimmed = arc[k] + head.fraction * (arc[k + 1] - arc[k]);
        if (trimmed >= min_trim) {
          head_cut = p[k] + head.fraction * (p[k + 1] - p[k]);
          first = k + 1, cut_head = true;
          report.trimmed_px += trimmed;
          ++report.trimmed_ends;
          for (std::size_t s = s0; s < s0 + k; ++s) segments[s].removed = true;
          segments[s0 + k].a = xy(head_cut);
          segments[s0 + k].a_is_end = true;
        }
      }
      // The tail may not reach back past the first kept point.
      const std::ptrdiff_t stop = std::ptrdiff_t(first) - 1;
      const Run tail = covered_run(c, p, arc, std::ptrdiff_t(n - 1), -1, stop, true);
      if (tail.points > 0 && std::ptrdiff_t(n - 1) - std::ptrdiff_t(tail.points) > stop) {
        const std::size_t k = n - tail.points;  // last covered point from the end; k - 1 is not
        const double trimmed = (arc[n - 1] - arc[k]) + tail.fraction * (arc[k] - arc[k - 1]);
        if (trimmed >= min_trim) {
          tail_cut = p[k] + tail.fraction * (p[k - 1] - p[k]);
          last = k - 1, cut_tail = true;
          report.trimmed_px += trimmed;
          ++report.trimmed_ends;
          for (std::size_t s = s0 + k; s < s1; ++s) segments[s].removed = true;
          segments[s0 + k - 1].b = xy(tail_cut);
          segments[s0 + k - 1].b_is_end = true;
        }
      }
      if (cut_head || cut_tail) {
        std::vector<dvec3> kept;
        kept.reserve(last + 3 - first);
        if (cut_head) kept.push_back(head_cut);
        for (std::size_t i = first; i <= last; ++i) kept.push_back(p[i]);
        if (cut_tail) kept.push_back(tail_cut);
        // A cut exactly on a kept point (bisection at a segment end) would repeat it.
        kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
        p = std::move(kept);
      }
    }
    for (std::size_t s = s0; s < s1; ++s)
      if (!segments[s].removed) segments[s].accepted = true;
  }
};

// The unit direction in which a chain leaves through one end (0 = first point, 1 = last),
// taken over `reach` pixels of arc so that a zigzag's last tiny segment does not decide it.
dvec2 leaving_direction(const Polyline& line, int end, double reach) {
  const std::vector<dvec3>& p = line.points;
  const std::size_t n = p.size();
  const dvec2 tip = xy(end ? p[n - 1] : p[0]);
  double travelled = 0;
  dvec2 back = tip, previous = tip;
  for (std::size_t k = 1; k < n; ++k) {
    back = xy(end ? p[n - 1 - k] : p[k]);
    travelled += glm::length(back - previous);
    previous = back;
    if (travelled >= reach) break;
  }
  const dvec2 d = tip - back;
  const double len = glm::length(d);
  return len > 0 ? d / len : dvec2(0.0);
}

void append_point(std::vector<dvec3>& points, const dvec3& p) {
  if (points.empty() || points.back() != p) points.push_back(p);
}

// Joins open chain ends of one group: any two within `distance` in the image, and two within
// twice that when the gap runs on in both ends' directions (within 30 degrees), as where a fold
// of a fine contour hides a pixel of it; never two that would make the stroke turn by more than
// 120 degrees. Cheapest pairs first, the cost being the gap (in units of the distance) plus how
// far the two directions are from continuing each other (0 straight on, 2 doubling back).
constexpr double kAlignedCos = 0.866;  // cos 30 degrees
constexpr double kCloseRatio = 4.0;    // a chain closes over a gap of at most 1/4 of its length
constexpr double kMaxBend = 1.5;       // 1 + cos of the leaving directions: a turn of at most 120 degrees
// The runs of equal (cx, cy) in a sorted list of ends, by cell: an open-addressing table of the
// cells. Ends must have cx, cy and be sorted by them first.
class CellRuns {
 public:
  struct Run {
    std::size_t begin = 0, end = 0;
  };
  template <typename Ends>
  explicit CellRuns(const Ends& ends) {
    std::size_t capacity = 16;
    while (capacity < 2 * ends.size()) capacity *= 2;
    slots_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
    for (std::size_t i = 0; i < ends.size(); ++i) {
      if (i > 0 && ends[i].cx == ends[i - 1].cx && ends[i].cy == ends[i - 1].cy) {
        cells_.back().run.end = i + 1;
        continue;
      }
      cells_.push_back({ends[i].cx, ends[i].cy, {i, i + 1}});
      slots_[slot_of(ends[i].cx, ends[i].cy)] = std::uint32_t(cells_.size() - 1);
    }
  }
  // The run of cell (cx, cy); empty when no end lies there.
  Run find(std::int64_t cx, std::int64_t cy) const {
    const std::uint32_t c = slots_[slot_of(cx, cy)];
    return c == kEmpty ? Run{} : cells_[c].run;
  }

 private:
  struct Cell {
    std::int64_t cx, cy;
    Run run;
  };
  static constexpr std::uint32_t kEmpty = ~0u;
  std::size_t slot_of(std::int64_t cx, std::int64_t cy) const {
    const std::uint64_t h = (std::uint64_t(cx) * 0x9e3779b97f4a7c15ull) ^ (std::uint64_t(cy) * 0xc2b2ae3d27d4eb4full);
    std::size_t i = std::size_t(h >> 24) & mask_;
    while (slots_[i] != kEmpty && (cells_[slots_[i]].cx != cx || cells_[slots_[i]].cy != cy)) i = (i + 1) & mask_;
    return i;
  }
  std::vector<std::uint32_t> slots_;
  std::vector<Cell> cells_;
  std::size_t mask_ = 0;
};

std::vector<Polyline> join_near_ends(std::vector<Polyline> chains, double distance, TidyReport& report) {
  struct End {
    std::int64_t cx, cy;
    std::uint32_t end;  // 2 * chain + (0 = first point, 1 = last point)
    bool operator<(const End& o) const { return std::tie(cx, cy, end) < std::tie(o.cx, o.cy, o.end); }
  };
  auto point_of = [&](std::uint32_t end) -> const dvec3& {
    const Polyline& c = chains[end / 2];
    return (end & 1) ? c.points.back() : c.points.front();
  };
  const double reach = std::max(2.0, 2.0 * distance);
  const double reach_aligned = 2.0 * distance;
  std::vector<double> lengths(chains.size());
  for (std::size_t c = 0; c < chains.size(); ++c) lengths[c] = polyline_length_2d(chains[c]);
  std::vector<End> ends;
  std::vector<dvec2> directions(2 * chains.size(), dvec2(0.0));
  for (std::size_t c = 0; c < chains.size(); ++c) {
    if (chains[c].closed || chains[c].points.empty()) continue;
    for (std::uint32_t e = 0; e < 2; ++e) {
      const std::uint32_t id = std::uint32_t(2 * c + e);
      const dvec3& p = point_of(id);
      ends.push_back({std::int64_t(std::floor(p.x / reach_aligned)), std::int64_t(std::floor(p.y / reach_aligned)), id});
      directions[id] = leaving_direction(chains[c], int(e), reach);
    }
  }
  std::sort(ends.begin(), ends.end());
  struct Candidate {
    double cost;
    std::uint32_t a, b;
  };
  std::vector<Candidate> candidates;
  // The ends of each cell are a run of the sorted ends, found through a table of the cells
  // (a binary search per neighbour cell of every end was a third of tidying's time).
  const CellRuns cells(ends);
  for (const End& e : ends) {
    // Where more ends crowd than kMaxNearby (thousands of strands ending at one point), pairing
    // them all would be quadratic: those stay as they are.
    std::array<CellRuns::Run, 9> near{};
    std::size_t nearby = 0;
    for (std::int64_t dy = -1, k = 0; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx, ++k) {
        near[std::size_t(k)] = cells.find(e.cx + dx, e.cy + dy);
        nearby += near[std::size_t(k)].end - near[std::size_t(k)].begin;
      }
    if (nearby > kMaxNearby) continue;
    for (const CellRuns::Run& run : near)
      for (auto it = ends.begin() + std::ptrdiff_t(run.begin); it != ends.begin() + std::ptrdiff_t(run.end); ++it) {
        if (it->end <= e.end) continue;  // each pair once, never an end with itself
        const Polyline &ca = chains[e.end / 2], &cb = chains[it->end / 2];
        if (ca.type != cb.type || ca.qi != cb.qi || ca.objects[0] != cb.objects[0] || ca.objects[1] != cb.objects[1])
          continue;
        const dvec2 gap = xy(point_of(it->end)) - xy(point_of(e.end));
        const double d = glm::length(gap);
        // Closing needs an area: a loop, not a short piece folded onto itself.
        if (e.end / 2 == it->end / 2 && (ca.points.size() < 3 || lengths[e.end / 2] < kCloseRatio * d)) continue;
        if (d > reach_aligned) continue;
        if (d > distance && !(glm::dot(directions[e.end], gap) >= kAlignedCos * d &&
                              glm::dot(directions[it->end], gap) <= -kAlignedCos * d))
          continue;
        const double bend = 1.0 + glm::dot(directions[e.end], directions[it->end]);
        if (bend > kMaxBend) continue;  // a hairpin: the stroke would fold back on itself
        candidates.push_back({d / distance + bend, e.end, it->end});
      }
  }
  if (candidates.empty()) return chains;
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return std::tie(x.cost, x.a, x.b) < std::tie(y.cost, y.a, y.b); });
  std::vector<std::int64_t> partner(2 * chains.size(), -1);
  for (const Candidate& c : candidates) {
    if (partner[c.a] >= 0 || partner[c.b] >= 0) continue;
    partner[c.a] = c.b, partner[c.b] = c.a;
    ++report.joins;
    report.joined_px += glm::length(xy(point_of(c.a)) - xy(point_of(c.b)));
  }
  std::vector<Polyline> out;
  for (const detail::LinkChain& meta : detail::walk_links(partner)) {
    if (meta.steps.size() == 1 && !meta.closed) {
      out.push_back(std::move(chains[meta.steps[0].item]));
      continue;
    }
    Polyline joined;
    joined.type = chains[meta.steps[0].item].type;
    joined.qi = chains[meta.steps[0].item].qi;
    joined.objects = chains[meta.steps[0].item].objects;
    joined.closed = meta.closed;
    for (const detail::LinkStep& step : meta.steps) {
      const std::vector<dvec3>& pts = chains[step.item].points;
      if (step.reversed)
        for (auto it = pts.rbegin(); it != pts.rend(); ++it) append_point(joined.points, *it);
      else
        for (const dvec3& p : pts) append_point(joined.points, p);
    }
    if (joined.closed && joined.points.size() > 1 && joined.points.back() == joined.points.front())
      joined.points.pop_back();
    // Two short pieces joined at both ends within the distance enclose no area: a segment.
    if (joined.closed && joined.points.size() < 3) joined.closed = false;
    out.push_back(std::move(joined));
  }
  return out;
}

constexpr int kMaxTidyRounds = 4;

// One round: trims and drops (Trimmer), then joins near ends.
std::vector<Polyline> tidy_round(std::vector<Polyline> chains, double distance_px, TidyReport& counts) {
  Trimmer trim{chains, {}, {}, distance_px, distance_px * distance_px, std::max(4.0, 4.0 * distance_px),
               0.25 * distance_px, nullptr, {}};
  trim.first_segment.reserve(chains.size() + 1);
  std::vector<double> lengths(chains.size());
  for (std::uint32_t c = 0; c < chains.size(); ++c) {
    trim.first_segment.push_back(trim.segments.size());
    const Polyline& line = chains[c];
    const std::size_t n = line.points.size();
    lengths[c] = polyline_length_2d(line);
    const std::size_t count = line.closed ? (n >= 3 ? n : n - 1) : n - 1;
    double arc = 0;
    for (std::size_t i = 0; i < count; ++i) {
      Segment s;
      s.a = xy(line.points[i]);
      s.b = xy(line.points[(i + 1) % n]);
      s.chain = c;
      s.type = line.type, s.qi = line.qi, s.objects = line.objects;
      arc += glm::length(s.b - s.a);
      s.arc_b = arc;
      s.a_is_end = !line.closed && i == 0;
      s.b_is_end = !line.closed && i + 1 == count;
      trim.segments.push_back(s);
    }
    // A lone point (a piece seen end-on) is a segment of length zero.
    if (count == 0)
      trim.segments.push_back({xy(line.points[0]), xy(line.points[0]), c, line.type, line.qi, line.objects, 0, true, true,
                               false, false});
  }
  trim.first_segment.push_back(trim.segments.size());
  // Cells twice the cover distance: every segment within the distance of a point is met. The
  // segments go in before trimming; trimmed ones only shrink, so they stay in their cells.
  const StaticSegmentGrid grid(2.0 * distance_px, trim.segments.size(), [&](std::uint32_t id) {
    return std::make_pair(trim.segments[id].a, trim.segments[id].b);
  });
  trim.grid = &grid;

  // Visible before hidden, long before short: the strands kept whole are the long ones, and a
  // hidden strand never trims a visible one.
  std::vector<std::uint32_t> order(chains.size());
  for (std::uint32_t c = 0; c < order.size(); ++c) order[c] = c;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return std::make_tuple(chains[a].qi, -lengths[a], a) < std::make_tuple(chains[b].qi, -lengths[b], b);
  });
  for (const std::uint32_t c : order) trim.process(c, distance_px);

  std::vector<Polyline> kept;
  kept.reserve(chains.size());
  for (Polyline& c : chains)
    if (!c.points.empty()) kept.push_back(std::move(c));
  counts.trimmed_ends += trim.report.trimmed_ends;
  counts.trimmed_px += trim.report.trimmed_px;
  counts.dropped_chains += trim.report.dropped_chains;
  counts.dropped_px += trim.report.dropped_px;
  return join_near_ends(std::move(kept), distance_px, counts);
}

}  // namespace

std::vector<Polyline> tidy_chains(std::vector<Polyline> chains, double distance_px, TidyReport* report) {
  if (!(distance_px >= 0)) throw InputError("chaining: join distance must be >= 0 pixels");
  const auto start = std::chrono::steady_clock::now();
  TidyReport counts;
  for (const Polyline& c : chains) LW_CHECK(!c.points.empty());
  // Joined ends become interior points, along which the strands that lay beside the joint (in
  // the notch between the two end caps) now lie: a second round cleans those, and so on while
  // rounds still change the chain count (a few at most).
  for (int round = 0; round < kMaxTidyRounds && distance_px > 0 && !chains.empty(); ++round) {
    const std::size_t before = chains.size();
    chains = tidy_round(std::move(chains), distance_px, counts);
    if (chains.size() == before) break;
  }
  counts.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report) *report = counts;
  return chains;
}

}  // namespace lw
