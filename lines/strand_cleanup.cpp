#include "lines/strand_cleanup.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "lines/chain.h"

namespace lw::detail {

void merge_pieces(std::vector<RawPiece>& pieces) {
  std::size_t n = 0;  // in place: pieces[0, n) is the merged prefix
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const RawPiece p = pieces[i];
    if (p.qi < 0) continue;
    if (n > 0 && pieces[n - 1].qi == p.qi && pieces[n - 1].t1 == p.t0) {
      pieces[n - 1].t1 = p.t1;
      pieces[n - 1].length_px += p.length_px;
    } else {
      pieces[n++] = p;
    }
  }
  pieces.resize(n);
}

namespace {

enum class EndKind : std::uint8_t { free, linked, junction };

std::uint64_t position_bits(double x) { return std::bit_cast<std::uint64_t>(x + 0.0); }  // -0 == +0

struct EndRecord {
  std::array<std::uint64_t, 4> key;  // type, x, y, z
  std::uint32_t end = 0;             // 2 * feature + (0 = a, 1 = b)
  // Word by word (std::array's != is a memcmp call, a fifth of these sorts' time).
  bool operator<(const EndRecord& o) const {
    for (std::size_t k = 0; k < key.size(); ++k)
      if (key[k] != o.key[k]) return key[k] < o.key[k];
    return end < o.end;
  }
};

// Partners of feature ends (-1 = none) and what kind of point each end is.
void link_feature_ends(std::span<const FeatureEdge> features, std::vector<std::int64_t>& partner,
                       std::vector<EndKind>& kind) {
  std::vector<EndRecord> records(2 * features.size());
  tbb::parallel_for(std::size_t(0), features.size(), [&](std::size_t i) {
    const FeatureEdge& f = features[i];
    for (std::uint32_t e = 0; e < 2; ++e) {
      const glm::dvec3& p = e == 0 ? f.a : f.b;
      records[2 * i + e] = {{std::uint64_t(f.type), position_bits(p.x), position_bits(p.y), position_bits(p.z)},
                            std::uint32_t(2 * i + e)};
    }
  });
  tbb::parallel_sort(records.begin(), records.end());
  partner.assign(records.size(), -1);
  kind.assign(records.size(), EndKind::free);
  for (std::size_t i = 0; i < records.size();) {
    std::size_t j = i + 1;
    while (j < records.size() && records[j].key == records[i].key) ++j;
    const std::size_t degree = j - i;
    const std::uint32_t e0 = records[i].end;
    if (degree == 2 && e0 / 2 != records[i + 1].end / 2) {
      const std::uint32_t e1 = records[i + 1].end;
      partner[e0] = e1, partner[e1] = e0;
      kind[e0] = kind[e1] = EndKind::linked;
    } else if (degree >= 2) {
      for (std::size_t k = i; k < j; ++k) kind[records[k].end] = EndKind::junction;
    }
    i = j;
  }
}

enum class RunClass : std::uint8_t { visible, hidden, outside };

struct StrandSegment {
  RunClass cls = RunClass::outside;
  double length_px = 0;
  RawPiece* piece = nullptr;  // null for parts outside the view
};

RunClass class_of(int qi) { return qi == 0 ? RunClass::visible : RunClass::hidden; }

struct Run {
  RunClass cls;
  double length_px;
  std::size_t first, last;  // segment range, inclusive
};

std::vector<Run> runs_of(const std::vector<StrandSegment>& segs) {
  std::vector<Run> runs;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (!runs.empty() && runs.back().cls == segs[i].cls) {
      runs.back().length_px += segs[i].length_px;
      runs.back().last = i;
    } else {
      runs.push_back({segs[i].cls, segs[i].length_px, i, i});
    }
  }
  return runs;
}

struct CleanupCounts {
  std::size_t bridged = 0, hidden = 0, dropped = 0;
};

// 1D cleanup of one strand. anchored_start/end: an open strand's ends at junctions keep a
// visible run there (it continues into the junction).
void clean_strand(std::vector<StrandSegment>& segs, bool closed, bool anchored_start, bool anchored_end,
                  const VisibilityOptions& options, CleanupCounts& counts) {
  if (segs.empty()) return;
  if (closed) {  // start at a change of class, so no run wraps around the end
    std::size_t start = 0;
    for (std::size_t i = 1; i < segs.size(); ++i)
      if (segs[i].cls != segs[i - 1].cls) {
        start = i;
        break;
      }
    std::rotate(segs.begin(), segs.begin() + std::ptrdiff_t(start), segs.end());
  }
  auto neighbor = [&](const std::vector<Run>& runs, std::size_t r, int side) -> const Run* {
    const std::size_t n = runs.size();
    if (side < 0) {
      if (r > 0) return &runs[r - 1];
      return closed && n > 1 ? &runs[n - 1] : nullptr;
    }
    if (r + 1 < n) return &runs[r + 1];
    return closed && n > 1 ? &runs[0] : nullptr;
  };

  std::vector<Run> runs = runs_of(segs);
  bool changed = false;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (runs[r].cls != RunClass::hidden || runs[r].length_px >= options.max_gap_px) continue;
    const Run* before = neighbor(runs, r, -1);
    const Run* after = neighbor(runs, r, +1);
    if (!before || !after || before->cls != RunClass::visible || after->cls != RunClass::visible) continue;
    for (std::size_t i = runs[r].first; i <= runs[r].last; ++i) segs[i].piece->qi = 0, segs[i].cls = RunClass::visible;
    ++counts.bridged;
    changed = true;
  }
  if (changed) runs = runs_of(segs);

  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (runs[r].cls != RunClass::visible || runs[r].length_px >= options.min_visible_px) continue;
    const Run* before = neighbor(runs, r, -1);
    const Run* after = neighbor(runs, r, +1);
    const bool start_of_open = !closed && r == 0, end_of_open = !closed && r + 1 == runs.size();
    const bool anchored_before = before ? before->cls == RunClass::outside : start_of_open && anchored_start;
    const bool anchored_after = after ? after->cls == RunClass::outside : end_of_open && anchored_end;
    if (anchored_before || anchored_after) continue;
    int qi = -1;  // the shallowest hidden neighbour's QI, where the speck touches it
    if (before && before->cls == RunClass::hidden) qi = segs[before->last].piece->qi;
    if (after && after->cls == RunClass::hidden) {
      const int q = segs[after->first].piece->qi;
      qi = qi < 0 ? q : std::min(qi, q);
    }
    for (std::size_t i = runs[r].first; i <= runs[r].last; ++i) segs[i].piece->qi = qi;
    ++(qi < 0 ? counts.dropped : counts.hidden);
  }
}

}  // namespace

void clean_up(std::span<const FeatureEdge> features, std::vector<FeatureResult>& results,
              const VisibilityOptions& options, VisibilityStats& stats) {
  std::vector<std::int64_t> partner;
  std::vector<EndKind> kind;
  link_feature_ends(features, partner, kind);
  const std::vector<detail::LinkChain> strands = detail::walk_links(partner);

  CleanupCounts counts;
  std::vector<StrandSegment> segs;
  for (const detail::LinkChain& strand : strands) {
    segs.clear();
    bool any_view = false;
    for (const detail::LinkStep& step : strand.steps) {
      FeatureResult& r = results[step.item];
      const std::size_t begin = segs.size();
      if (!r.in_view) {
        segs.push_back({RunClass::outside, 0, nullptr});
        continue;
      }
      any_view = true;
      if (r.t_lo > 0) segs.push_back({RunClass::outside, 0, nullptr});
      for (RawPiece& p : r.pieces) segs.push_back({class_of(p.qi), p.length_px, &p});
      if (r.t_hi < 1) segs.push_back({RunClass::outside, 0, nullptr});
      if (step.reversed) std::reverse(segs.begin() + std::ptrdiff_t(begin), segs.end());
    }
    if (!any_view) continue;
    const detail::LinkStep& first = strand.steps.front();
    const detail::LinkStep& last = strand.steps.back();
    const std::size_t start_end = 2 * std::size_t(first.item) + (first.reversed ? 1 : 0);
    const std::size_t end_end = 2 * std::size_t(last.item) + (last.reversed ? 0 : 1);
    clean_strand(segs, strand.closed, kind[start_end] == EndKind::junction, kind[end_end] == EndKind::junction,
                 options, counts);
  }
  stats.gaps_bridged = counts.bridged;
  stats.specks_hidden = counts.hidden;
  stats.specks_dropped = counts.dropped;
  tbb::parallel_for(std::size_t(0), results.size(), [&](std::size_t i) { merge_pieces(results[i].pieces); });
}

}  // namespace lw::detail
