#include "lines/plotter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "geometry/atomic_file.h"
#include "geometry/error.h"
#include "geometry/math.h"

namespace lw {

namespace {

using glm::dvec2;
using Clock = std::chrono::steady_clock;

dvec2 xy(const glm::dvec3& p) { return {p.x, p.y}; }

double cross(dvec2 a, dvec2 b) { return a.x * b.y - a.y * b.x; }

double distance_to_segment(dvec2 q, dvec2 a, dvec2 b) {
  const dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(q - (a + t * ab));
}

dvec2 start_of(const Stroke& s) { return xy(s.line.points.front()); }
dvec2 end_of(const Stroke& s) { return s.line.closed ? start_of(s) : xy(s.line.points.back()); }

// The points of a line with the closing point repeated, so every segment is (i, i+1).
std::vector<glm::dvec3> open_points(const Polyline& line) {
  std::vector<glm::dvec3> p = line.points;
  if (line.closed && p.size() > 2) p.push_back(p.front());
  return p;
}

// ---------------------------------------------------------------------------------------------
// A uniform grid of points over their bounding box, about two points per cell, for nearest
// and k-nearest queries. Entries can die (the caller says which); dead ones are dropped from
// their cell when met.
class PointGrid {
 public:
  PointGrid(const std::vector<dvec2>& points, const std::vector<std::uint32_t>& ids) { build(points, ids); }

  void build(const std::vector<dvec2>& points, const std::vector<std::uint32_t>& ids) {
    points_ = &points;
    dvec2 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
    for (std::uint32_t id : ids) {
      lo = glm::min(lo, points[id]);
      hi = glm::max(hi, points[id]);
    }
    if (ids.empty()) lo = hi = dvec2(0.0);
    const dvec2 extent = glm::max(hi - lo, dvec2(1e-9));
    const double target_cells = std::clamp(double(ids.size()) / 2.0, 1.0, 4.0e6);
    cell_ = std::max(std::sqrt(extent.x * extent.y / target_cells), 1e-6);
    cell_ = std::max(cell_, std::max(extent.x, extent.y) / 4096.0);
    origin_ = lo;
    nx_ = int(extent.x / cell_) + 1;
    ny_ = int(extent.y / cell_) + 1;
    cells_.assign(std::size_t(nx_) * std::size_t(ny_), {});
    for (std::uint32_t id : ids) cells_[index(cell_of(points[id]))].push_back(id);
    built_count_ = ids.size();
  }

  std::size_t built_count() const { return built_count_; }

  // The nearest live entry to q, or npos when none is left.
  template <class Alive>
  std::uint32_t nearest(dvec2 q, Alive alive) {
    const glm::ivec2 c = cell_of(q);
    double best = std::numeric_limits<double>::max();
    std::uint32_t best_id = npos;
    const int max_ring = std::max(nx_, ny_);
    for (int r = 0; r <= max_ring; ++r) {
      if (best_id != npos && (r - 1) * cell_ > best) break;
      for_ring(c, r, [&](std::vector<std::uint32_t>& cell) {
        for (std::size_t k = 0; k < cell.size();) {
          const std::uint32_t id = cell[k];
          if (!alive(id)) {
            cell[k] = cell.back();
            cell.pop_back();
            continue;
          }
          const double d = glm::length((*points_)[id] - q);
          if (d < best) {
            best = d;
            best_id = id;
          }
          ++k;
        }
      });
    }
    return best_id;
  }

  // Up to k entries nearest q for which keep(id) holds, nearest first.
  template <class Keep>
  std::vector<std::uint32_t> k_nearest(dvec2 q, std::size_t k, Keep keep) const {
    std::vector<std::pair<double, std::uint32_t>> found;
    const glm::ivec2 c = cell_of(q);
    const int max_ring = std::max(nx_, ny_);
    for (int r = 0; r <= max_ring; ++r) {
      if (found.size() >= k && (r - 1) * cell_ > found[k - 1].first) break;
      for_ring(c, r, [&](const std::vector<std::uint32_t>& cell) {
        for (std::uint32_t id : cell)
          if (keep(id)) found.emplace_back(glm::length((*points_)[id] - q), id);
      });
      std::sort(found.begin(), found.end());
      if (found.size() > k) found.resize(k);
    }
    std::vector<std::uint32_t> out;
    for (auto& f : found) out.push_back(f.second);
    return out;
  }

  static constexpr std::uint32_t npos = std::numeric_limits<std::uint32_t>::max();

 private:
  glm::ivec2 cell_of(dvec2 p) const {
    const dvec2 t = (p - origin_) / cell_;
    return {std::clamp(int(std::floor(t.x)), 0, nx_ - 1), std::clamp(int(std::floor(t.y)), 0, ny_ - 1)};
  }
  std::size_t index(glm::ivec2 c) const { return std::size_t(c.y) * std::size_t(nx_) + std::size_t(c.x); }

  // Calls f on every cell at Chebyshev distance r from c that lies in the grid.
  template <class F>
  void for_ring(glm::ivec2 c, int r, F f) const {
    auto* self = const_cast<PointGrid*>(this);
    auto visit = [&](int x, int y) {
      if (x >= 0 && y >= 0 && x < nx_ && y < ny_) f(self->cells_[index({x, y})]);
    };
    if (r == 0) return visit(c.x, c.y);
    for (int x = c.x - r; x <= c.x + r; ++x) {
      visit(x, c.y - r);
      visit(x, c.y + r);
    }
    for (int y = c.y - r + 1; y <= c.y + r - 1; ++y) {
      visit(c.x - r, y);
      visit(c.x + r, y);
    }
  }

  const std::vector<dvec2>* points_ = nullptr;
  dvec2 origin_{0.0};
  double cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::uint32_t>> cells_;
  std::size_t built_count_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Dashes.

std::vector<Stroke> dash_pieces(const Stroke& stroke) {
  std::vector<Stroke> out;
  const std::vector<double>& pattern = stroke.style.dash_px;
  double period = 0;
  for (double d : pattern) period += std::max(d, 0.0);
  Stroke solid = stroke;
  solid.style.dash_px.clear();
  if (pattern.empty() || period <= 0) {
    out.push_back(solid);
    return out;
  }
  std::vector<double> dashes = pattern;
  if (dashes.size() % 2 == 1) dashes.insert(dashes.end(), pattern.begin(), pattern.end());
  const std::vector<glm::dvec3> p = open_points(stroke.line);
  std::size_t dash = 0;
  double left = dashes[0];  // length left in the current dash entry
  bool on = true;
  Stroke piece = solid;
  piece.line.closed = false;
  piece.line.points = {p.front()};
  auto flush = [&]() {
    if (piece.line.points.size() >= 2) out.push_back(piece);
    piece.line.points.clear();
  };
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const glm::dvec3 a = p[i], b = p[i + 1];
    const double len = glm::length(xy(b) - xy(a));
    double used = 0;
    while (len - used > left) {
      used += left;
      const glm::dvec3 at = a + (b - a) * (used / len);
      if (on) {
        piece.line.points.push_back(at);
        flush();
      } else {
        piece.line.points = {at};
      }
      on = !on;
      dash = (dash + 1) % dashes.size();
      left = std::max(dashes[dash], 0.0);
    }
    left -= len - used;
    if (on) piece.line.points.push_back(b);
  }
  if (on) flush();
  return out;
}

// ---------------------------------------------------------------------------------------------
// Overlap removal: a hash grid of accepted segments; samples of each new path that lie on an
// accepted, parallel segment are drawn already.

class SegmentIndex {
 public:
  explicit SegmentIndex(double cell) : cell_(cell) {}

  void insert(dvec2 a, dvec2 b) {
    const auto id = std::uint32_t(segments_.size());
    segments_.push_back({a, b});
    // Registered at samples no farther apart than one cell: any point within the tolerance
    // (<= cell / 2) of the segment is then within one cell of a sample, in the 3x3 around it.
    const double len = glm::length(b - a);
    const int steps = int(std::ceil(len / cell_));
    std::uint64_t last = ~0ull;
    for (int k = 0; k <= steps; ++k) {
      const dvec2 p = steps ? a + (b - a) * (double(k) / steps) : a;
      const std::uint64_t key = key_of(p);
      if (key == last) continue;
      last = key;
      cells_[key].push_back(id);
    }
  }

  // Whether q lies within tol of an accepted segment whose direction is within the angle of d.
  bool covers(dvec2 q, dvec2 direction, double tol, double sin_angle) const {
    const auto [cx, cy] = cell_xy(q);
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        auto it = cells_.find(pack(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (std::uint32_t id : it->second) {
          const auto& [a, b] = segments_[id];
          const double len = glm::length(b - a);
          if (len <= 0) continue;
          if (std::abs(cross(direction, (b - a) / len)) > sin_angle) continue;
          if (distance_to_segment(q, a, b) <= tol) return true;
        }
      }
    return false;
  }

 private:
  std::pair<std::int64_t, std::int64_t> cell_xy(dvec2 p) const {
    return {std::int64_t(std::floor(p.x / cell_)), std::int64_t(std::floor(p.y / cell_))};
  }
  static std::uint64_t pack(std::int64_t x, std::int64_t y) {
    return (std::uint64_t(x) << 32) ^ (std::uint64_t(y) & 0xffffffffull);
  }
  std::uint64_t key_of(dvec2 p) const {
    const auto [x, y] = cell_xy(p);
    return pack(x, y);
  }

  double cell_;
  std::vector<std::pair<dvec2, dvec2>> segments_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

// The part of an (open-form) point list between arc lengths s0 < s1.
std::vector<glm::dvec3> sub_polyline(const std::vector<glm::dvec3>& p, const std::vector<double>& arc,
                                     double s0, double s1) {
  std::vector<glm::dvec3> out;
  auto at = [&](double s) {
    const std::size_t i = std::size_t(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    const std::size_t j = std::clamp<std::size_t>(i, 1, p.size() - 1);
    const double len = arc[j] - arc[j - 1];
    const double t = len > 0 ? std::clamp((s - arc[j - 1]) / len, 0.0, 1.0) : 0.0;
    return p[j - 1] + (p[j] - p[j - 1]) * t;
  };
  out.push_back(at(s0));
  for (std::size_t i = 0; i < p.size(); ++i)
    if (arc[i] > s0 && arc[i] < s1) out.push_back(p[i]);
  out.push_back(at(s1));
  return out;
}

std::vector<Stroke> remove_overlaps(std::vector<Stroke> strokes, double tol, double sin_angle,
                                    double min_overlap) {
  // Longest first: the long paths are kept whole and the short repeats of them go.
  std::vector<double> lengths(strokes.size());
  for (std::size_t i = 0; i < strokes.size(); ++i) lengths[i] = polyline_length_2d(strokes[i].line);
  std::vector<std::size_t> order(strokes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return lengths[a] > lengths[b]; });

  SegmentIndex index(std::max(2.0 * tol, 2.0));
  std::vector<Stroke> out;
  out.reserve(strokes.size());
  auto accept = [&](Stroke&& s) {
    const std::vector<glm::dvec3> p = open_points(s.line);
    for (std::size_t i = 0; i + 1 < p.size(); ++i) index.insert(xy(p[i]), xy(p[i + 1]));
    out.push_back(std::move(s));
  };

  const double step = std::max(tol, 1e-6);
  for (std::size_t k : order) {
    Stroke& stroke = strokes[k];
    const std::vector<glm::dvec3> p = open_points(stroke.line);
    if (p.size() < 2) continue;
    std::vector<double> arc(p.size(), 0.0);
    for (std::size_t i = 1; i < p.size(); ++i) arc[i] = arc[i - 1] + glm::length(xy(p[i]) - xy(p[i - 1]));
    const double total = arc.back();
    // Runs of covered samples, as arc-length intervals.
    std::vector<std::pair<double, double>> removed;
    bool in_run = false, all_covered = true;
    double run_start = 0;
    auto close_run = [&](double end) {
      if (in_run && end - run_start >= min_overlap) removed.emplace_back(run_start, end);
      in_run = false;
    };
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      const dvec2 a = xy(p[i]), b = xy(p[i + 1]);
      const double len = arc[i + 1] - arc[i];
      if (len <= 0) continue;
      const dvec2 d = (b - a) / len;
      const int m = std::max(1, int(std::ceil(len / step)));
      for (int j = 0; j < m; ++j) {
        const double s0 = arc[i] + len * j / m, s1 = arc[i] + len * (j + 1) / m;
        const bool covered = index.covers(a + d * (0.5 * (s0 + s1) - arc[i]), d, tol, sin_angle);
        if (covered && !in_run) {
          in_run = true;
          run_start = s0;
        } else if (!covered) {
          close_run(s0);
          all_covered = false;
        }
      }
    }
    if (all_covered) continue;  // drawn already, however short
    close_run(total);
    if (removed.empty()) {
      accept(std::move(stroke));
      continue;
    }
    double kept_from = 0;
    removed.emplace_back(total, total);
    for (auto [r0, r1] : removed) {
      if (r0 - kept_from > tol) {
        Stroke piece = stroke;
        piece.line.closed = false;
        piece.line.points = sub_polyline(p, arc, kept_from, r0);
        accept(std::move(piece));
      }
      kept_from = r1;
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Chain merging: ends closer than the tolerance are linked, nearest pairs first, each end at
// most once; the links form paths and cycles, which become single strokes.

std::vector<Stroke> merge_chains(std::vector<Stroke> strokes, double tol) {
  const std::size_t n = strokes.size();
  std::vector<dvec2> ends(2 * n);
  std::vector<std::uint32_t> open_ends;
  for (std::size_t i = 0; i < n; ++i) {
    ends[2 * i] = start_of(strokes[i]);
    ends[2 * i + 1] = xy(strokes[i].line.points.back());
    if (!strokes[i].line.closed) {
      open_ends.push_back(std::uint32_t(2 * i));
      open_ends.push_back(std::uint32_t(2 * i + 1));
    }
  }
  PointGrid grid(ends, open_ends);
  struct Pair {
    double distance;
    std::uint32_t a, b;
  };
  std::vector<Pair> pairs;
  for (std::uint32_t e : open_ends) {
    const auto near = grid.k_nearest(ends[e], 4, [&](std::uint32_t o) { return o != e; });
    for (std::uint32_t o : near) {
      const double d = glm::length(ends[o] - ends[e]);
      if (d <= tol && e < o) pairs.push_back({d, e, o});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    return x.distance < y.distance || (x.distance == y.distance && x.a < y.a);
  });
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> link(2 * n, none);
  for (const Pair& p : pairs) {
    if (link[p.a] != none || link[p.b] != none) continue;
    if (p.a / 2 == p.b / 2 && strokes[p.a / 2].line.points.size() < 3) continue;
    link[p.a] = p.b;
    link[p.b] = p.a;
  }

  std::vector<bool> used(n, false);
  std::vector<Stroke> out;
  // Walks from stroke `first`, entered at end `entry` (0 start, 1 end), along the links.
  auto walk = [&](std::size_t first, std::uint32_t entry) {
    Stroke merged = strokes[first];
    merged.line.points.clear();
    merged.line.closed = false;
    std::size_t s = first;
    std::uint32_t in = entry;
    while (true) {
      used[s] = true;
      std::vector<glm::dvec3> pts = strokes[s].line.points;
      if (in == 1) std::reverse(pts.begin(), pts.end());
      for (const glm::dvec3& q : pts)
        if (merged.line.points.empty() || glm::length(xy(q) - xy(merged.line.points.back())) > 1e-9)
          merged.line.points.push_back(q);
      const std::uint32_t exit_end = std::uint32_t(2 * s + (1 - in));
      const std::uint32_t next = link[exit_end];
      if (next == none) break;
      if (used[next / 2]) {  // back where the walk began: a loop
        merged.line.closed = true;
        if (merged.line.points.size() > 1 &&
            glm::length(xy(merged.line.points.front()) - xy(merged.line.points.back())) <= tol)
          merged.line.points.pop_back();
        break;
      }
      s = next / 2;
      in = next % 2;
    }
    if (merged.line.closed && merged.line.points.size() < 3) merged.line.closed = false;
    out.push_back(std::move(merged));
  };
  for (std::size_t i = 0; i < n; ++i)
    if (!used[i] && (strokes[i].line.closed || link[2 * i] == none)) {
      if (strokes[i].line.closed) {
        used[i] = true;
        out.push_back(strokes[i]);
      } else {
        walk(i, 0);
      }
    } else if (!used[i] && link[2 * i + 1] == none) {
      walk(i, 1);
    }
  for (std::size_t i = 0; i < n; ++i)  // what is left is cycles
    if (!used[i]) walk(i, 0);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Ramer-Douglas-Peucker over points[first..last], marking the points to keep.

void rdp(const std::vector<glm::dvec3>& p, std::size_t first, std::size_t last, double tol,
         std::vector<bool>& keep) {
  std::vector<std::pair<std::size_t, std::size_t>> stack{{first, last}};
  keep[first] = keep[last] = true;
  while (!stack.empty()) {
    auto [a, b] = stack.back();
    stack.pop_back();
    double worst = -1;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const double d = distance_to_segment(xy(p[i]), xy(p[a]), xy(p[b]));
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (worst > tol) {
      keep[at] = true;
      stack.emplace_back(a, at);
      stack.emplace_back(at, b);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Ordering. Each path is a node with a start and an end point (a loop: one entry point, both).

struct Ordered {
  std::uint32_t path;
  bool reversed;
};

double travel(const std::vector<dvec2>& starts, const std::vector<dvec2>& ends,
              const std::vector<Ordered>& order, dvec2 home) {
  double sum = 0;
  dvec2 pen = home;
  for (const Ordered& o : order) {
    sum += glm::length((o.reversed ? ends[o.path] : starts[o.path]) - pen);
    pen = o.reversed ? starts[o.path] : ends[o.path];
  }
  return sum;
}

// Greedy nearest neighbour. Candidate points: both ends of open paths and every point of
// closed ones. Returns the order and, for loops, the chosen entry point index.
std::vector<Ordered> greedy_order(const std::vector<Stroke>& paths, dvec2 home,
                                  std::vector<std::size_t>& loop_entry) {
  std::vector<dvec2> points;
  std::vector<std::uint32_t> owner, which;  // path; 0 start, 1 end, 2+k loop point k
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const Polyline& l = paths[i].line;
    if (l.closed) {
      for (std::size_t k = 0; k < l.points.size(); ++k) {
        points.push_back(xy(l.points[k]));
        owner.push_back(std::uint32_t(i));
        which.push_back(std::uint32_t(2 + k));
      }
    } else {
      points.push_back(xy(l.points.front()));
      owner.push_back(std::uint32_t(i));
      which.push_back(0);
      points.push_back(xy(l.points.back()));
      owner.push_back(std::uint32_t(i));
      which.push_back(1);
    }
  }
  std::vector<std::uint32_t> live(points.size());
  for (std::size_t i = 0; i < live.size(); ++i) live[i] = std::uint32_t(i);
  PointGrid grid(points, live);
  std::vector<bool> done(paths.size(), false);
  auto alive = [&](std::uint32_t id) { return !done[owner[id]]; };

  std::vector<Ordered> order;
  order.reserve(paths.size());
  loop_entry.assign(paths.size(), 0);
  dvec2 pen = home;
  std::size_t live_points = points.size();
  while (order.size() < paths.size()) {
    // Rebuild when most entries are dead, so queries do not wade through empty cells.
    if (live_points * 4 < grid.built_count()) {
      live.clear();
      for (std::size_t i = 0; i < points.size(); ++i)
        if (alive(std::uint32_t(i))) live.push_back(std::uint32_t(i));
      grid.build(points, live);
    }
    const std::uint32_t id = grid.nearest(pen, alive);
    LW_CHECK(id != PointGrid::npos);
    const std::uint32_t path = owner[id];
    done[path] = true;
    const Polyline& l = paths[path].line;
    live_points -= l.closed ? l.points.size() : 2;
    if (l.closed) {
      loop_entry[path] = which[id] - 2;
      order.push_back({path, false});
      pen = points[id];
    } else {
      const bool reversed = which[id] == 1;
      order.push_back({path, reversed});
      pen = xy(reversed ? l.points.front() : l.points.back());
    }
  }
  return order;
}

// 2-opt on the open tour home -> path 0 -> ... -> path n-1: reversing positions a..b (and the
// direction of every path in it) swaps the travel edges e(a-1)->s(a), e(b)->s(b+1) for
// e(a-1)->e(b), s(a)->s(b+1). Candidates come from each end point's k nearest end points.
void two_opt(std::vector<Ordered>& order, const std::vector<dvec2>& starts,
             const std::vector<dvec2>& ends, dvec2 home, int neighbours, double seconds) {
  const std::size_t n = order.size();
  if (n < 3 || seconds <= 0) return;
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  // Point ids: 2p = path p's own start, 2p+1 its own end, 2n = home.
  std::vector<dvec2> points(2 * n + 1);
  for (std::size_t p = 0; p < n; ++p) {
    points[2 * p] = starts[p];
    points[2 * p + 1] = ends[p];
  }
  points[2 * n] = home;
  std::vector<std::uint32_t> ids(points.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = std::uint32_t(i);
  const PointGrid grid(points, ids);
  std::vector<std::vector<std::uint32_t>> near(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i)
    near[i] = grid.k_nearest(points[i], std::size_t(neighbours) + 1,
                             [&](std::uint32_t o) { return o / 2 != i / 2; });

  std::vector<std::size_t> position(n);
  for (std::size_t k = 0; k < n; ++k) position[order[k].path] = k;
  auto s = [&](std::size_t k) { return order[k].reversed ? ends[order[k].path] : starts[order[k].path]; };
  auto e = [&](std::ptrdiff_t k) {
    if (k < 0) return home;
    const Ordered& o = order[std::size_t(k)];
    return o.reversed ? starts[o.path] : ends[o.path];
  };
  auto dist = [](dvec2 x, dvec2 y) { return glm::length(x - y); };
  // Gain of reversing a..b (positive: shorter).
  auto gain = [&](std::size_t a, std::size_t b) {
    const dvec2 before = e(std::ptrdiff_t(a) - 1);
    double g = dist(before, s(a)) - dist(before, e(std::ptrdiff_t(b)));
    if (b + 1 < n) g += dist(e(std::ptrdiff_t(b)), s(b + 1)) - dist(s(a), s(b + 1));
    return g;
  };
  auto reverse = [&](std::size_t a, std::size_t b) {
    std::reverse(order.begin() + std::ptrdiff_t(a), order.begin() + std::ptrdiff_t(b) + 1);
    for (std::size_t k = a; k <= b; ++k) {
      order[k].reversed = !order[k].reversed;
      position[order[k].path] = k;
    }
  };
  // Where point id sits in the tour now: position and whether it is currently the path's end
  // (home counts as the end of position -1).
  auto role = [&](std::uint32_t id, std::ptrdiff_t& pos, bool& is_end) {
    if (id == 2 * n) {
      pos = -1;
      is_end = true;
      return;
    }
    const std::uint32_t path = id / 2;
    pos = std::ptrdiff_t(position[path]);
    is_end = (id % 2 == 1) != order[position[path]].reversed;
  };

  for (int pass = 0; pass < 50; ++pass) {
    bool improved = false;
    for (std::uint32_t x = 0; x < points.size(); ++x) {
      if ((x & 255) == 0 && Clock::now() > deadline) return;
      for (std::uint32_t y : near[x]) {
        std::ptrdiff_t px, py;
        bool x_end, y_end;
        role(x, px, x_end);
        role(y, py, y_end);
        if (x_end != y_end || px == py) continue;
        // Two ends: new edge e(lo) -> e(hi), reverse lo+1..hi. Two starts: new edge s(lo) ->
        // s(hi), reverse lo..hi-1.
        const std::ptrdiff_t lo = std::min(px, py), hi = std::max(px, py);
        const std::size_t a = std::size_t(x_end ? lo + 1 : lo), b = std::size_t(x_end ? hi : hi - 1);
        if (a > b || b >= n) continue;
        if (gain(a, b) > 1e-9) {
          reverse(a, b);
          improved = true;
        }
      }
    }
    if (!improved) return;
  }
}

std::size_t pen_key(const Stroke& s, PenLayers pens, std::vector<glm::vec4>& colours) {
  switch (pens) {
    case PenLayers::one: return 0;
    case PenLayers::by_type: return std::size_t(s.line.type);
    case PenLayers::by_type_and_visibility:
      return std::size_t(s.line.visible() ? kLineTypeCount : 0) + std::size_t(s.line.type);
    case PenLayers::by_colour: {
      auto it = std::find(colours.begin(), colours.end(), s.style.color);
      if (it != colours.end()) return std::size_t(it - colours.begin());
      colours.push_back(s.style.color);
      return colours.size() - 1;
    }
  }
  return 0;
}

std::string pen_label(std::size_t number, const Stroke& s, PenLayers pens) {
  std::string name;
  switch (pens) {
    case PenLayers::one: name = "lines"; break;
    case PenLayers::by_type: name = line_type_name(s.line.type); break;
    case PenLayers::by_type_and_visibility:
      name = std::string(line_type_name(s.line.type)) + (s.line.visible() ? " visible" : " hidden");
      break;
    case PenLayers::by_colour: name = "pen"; break;
  }
  return std::to_string(number) + " " + name;
}

double drawn_length(const std::vector<Stroke>& strokes) {
  double sum = 0;
  for (const Stroke& s : strokes) sum += polyline_length_2d(s.line);
  return sum;
}

// Orders one pen's paths; appends them to `out` in drawing order.
void order_paths(std::vector<Stroke> paths, const PlotterOptions& o, double seconds,
                 std::vector<Stroke>& out) {
  std::vector<std::size_t> loop_entry;
  std::vector<Ordered> order = greedy_order(paths, o.home_px, loop_entry);
  // Loops start at their chosen entry point from here on.
  for (std::size_t i = 0; i < paths.size(); ++i)
    if (paths[i].line.closed && loop_entry[i] > 0) {
      auto& p = paths[i].line.points;
      std::rotate(p.begin(), p.begin() + std::ptrdiff_t(loop_entry[i]), p.end());
    }
  std::vector<dvec2> starts(paths.size()), ends(paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    starts[i] = start_of(paths[i]);
    ends[i] = end_of(paths[i]);
  }
  const double greedy = travel(starts, ends, order, o.home_px);
  std::vector<Ordered> improved = order;
  two_opt(improved, starts, ends, o.home_px, std::max(o.two_opt_neighbours, 1), seconds);
  if (travel(starts, ends, improved, o.home_px) < greedy) order = std::move(improved);
  for (const Ordered& k : order) {
    Stroke s = std::move(paths[k.path]);
    // A loop starts and ends at its entry point either way round; only open paths turn.
    if (k.reversed && !s.line.closed) std::reverse(s.line.points.begin(), s.line.points.end());
    out.push_back(std::move(s));
  }
}

}  // namespace

PenLayers parse_pen_layers(const std::string& name) {
  if (name == "one") return PenLayers::one;
  if (name == "type") return PenLayers::by_type;
  if (name == "type-visibility") return PenLayers::by_type_and_visibility;
  if (name == "colour" || name == "color") return PenLayers::by_colour;
  throw InputError("pen layers \"" + name + "\": expected one, type, type-visibility or colour");
}

Polyline simplify_polyline(const Polyline& line, double tolerance_px) {
  const std::size_t n = line.points.size();
  if (tolerance_px <= 0 || n < 3) return line;
  std::vector<bool> keep(n + 1, false);
  Polyline out = line;
  out.points.clear();
  if (line.closed) {
    // Split the loop at point 0 and the point farthest from it; simplify both halves.
    std::vector<glm::dvec3> p = line.points;
    p.push_back(p.front());
    std::size_t far = 1;
    for (std::size_t i = 1; i < n; ++i)
      if (glm::length(xy(p[i]) - xy(p[0])) > glm::length(xy(p[far]) - xy(p[0]))) far = i;
    rdp(p, 0, far, tolerance_px, keep);
    rdp(p, far, n, tolerance_px, keep);
    for (std::size_t i = 0; i < n; ++i)
      if (keep[i]) out.points.push_back(p[i]);
    if (out.points.size() < 3) return line;  // a loop needs three points to stay a loop
  } else {
    rdp(line.points, 0, n - 1, tolerance_px, keep);
    for (std::size_t i = 0; i < n; ++i)
      if (keep[i]) out.points.push_back(line.points[i]);
  }
  return out;
}

std::vector<Stroke> split_dashes(const Stroke& stroke) { return dash_pieces(stroke); }

double pen_up_distance(const std::vector<Stroke>& strokes, const std::vector<SvgLayer>& layers,
                       glm::dvec2 home) {
  double sum = 0;
  for (const SvgLayer& layer : layers) {
    dvec2 pen = home;
    for (std::size_t i : layer.strokes) {
      if (strokes[i].line.points.empty()) continue;
      sum += glm::length(start_of(strokes[i]) - pen);
      pen = end_of(strokes[i]);
    }
  }
  return sum;
}

double pen_up_distance(const std::vector<Stroke>& strokes, glm::dvec2 home) {
  SvgLayer all;
  for (std::size_t i = 0; i < strokes.size(); ++i) all.strokes.push_back(i);
  return pen_up_distance(strokes, {all}, home);
}

PlotPlan plan_plot(const std::vector<Stroke>& input, const PlotterOptions& o, PlotterReport* report) {
  LW_CHECK(o.mm_per_px > 0);
  const auto started = Clock::now();
  const double px = 1.0 / o.mm_per_px;  // px per mm

  // Pen layers, in key order, each keeping the input order; dashes become paths here.
  std::vector<glm::vec4> colours;
  std::vector<std::vector<Stroke>> pens;
  std::vector<Stroke> representative;  // names the layer
  std::vector<std::size_t> keys;
  for (const Stroke& drawn : input) {
    if (drawn.line.points.size() < 2) continue;
    // A pen draws one width along plain polylines: the paths below are cut, merged and
    // reversed, which a width profile or a fitted curve would not follow.
    Stroke s{drawn.line, drawn.style, {}, {}};
    const std::size_t key = pen_key(s, o.pens, colours);
    auto it = std::find(keys.begin(), keys.end(), key);
    if (it == keys.end()) {
      keys.push_back(key);
      pens.emplace_back();
      representative.push_back(s);
      it = keys.end() - 1;
    }
    std::vector<Stroke>& pen = pens[std::size_t(it - keys.begin())];
    if (o.dashes_as_paths) {
      for (Stroke& piece : dash_pieces(s)) pen.push_back(std::move(piece));
    } else {
      pen.push_back(s);
      pen.back().style.dash_px.clear();
    }
  }
  std::vector<std::size_t> by_key(keys.size());
  for (std::size_t i = 0; i < by_key.size(); ++i) by_key[i] = i;
  std::sort(by_key.begin(), by_key.end(), [&](auto a, auto b) { return keys[a] < keys[b]; });

  PlotterReport r;
  PlotPlan plan;
  std::vector<Stroke> before;
  std::vector<SvgLayer> before_layers;
  for (std::size_t number = 0; number < by_key.size(); ++number) {
    std::vector<Stroke>& paths = pens[by_key[number]];
    const std::string label = pen_label(number + 1, representative[by_key[number]], o.pens);
    SvgLayer before_layer{label, {}};
    for (const Stroke& s : paths) {
      before_layer.strokes.push_back(before.size());
      before.push_back(s);
    }
    before_layers.push_back(std::move(before_layer));

    paths = remove_overlaps(std::move(paths), o.overlap_tolerance_mm * px,
                            std::sin(radians(o.overlap_angle_degrees)),
                            o.min_overlap_mm * px);
    paths = merge_chains(std::move(paths), o.merge_tolerance_mm * px);
    for (Stroke& s : paths) s.line = simplify_polyline(s.line, o.simplify_tolerance_mm * px);

    SvgLayer layer{label, {}};
    const std::size_t first = plan.strokes.size();
    const double share = o.two_opt_seconds / double(by_key.size());
    order_paths(std::move(paths), o, share, plan.strokes);
    for (std::size_t i = first; i < plan.strokes.size(); ++i) layer.strokes.push_back(i);
    plan.layers.push_back(std::move(layer));
  }

  r.paths_before = input.size();
  r.paths_after = plan.strokes.size();
  r.pen_up_before_mm = pen_up_distance(before, before_layers, o.home_px) * o.mm_per_px;
  r.pen_up_after_mm = pen_up_distance(plan.strokes, plan.layers, o.home_px) * o.mm_per_px;
  r.pen_down_before_mm = drawn_length(before) * o.mm_per_px;
  r.pen_down_after_mm = drawn_length(plan.strokes) * o.mm_per_px;
  r.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  if (report) *report = r;
  return plan;
}

std::string describe(const PlotterReport& r) {
  char buffer[256];
  const double change = r.pen_up_before_mm > 0 ? 100.0 * (r.pen_up_after_mm / r.pen_up_before_mm - 1.0) : 0.0;
  std::snprintf(buffer, sizeof buffer,
                "plotter: %zu -> %zu paths, pen-up %.3f m -> %.3f m (%+.1f%%), drawn %.3f m -> %.3f m, %.2f s",
                r.paths_before, r.paths_after, r.pen_up_before_mm / 1000.0, r.pen_up_after_mm / 1000.0,
                change, r.pen_down_before_mm / 1000.0, r.pen_down_after_mm / 1000.0, r.seconds);
  return buffer;
}

std::string plotter_svg_document(const PlotPlan& plan, const SvgOptions& options, double pen_width_mm) {
  std::vector<Stroke> strokes = plan.strokes;
  for (Stroke& s : strokes) {
    s.style.width_px = pen_width_mm / options.mm_per_px;
    s.style.dash_px.clear();
    s.style.color.a = 1.0f;
    s.widths_px.clear();  // a pen draws one width
    s.curve.clear();
  }
  SvgOptions o = options;
  o.underlay_png.clear();
  return svg_document(strokes, plan.layers, o);
}

void write_plotter_svg(const std::filesystem::path& path, const PlotPlan& plan,
                       const SvgOptions& options, double pen_width_mm) {
  write_text_atomically(path, plotter_svg_document(plan, options, pen_width_mm));
}

}  // namespace lw
