#include "lines/plot_paths.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "lines/point_grid.h"
#include "lines/segment_grid.h"

namespace lw {

namespace {

using glm::dvec2;

dvec2 xy(const glm::dvec3& p) { return {p.x, p.y}; }

double cross(dvec2 a, dvec2 b) { return a.x * b.y - a.y * b.x; }

double distance_to_segment(dvec2 q, dvec2 a, dvec2 b) {
  const dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(q - (a + t * ab));
}

// The points of a line with the closing point repeated, so every segment is (i, i+1).
std::vector<glm::dvec3> open_points(const Polyline& line) {
  std::vector<glm::dvec3> p = line.points;
  if (line.closed && p.size() > 2) p.push_back(p.front());
  return p;
}

}  // namespace

dvec2 path_start(const Stroke& s) { return xy(s.line.points.front()); }
dvec2 path_end(const Stroke& s) { return s.line.closed ? path_start(s) : xy(s.line.points.back()); }

// ---------------------------------------------------------------------------------------------
// Dashes.

std::vector<Stroke> split_dashes(const Stroke& stroke) {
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

namespace {

// ---------------------------------------------------------------------------------------------
// Overlap removal: a hash grid of accepted segments; samples of each new path that lie on an
// accepted, parallel segment are drawn already.

class AcceptedSegments {
 public:
  // Cells at least twice the tolerance: every segment within it of a point is met.
  explicit AcceptedSegments(double cell) : grid_(cell) {}

  void insert(dvec2 a, dvec2 b) {
    grid_.insert(std::uint32_t(segments_.size()), a, b);
    segments_.push_back({a, b});
  }

  // Whether q lies within tol of an accepted segment whose direction is within the angle of d.
  bool covers(dvec2 q, dvec2 direction, double tol, double sin_angle) const {
    bool hit = false;
    grid_.for_each_near(q, [&](std::uint32_t id) {
      const auto& [a, b] = segments_[id];
      const double len = glm::length(b - a);
      if (len <= 0) return false;
      if (std::abs(cross(direction, (b - a) / len)) > sin_angle) return false;
      hit = distance_to_segment(q, a, b) <= tol;
      return hit;
    });
    return hit;
  }

 private:
  std::vector<std::pair<dvec2, dvec2>> segments_;
  SegmentGrid grid_;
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

}  // namespace

std::vector<Stroke> remove_overlaps(std::vector<Stroke> strokes, double tol, double sin_angle,
                                    double min_overlap) {
  // Longest first: the long paths are kept whole and the short repeats of them go.
  std::vector<double> lengths(strokes.size());
  for (std::size_t i = 0; i < strokes.size(); ++i) lengths[i] = polyline_length_2d(strokes[i].line);
  std::vector<std::size_t> order(strokes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return lengths[a] > lengths[b]; });

  AcceptedSegments index(std::max(2.0 * tol, 2.0));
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
    ends[2 * i] = path_start(strokes[i]);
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


namespace {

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

}  // namespace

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

}  // namespace lw
