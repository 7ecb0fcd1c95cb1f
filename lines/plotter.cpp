#include "lines/plotter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>

#include "geometry/error.h"
#include "geometry/math.h"
#include "lines/line_types.h"
#include "lines/plot_paths.h"
#include "lines/point_grid.h"

namespace lw {

namespace {

using glm::dvec2;
using Clock = std::chrono::steady_clock;

dvec2 xy(const glm::dvec3& p) { return {p.x, p.y}; }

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

// Added to the pen key of whole dashed paths (dashes_as_paths false): past every pen's key.
constexpr std::size_t kDashedLayerKey = std::size_t(1) << 20;

std::size_t pen_key(const Stroke& s, PenLayers pens, std::vector<glm::vec4>& colours) {
  switch (pens) {
    case PenLayers::one: return 0;
    case PenLayers::by_type: return std::size_t(s.line.type);
    case PenLayers::by_type_and_visibility:
      return std::size_t(s.line.visible() ? kLineTypeCount : 0) + std::size_t(s.line.type);
    case PenLayers::by_line_set: return std::size_t(s.line_set + 1);  // -1 (no set) first
    case PenLayers::automatic: break;  // resolved by plan_plot
    case PenLayers::by_colour: {
      auto it = std::find(colours.begin(), colours.end(), s.style.color);
      if (it != colours.end()) return std::size_t(it - colours.begin());
      colours.push_back(s.style.color);
      return colours.size() - 1;
    }
  }
  return 0;
}

std::string pen_label(std::size_t number, const Stroke& s, PenLayers pens, const std::vector<std::string>& set_names) {
  std::string name;
  switch (pens) {
    case PenLayers::by_line_set:
      name = s.line_set >= 0 && std::size_t(s.line_set) < set_names.size() ? set_names[std::size_t(s.line_set)] : "lines";
      break;
    case PenLayers::automatic:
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
    starts[i] = path_start(paths[i]);
    ends[i] = path_end(paths[i]);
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
  if (name == "set") return PenLayers::by_line_set;
  if (name == "auto") return PenLayers::automatic;
  throw InputError("pen layers \"" + name + "\": expected one, type, type-visibility, colour or set");
}

double pen_up_distance(const std::vector<Stroke>& strokes, const std::vector<SvgLayer>& layers,
                       glm::dvec2 home) {
  double sum = 0;
  for (const SvgLayer& layer : layers) {
    dvec2 pen = home;
    for (std::size_t i : layer.strokes) {
      if (strokes[i].line.points.empty()) continue;
      sum += glm::length(path_start(strokes[i]) - pen);
      pen = path_end(strokes[i]);
    }
  }
  return sum;
}

double pen_up_distance(const std::vector<Stroke>& strokes, glm::dvec2 home) {
  SvgLayer all;
  for (std::size_t i = 0; i < strokes.size(); ++i) all.strokes.push_back(i);
  return pen_up_distance(strokes, {all}, home);
}

PlotPlan plan_plot(const std::vector<Stroke>& input, const PlotterOptions& options, PlotterReport* report) {
  LW_CHECK(options.mm_per_px > 0);
  PlotterOptions o = options;
  if (o.pens == PenLayers::automatic) o.pens = o.set_names.empty() ? PenLayers::one : PenLayers::by_line_set;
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
    Stroke s{drawn.line, drawn.style, {}, {}, drawn.line_set};
    // Whole dashed paths go in their own layer: merging one with a solid path would lose its
    // pattern, or dash the solid one.
    const bool whole_dashed = !o.dashes_as_paths && !s.style.dash_px.empty();
    const std::size_t key = pen_key(s, o.pens, colours) + (whole_dashed ? kDashedLayerKey : 0);
    auto it = std::find(keys.begin(), keys.end(), key);
    if (it == keys.end()) {
      keys.push_back(key);
      pens.emplace_back();
      representative.push_back(s);
      it = keys.end() - 1;
    }
    std::vector<Stroke>& pen = pens[std::size_t(it - keys.begin())];
    if (o.dashes_as_paths) {
      for (Stroke& piece : split_dashes(s)) pen.push_back(std::move(piece));
    } else {
      pen.push_back(s);  // solid, or dashed with its pattern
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
    std::string label = pen_label(number + 1, representative[by_key[number]], o.pens, o.set_names);
    if (keys[by_key[number]] >= kDashedLayerKey) label += " dashed";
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

}  // namespace lw
