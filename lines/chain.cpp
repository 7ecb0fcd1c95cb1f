#include "lines/chain.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <tuple>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "geometry/error.h"
#include "lines/line_types.h"

namespace lw {

namespace {

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x + 0.0); }  // -0 == +0

// Where a piece end lies, within its group (type, qi): a feature end point, by position, or a
// parameter inside one feature.
struct EndRecord {
  // group, kind, three words of position or (feature, t), objects (0 unless chains split by them)
  std::array<std::uint64_t, 6> key;
  std::uint32_t end = 0;             // 2 * piece + (0 = t0 end, 1 = t1 end)
  // Word by word (std::array's != is a memcmp call, a fifth of these sorts' time).
  bool operator<(const EndRecord& o) const {
    for (std::size_t k = 0; k < key.size(); ++k)
      if (key[k] != o.key[k]) return key[k] < o.key[k];
    return end < o.end;
  }
};

std::uint64_t group_of(LineType type, int qi) { return (std::uint64_t(type) << 32) | std::uint32_t(qi); }

// `objects`: the piece's objects as one word when chains split by object, else 0.
EndRecord end_record(std::span<const FeatureEdge> features, const EdgePiece& piece, std::uint32_t end,
                     std::uint64_t objects) {
  const FeatureEdge& f = features[piece.feature];
  const double t = (end & 1) ? piece.t1 : piece.t0;
  const std::uint64_t group = group_of(f.type, piece.qi);
  if (t == 0.0 || t == 1.0) {
    const glm::dvec3& p = t == 0.0 ? f.a : f.b;
    return {{group, 0, bits(p.x), bits(p.y), bits(p.z), objects}, end};
  }
  return {{group, 1, piece.feature, bits(t), 0, objects}, end};
}

struct ImageEnds {
  glm::dvec3 p0, p1;  // image x, y, depth of the t0 and t1 ends
};

// A piece's end at a feature's end is that end itself (a + 1 (b - a) need not round to b), so
// pieces meeting at a vertex meet at one image point, as their end records say they do.
glm::dvec3 image_point(const Projector& projector, const FeatureEdge& f, double t) {
  const ImagePoint p = projector.project(t == 0.0 ? f.a : t == 1.0 ? f.b : f.a + t * (f.b - f.a));
  return {p.x, p.y, p.depth};
}

// Unit image direction leaving a piece at `end`, toward its other end (zero if seen end-on).
glm::dvec2 leaving_direction(const std::vector<ImageEnds>& ends, std::uint32_t end) {
  const ImageEnds& e = ends[end / 2];
  const glm::dvec2 d = (end & 1) ? glm::dvec2(e.p0 - e.p1) : glm::dvec2(e.p1 - e.p0);
  const double len = glm::length(d);
  return len > 0 ? d / len : glm::dvec2(0.0);
}

// Above this many ends at one point (a fan of feature edges around one vertex), all pairs would
// cost too much: ends are paired across the fan by angle instead.
constexpr std::size_t kMaxJunctionForPairs = 32;

// Pairs the ends of a big junction: sorted by the angle they leave at, each with the one half
// way round, which for a fan is the straightest continuation. O(k log k).
void pair_fan(std::span<const EndRecord> at, const std::vector<ImageEnds>& ends, std::vector<std::int64_t>& partner) {
  std::vector<std::pair<double, std::uint32_t>> by_angle;
  by_angle.reserve(at.size());
  for (const EndRecord& r : at) {
    const glm::dvec2 d = leaving_direction(ends, r.end);
    by_angle.push_back({std::atan2(d.y, d.x), r.end});
  }
  std::sort(by_angle.begin(), by_angle.end());
  const std::size_t half = by_angle.size() / 2;
  for (std::size_t i = 0; i < half; ++i) {
    const std::uint32_t a = by_angle[i].second, b = by_angle[i + half].second;
    if (a / 2 == b / 2) continue;  // a piece's own two ends: not a continuation
    partner[a] = b, partner[b] = a;
  }
}

// Pairs the ends meeting at a junction: straightest continuations first.
void pair_junction(std::span<const EndRecord> at, const std::vector<ImageEnds>& ends,
                   std::vector<std::int64_t>& partner) {
  if (at.size() > kMaxJunctionForPairs) return pair_fan(at, ends, partner);
  struct Candidate {
    double dot;
    std::size_t i, j;
  };
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < at.size(); ++i)
    for (std::size_t j = i + 1; j < at.size(); ++j) {
      if (at[i].end / 2 == at[j].end / 2) continue;  // a piece's own two ends: not a continuation
      candidates.push_back({glm::dot(leaving_direction(ends, at[i].end), leaving_direction(ends, at[j].end)), i, j});
    }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.dot, a.i, a.j) < std::tie(b.dot, b.i, b.j);
  });
  for (const Candidate& c : candidates) {
    const std::uint32_t a = at[c.i].end, b = at[c.j].end;
    if (partner[a] >= 0 || partner[b] >= 0) continue;
    partner[a] = b, partner[b] = a;
  }
}

void append_point(std::vector<glm::dvec3>& points, const glm::dvec3& p) {
  if (points.empty() || points.back() != p) points.push_back(p);
}

}  // namespace

namespace detail {

std::vector<LinkChain> walk_links(std::span<const std::int64_t> partner) {
  LW_CHECK(partner.size() % 2 == 0);
  const std::size_t items = partner.size() / 2;
  std::vector<std::uint8_t> visited(items, 0);
  std::vector<LinkChain> chains;
  std::vector<LinkStep> backward;
  // Follows the joins out of end `from_end` until a free end (or the start, when closed).
  auto walk = [&](std::size_t seed, std::size_t from_end, std::vector<LinkStep>& out) -> bool {
    std::size_t end = from_end;
    for (;;) {
      const std::int64_t p = partner[end];
      if (p < 0) return false;
      const std::size_t item = std::size_t(p) / 2;
      if (item == seed) return true;  // back at the seed: a loop
      LW_CHECK(!visited[item]);
      visited[item] = 1;
      const bool entered_at_end = (p & 1) != 0;
      out.push_back({std::uint32_t(item), entered_at_end});
      end = 2 * item + (entered_at_end ? 0 : 1);
    }
  };
  for (std::size_t seed = 0; seed < items; ++seed) {
    if (visited[seed]) continue;
    visited[seed] = 1;
    LinkChain chain;
    chain.steps.push_back({std::uint32_t(seed), false});
    chain.closed = walk(seed, 2 * seed + 1, chain.steps);
    if (!chain.closed) {
      backward.clear();
      walk(seed, 2 * seed, backward);
      // The backward walk ran away from the seed's start: reverse it to run into the seed.
      std::vector<LinkStep> steps;
      steps.reserve(backward.size() + chain.steps.size());
      for (auto it = backward.rbegin(); it != backward.rend(); ++it) steps.push_back({it->item, !it->reversed});
      steps.insert(steps.end(), chain.steps.begin(), chain.steps.end());
      chain.steps = std::move(steps);
    }
    chains.push_back(std::move(chain));
  }
  return chains;
}

}  // namespace detail

std::vector<Polyline> chain_pieces(const Camera& camera, std::span<const FeatureEdge> features,
                                   std::span<const EdgePiece> pieces, const ChainOptions& options,
                                   TidyReport* report, std::span<const ObjectPair> feature_objects) {
  if (!(options.join_distance_px >= 0))
    throw InputError("chaining: join distance must be >= 0 pixels");
  for (const EdgePiece& p : pieces) LW_CHECK(p.feature < features.size() && p.t0 <= p.t1);
  LW_CHECK(feature_objects.empty() || feature_objects.size() == features.size());
  const auto object_of = [&](const EdgePiece& p) -> std::uint64_t {
    if (feature_objects.empty()) return 0;
    const ObjectPair& o = feature_objects[p.feature];
    return std::uint64_t(o[0]) << 32 | o[1];
  };

  const Projector projector(camera);
  std::vector<ImageEnds> ends(pieces.size());
  std::vector<EndRecord> records(2 * pieces.size());
  tbb::parallel_for(std::size_t(0), pieces.size(), [&](std::size_t i) {
    const EdgePiece& p = pieces[i];
    const FeatureEdge& f = features[p.feature];
    ends[i] = {image_point(projector, f, p.t0), image_point(projector, f, p.t1)};
    records[2 * i] = end_record(features, p, std::uint32_t(2 * i), object_of(p));
    records[2 * i + 1] = end_record(features, p, std::uint32_t(2 * i + 1), object_of(p));
  });
  tbb::parallel_sort(records.begin(), records.end());

  // Join ends that meet: pairs directly, junctions by straightest continuation.
  std::vector<std::int64_t> partner(records.size(), -1);
  for (std::size_t i = 0; i < records.size();) {
    std::size_t j = i + 1;
    while (j < records.size() && records[j].key == records[i].key) ++j;
    if (j - i == 2) {
      partner[records[i].end] = records[i + 1].end;
      partner[records[i + 1].end] = records[i].end;
    } else if (j - i > 2) {
      pair_junction(std::span<const EndRecord>(records).subspan(i, j - i), ends, partner);
    }
    i = j;
  }

  std::vector<Polyline> chains;
  for (const detail::LinkChain& chain : detail::walk_links(partner)) {
    Polyline line;
    const EdgePiece& first = pieces[chain.steps.front().item];
    line.type = features[first.feature].type;
    line.qi = first.qi;
    if (!feature_objects.empty()) line.objects = feature_objects[first.feature];
    line.closed = chain.closed;
    line.points.reserve(chain.steps.size() + 1);
    for (const detail::LinkStep& step : chain.steps) {
      const ImageEnds& e = ends[step.item];
      append_point(line.points, step.reversed ? e.p1 : e.p0);
      append_point(line.points, step.reversed ? e.p0 : e.p1);
    }
    if (line.closed && line.points.size() > 1 && line.points.back() == line.points.front()) line.points.pop_back();
    chains.push_back(std::move(line));
  }
  return tidy_chains(std::move(chains), options.join_distance_px, report);
}

std::vector<ChainStats> chain_statistics(std::span<const Polyline> chains, double long_px) {
  std::vector<ChainStats> out;
  std::vector<double> lengths;
  for (int t = 0; t < kLineTypeCount; ++t)
    for (const bool visible : {true, false}) {
      ChainStats s;
      s.type = LineType(t);
      s.visible = visible;
      lengths.clear();
      double long_total = 0;
      for (const Polyline& c : chains) {
        if (c.type != s.type || c.visible() != visible) continue;
        const double length = polyline_length_2d(c);
        lengths.push_back(length);
        s.closed += c.closed;
        s.total_px += length;
        s.longest_px = std::max(s.longest_px, length);
        if (length > long_px) long_total += length;
      }
      if (lengths.empty()) continue;
      s.chains = lengths.size();
      std::sort(lengths.begin(), lengths.end());
      const std::size_t n = lengths.size();
      s.median_px = n % 2 ? lengths[n / 2] : 0.5 * (lengths[n / 2 - 1] + lengths[n / 2]);
      s.long_share = s.total_px > 0 ? long_total / s.total_px : 0.0;
      out.push_back(s);
    }
  return out;
}

std::string describe(std::span<const ChainStats> stats, double long_px) {
  std::string text;
  char line[200];
  char share[32];
  std::snprintf(share, sizeof share, "in >%.0f px", long_px);
  std::snprintf(line, sizeof line, "%-22s %7s %7s %10s %10s %11s %11s\n", "lines", "chains", "closed", "total px",
                "median px", "longest px", share);
  text += line;
  for (const ChainStats& s : stats) {
    const std::string name = std::string(line_type_name(s.type)) + (s.visible ? " visible" : " hidden");
    std::snprintf(line, sizeof line, "%-22s %7zu %7zu %10.1f %10.1f %11.1f %10.1f%%\n", name.c_str(), s.chains,
                  s.closed, s.total_px, s.median_px, s.longest_px, 100.0 * s.long_share);
    text += line;
  }
  return text;
}

}  // namespace lw
