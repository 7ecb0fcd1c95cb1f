#include "lines/visibility.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "geometry/error.h"
#include "geometry/math.h"
#include "lines/exact_hit.h"
#include "lines/occluder_grid.h"
#include "lines/strand_cleanup.h"

namespace lw {

namespace {

using namespace detail;

// ---------------------------------------------------------------------------------------------
// Faces around vertices, for the neighbour rule (only for the vertices features touch)

struct VertexFans {
  std::vector<std::uint32_t> slot;     // #V: index into offsets, or kNone
  std::vector<std::uint32_t> offsets;  // CSR
  std::vector<std::uint32_t> faces;

  std::span<const std::uint32_t> fan(std::uint32_t v) const {
    const std::uint32_t s = slot[v];
    if (s == kNone) return {};
    return {faces.data() + offsets[s], faces.data() + offsets[s + 1]};
  }
};

// The vertices whose fans a feature's neighbour rule looks at; for a smooth contour edge
// (VisibilityOptions::smooth_features), all corners of its faces.
template <typename Fn>
void for_each_neighbor_vertex(const ViewSurface& surface, const FeatureEdge& f, bool smooth, Fn&& fn) {
  if (f.edge != kNoEdge && smooth) {
    for (const std::uint32_t face : surface.faces_of(f.edge))
      for (int k = 0; k < 3; ++k) fn(surface.triangle(face)[k]);
    return;
  }
  if (f.edge != kNoEdge) {
    fn(surface.edge(f.edge).v0);
    fn(surface.edge(f.edge).v1);
    return;
  }
  for (const std::uint32_t face : f.faces)
    if (face != kNoFace)
      for (int k = 0; k < 3; ++k) fn(surface.triangle(face)[k]);
}

VertexFans build_fans(const ViewSurface& surface, std::span<const FeatureEdge> features,
                      std::span<const std::uint8_t> smooth) {
  VertexFans fans;
  fans.slot.assign(surface.vertex_count(), kNone);
  std::uint32_t used = 0;
  for (std::size_t i = 0; i < features.size(); ++i)
    for_each_neighbor_vertex(surface, features[i], !smooth.empty() && smooth[i], [&](std::uint32_t v) {
      if (fans.slot[v] == kNone) fans.slot[v] = used++;
    });
  // A degenerate triangle may name a vertex twice: list it once in that vertex's fan.
  auto distinct = [](const glm::uvec3& t, int k) { return k == 0 || (t[k] != t[0] && (k == 1 || t[2] != t[1])); };
  // The (slot, face) pairs of every face of the surface (ViewSurface::for_each_face's order), found
  // in blocks in parallel: a serial pass over a million faces, twice, was most of visibility's
  // setup. Joined in block order, each fan lists its faces in ascending order as before.
  constexpr std::uint32_t kBlock = 16384;
  const auto face_count = std::uint32_t(surface.face_count());
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> parts((face_count + kBlock - 1) / kBlock);
  tbb::parallel_for(std::size_t(0), parts.size(), [&](std::size_t b) {
    const std::uint32_t end = std::min(face_count, std::uint32_t(b + 1) * kBlock);
    for (std::uint32_t f = std::uint32_t(b) * kBlock; f < end; ++f) {
      if (surface.replaced(f)) continue;
      const glm::uvec3 t = surface.triangle(f);
      for (int k = 0; k < 3; ++k)
        if (const std::uint32_t s = fans.slot[t[k]]; s != kNone && distinct(t, k)) parts[b].emplace_back(s, f);
    }
  });
  fans.offsets.assign(std::size_t(used) + 1, 0);
  for (const auto& part : parts)
    for (const auto& [s, f] : part) ++fans.offsets[s + 1];
  for (std::size_t s = 0; s < used; ++s) fans.offsets[s + 1] += fans.offsets[s];
  fans.faces.resize(fans.offsets[used]);
  std::vector<std::uint32_t> fill(fans.offsets.begin(), fans.offsets.end() - 1);
  for (const auto& part : parts)
    for (const auto& [s, f] : part) fans.faces[fill[s]++] = f;
  return fans;
}

// ---------------------------------------------------------------------------------------------
// Per-feature work

struct Context {
  const ViewSurface& surface;
  const RayScene& scene;
  const Camera& camera;
  const VisibilityOptions& options;
  Projector projector;
  Frustum frustum;
  std::vector<Segment2> occluders;
  Grid grid;
  VertexFans fans;
  glm::dvec3 eye{0.0}, forward{0.0};
  double near_plane = 0;
  double origin_offset = 0, neighbor_ignore = 0;
  double tol_px = 0;     // image-space tolerance for end points lying on a segment
  double depth_tol = 0;  // orthographic: depths closer than this are the same
  int qi_cap = 1;     // QI is counted up to this
  // Only visible/hidden is asked for, and every mesh is closed, consistently wound and wholly
  // beyond the near plane: then a ray leaving an edge into the back of all its faces starts
  // inside a solid and must leave it again before reaching the eye, so the edge is hidden.
  bool hidden_when_back_facing = false;
};

// The faces a feature's rays ignore outright, and the neighbour faces ignored only near the
// ray origin.
struct IgnoreSets {
  std::vector<std::uint32_t> own;  // own faces
  std::vector<std::uint32_t> all;  // own faces and their vertex neighbours (but see `hubs`)
  // Neighbour vertices whose fans are too large to list (a fan of 100k slivers around one
  // corner): their faces are left out of `all` and recognised by their corners instead.
  std::vector<std::uint32_t> hubs;
  bool whole_ray = false;  // neighbours ignored along the whole ray (VisibilityOptions::smooth_features)
};

// Fans larger than this are not copied into a feature's ignore list: with many features at one
// such vertex, copying would be quadratic, and so would the linear search through the list
// that the ray filter does. Ordinary vertices have a few dozen faces at most.
constexpr std::size_t kMaxListedFan = 512;

// Per-thread buffers, reused from feature to feature.
struct Scratch {
  IgnoreSets ignore;
  std::vector<double> ts;
  std::vector<double> cuts;  // the pieces' ends, from ts
  std::vector<std::uint32_t> candidates;
  std::vector<std::uint32_t> stamp;  // per occluder: 1 + the last feature that listed it
  std::vector<std::uint32_t> nodes;  // quadtree squares still to look at
};

void fill_ignore_sets(const Context& ctx, const FeatureEdge& f, bool smooth, IgnoreSets& s) {
  s.own.clear();
  s.all.clear();
  if (f.edge != kNoEdge) {
    const auto faces = ctx.surface.faces_of(f.edge);
    s.own.assign(faces.begin(), faces.end());
  }
  for (const std::uint32_t face : f.faces)
    if (face != kNoFace) s.own.push_back(face);
  // An input face the patch replaced (an intersection line's, say) is never hit: its new faces
  // are the feature's own instead.
  for (std::size_t i = 0, n = s.own.size(); i < n; ++i)
    if (ctx.surface.replaced(s.own[i])) ctx.surface.for_each_new_face_of(s.own[i], [&](std::uint32_t g) { s.own.push_back(g); });
  std::sort(s.own.begin(), s.own.end());
  s.own.erase(std::unique(s.own.begin(), s.own.end()), s.own.end());
  s.all = s.own;
  s.hubs.clear();
  s.whole_ray = smooth;
  for_each_neighbor_vertex(ctx.surface, f, smooth, [&](std::uint32_t v) {
    const auto fan = ctx.fans.fan(v);
    if (fan.size() > kMaxListedFan)
      s.hubs.push_back(v);
    else
      s.all.insert(s.all.end(), fan.begin(), fan.end());
  });
  std::sort(s.all.begin(), s.all.end());
  s.all.erase(std::unique(s.all.begin(), s.all.end()), s.all.end());
}

// Bounds on loops that a hostile mesh could otherwise keep going: hits walked past hub fans per
// ray (each a surface or a hub face; QI beyond a few is never asked for), surfaces one feature
// segment may pierce (splits beyond that change nothing a drawing shows), and bisection steps,
// which halve a piece to 1e-3 px long before 48 (a 4096 px piece needs 22).
constexpr int kMaxHubHits = 256;
constexpr int kMaxPierces = 64;
constexpr int kMaxBisections = 48;

// count_hits(ray, ignore.all) when some neighbour fans were too large to list: hit after hit,
// passing over faces with a corner at one of the hubs. Hits closer together than count_hits'
// one-surface distance (1e-6 of the scene radius) are one surface, as there.
int count_hits_past_hubs(const Context& ctx, const IgnoreSets& ignore, Ray ray, int max_count) {
  const double same_surface = ctx.scene.same_surface_distance();
  const ExactHitContext ignores{&ctx.surface, ignore.all, ignore.hubs};
  int count = 0;
  double last = -1.0;
  for (int k = 0; k < kMaxHubHits && count < max_count && ray.tmin < ray.tmax; ++k) {
    const std::optional<RayHit> hit = ctx.scene.intersect(ray, ignore.all, HitCheck{accept_exact_hit, &ignores});
    if (!hit) break;
    const glm::uvec3 t = ctx.surface.triangle(hit->triangle);
    const bool at_hub = std::any_of(ignore.hubs.begin(), ignore.hubs.end(),
                                    [&](std::uint32_t v) { return t.x == v || t.y == v || t.z == v; });
    if (!at_hub && (last < 0 || hit->t - last > same_surface)) {
      ++count;
      last = hit->t;
    }
    ray.tmin = std::max(hit->t, ray.tmin) + same_surface;
  }
  return count;
}

// Quantitative invisibility of world point p (see the header for what is ignored).
int qi_at(const Context& ctx, const IgnoreSets& ignore, const glm::dvec3& p) {
  const double depth = glm::dot(ctx.forward, p - ctx.eye);
  Ray ray;
  ray.origin = p;
  double rate;  // depth lost per unit of ray length
  if (ctx.camera.projection == Projection::perspective) {
    ray.direction = glm::normalize(ctx.eye - p);
    rate = -glm::dot(ray.direction, ctx.forward);
  } else {
    ray.direction = -ctx.forward;
    rate = 1.0;
  }
  ray.tmin = ctx.origin_offset;
  ray.tmax = rate > 0 ? (depth - ctx.near_plane) / rate : 0.0;
  if (ray.tmax <= ray.tmin) return 0;
  // Beyond neighbor_ignore every face but the own ones counts; before it, the neighbours do
  // not either. Two queries, so Embree merges hits at one distance into one surface in each.
  const double split = ignore.whole_ray ? ray.tmax : std::clamp(ctx.neighbor_ignore, ray.tmin, ray.tmax);
  if (ignore.hubs.empty() && split > ray.tmin && split < ray.tmax) {
    // Both parts in one walk of the BVH (the near one alone took a fifth of visibility's time).
    const ExactHitContext far_ignores{&ctx.surface, ignore.own, {}};
    const ExactHitContext near_ignores{&ctx.surface, ignore.all, {}};
    return ctx.scene.count_hits_split(ray, split, ignore.all, HitCheck{accept_exact_hit, &near_ignores}, ignore.own,
                                      HitCheck{accept_exact_hit, &far_ignores}, ctx.qi_cap);
  }
  Ray far = ray;
  far.tmin = split;
  const ExactHitContext far_ignores{&ctx.surface, ignore.own, {}};
  int count = ctx.scene.count_hits(far, ignore.own, ctx.qi_cap, HitCheck{accept_exact_hit, &far_ignores});
  if (count < ctx.qi_cap && split > ray.tmin) {
    Ray near = ray;
    near.tmax = split;
    const ExactHitContext near_ignores{&ctx.surface, ignore.all, ignore.hubs};
    count += ignore.hubs.empty()
                 ? ctx.scene.count_hits(near, ignore.all, ctx.qi_cap - count, HitCheck{accept_exact_hit, &near_ignores})
                 : count_hits_past_hubs(ctx, ignore, near, ctx.qi_cap - count);
  }
  return count;
}


// Image-space splits of [lo, hi]: crossings with occluders and occluder ends lying on it.
void add_crossing_splits(const Context& ctx, const FeatureEdge& f, std::uint32_t feature, double lo, double hi,
                         Scratch& scratch, FeatureResult& result) {
  std::vector<double>& ts = scratch.ts;
  if (ctx.occluders.empty()) return;
  const ImagePoint pa = ctx.projector.project(point_at(f, lo)), pb = ctx.projector.project(point_at(f, hi));
  const glm::dvec2 p0 = xy(pa), d = xy(pb) - xy(pa);
  const double len = glm::length(d);
  if (!(len > ctx.tol_px)) return;  // seen end-on: no room for a split that matters
  const double s_tol = ctx.tol_px / len;

  // A fraction s of the image segment is a fraction u of the 3D one: perspective-correct, since
  // 1/depth interpolates linearly in the image.
  auto to_t = [&](double s) {
    double u = s;
    if ((ctx.camera.projection == Projection::perspective)) u = s * pa.depth / ((1.0 - s) * pb.depth + s * pa.depth);
    return lo + u * (hi - lo);
  };

  std::vector<std::uint32_t>& candidates = scratch.candidates;
  candidates.clear();
  if (scratch.stamp.size() != ctx.occluders.size()) scratch.stamp.assign(ctx.occluders.size(), 0);
  // Without a branch: in dense regions most occluders were already listed from an earlier
  // cell, unpredictably, and the mispredictions would cost more than the stores.
  auto take = [&](std::span<const std::uint32_t> items) {
    std::size_t n = candidates.size();
    candidates.resize(n + items.size());
    for (const std::uint32_t o : items) {
      candidates[n] = o;
      n += scratch.stamp[o] != feature + 1;
      scratch.stamp[o] = feature + 1;
    }
    candidates.resize(n);
  };
  // A square all of whose occluders end where the feature does: two image segments from one
  // point meet nowhere else (unless collinear), so none of them can split it.
  auto ends_at_all = [&](const QuadNode& node) {
    for (int k = 0; k < node.shared_ends; ++k)
      if (node.shared_end[std::size_t(k)] == f.a || node.shared_end[std::size_t(k)] == f.b) return true;
    return false;
  };
  const Grid& grid = ctx.grid;
  std::vector<std::uint32_t>& nodes = scratch.nodes;
  grid.for_each_cell(xy(pa), xy(pb), [&](std::size_t c) {
    const std::uint32_t* cell_items = grid.items.data() + grid.offsets[c];
    if (grid.count(c) <= kCrowdedCell) return take({cell_items, grid.count(c)});
    nodes.assign(1, grid.crowded_root(c));
    while (!nodes.empty()) {
      const QuadNode& node = grid.quad_nodes[nodes.back()];
      nodes.pop_back();
      double s0, s1;
      if (!clip_to_square(xy(pa), xy(pb), node.lo, node.size, grid.pad(), s0, s1) || ends_at_all(node)) continue;
      if (!node.is_leaf()) {
        for (std::uint32_t k = 0; k < 4; ++k) nodes.push_back(node.child + k);
      } else if (!node.saturated) {
        take({grid.quad_items.data() + node.begin, node.end - node.begin});
      } else if (clip_to_square(xy(pa), xy(pb), node.lo, node.size, 0.0, s0, s1)) {
        // Too many occluders in too small a square: no pair tests, but the part of the feature
        // inside it becomes a piece of its own, with its own ray.
        for (const double s : {s0, s1})
          if (s > s_tol && s < 1.0 - s_tol) {
            ts.push_back(to_t(s));
            ++result.crowded_splits;
          }
      }
    }
  });
  result.crossing_tests += candidates.size();

  for (const std::uint32_t i : candidates) {
    const Segment2& o = ctx.occluders[i];
    if ((o.a == f.a && o.b == f.b) || (o.a == f.b && o.b == f.a)) continue;  // the feature itself
    // Sharing an end point, the two meet only there, unless collinear: then only an end of
    // the occluder can lie on the feature.
    const bool shares_end = o.a == f.a || o.a == f.b || o.b == f.a || o.b == f.b;
    const glm::dvec2 e = o.q - o.p;
    const double elen = glm::length(e);
    const double denom = cross2(d, e);
    const glm::dvec2 w = o.p - p0;
    if (!shares_end && std::abs(denom) > 1e-12 * len * elen) {
      const double s = cross2(w, e) / denom, r = cross2(w, d) / denom;
      const double r_tol = elen > 0 ? ctx.tol_px / elen : 0.0;
      if (s > s_tol && s < 1.0 - s_tol && r >= -r_tol && r <= 1.0 + r_tol) {
        // An occluder behind the feature at the crossing cannot change what covers it: the
        // sheets that end at that contour or border lie at its depth there.
        // Perspective: 1 / depth is linear along an image segment; orthographic: depth is.
        const double rc = std::clamp(r, 0.0, 1.0);
        if ((ctx.camera.projection == Projection::perspective)) {
          const double inv_feature = (1.0 - s) / pa.depth + s / pb.depth;
          const double inv_occluder = (1.0 - rc) / o.depth_p + rc / o.depth_q;
          if (inv_occluder < inv_feature * (1.0 - 1e-9)) continue;
        } else {
          const double zf = (1.0 - s) * pa.depth + s * pb.depth;
          const double zo = (1.0 - rc) * o.depth_p + rc * o.depth_q;
          if (zo > zf + ctx.depth_tol) continue;
        }
        ts.push_back(to_t(s));
        ++result.crossing_splits;
        continue;
      }
    }
    // Occluder ends on the feature: T-junctions ending on it and collinear overlaps.
    for (const glm::dvec2& q : {o.p, o.q}) {
      const glm::dvec2 v = q - p0;
      const double s = glm::dot(v, d) / (len * len);
      if (s > s_tol && s < 1.0 - s_tol && std::abs(cross2(d, v)) / len <= ctx.tol_px) {
        ts.push_back(to_t(s));
        ++result.crossing_splits;
      }
    }
  }
}

// Where the segment [lo, hi] passes through a triangle that is not its own.
void add_pierce_splits(const Context& ctx, const FeatureEdge& f, const IgnoreSets& ignore, double lo, double hi,
                       std::vector<double>& ts, FeatureResult& result) {
  const double length = glm::length(f.b - f.a) * (hi - lo);
  if (!(length > 0)) return;
  const double eps = std::min(0.25, ctx.origin_offset / length);  // in units of [lo, hi]
  Ray ray;
  ray.origin = point_at(f, lo);
  ray.direction = point_at(f, hi) - ray.origin;
  ray.tmin = eps;
  ray.tmax = 1.0 - eps;
  for (int k = 0; k < kMaxPierces && ray.tmin < ray.tmax; ++k) {
    const std::optional<RayHit> hit = ctx.scene.intersect(ray, ignore.own);
    if (!hit) break;
    ts.push_back(lo + hit->t * (hi - lo));
    ++result.pierce_splits;
    ray.tmin = hit->t + eps;
  }
}

double length_px(const Context& ctx, const FeatureEdge& f, double t0, double t1) {
  return glm::length(xy(ctx.projector.project(point_at(f, t1))) - xy(ctx.projector.project(point_at(f, t0))));
}

// The piece [t0, t1] with QI from its midpoint ray, checked (when long enough) by rays at 9.17%
// and 90.83%; where they disagree, bisection finds the change and the piece is split there.
void resolve_piece(const Context& ctx, const FeatureEdge& f, const IgnoreSets& ignore, double t0, double t1,
                   FeatureResult& result) {
  const double len = length_px(ctx, f, t0, t1);
  const double tm = 0.5 * (t0 + t1);
  const int qm = qi_at(ctx, ignore, point_at(f, tm));
  ++result.rays;
  if (!ctx.options.verify_ends || len <= ctx.options.verify_min_px) {
    result.pieces.push_back({t0, t1, qm, len});
    return;
  }
  // Not at round fractions: test scenes put edges and vertices at round places.
  const double ta = t0 + 0.0917 * (t1 - t0), tb = t0 + 0.9083 * (t1 - t0);
  const std::array<double, 3> st{ta, tm, tb};
  const std::array<int, 3> sq{qi_at(ctx, ignore, point_at(f, ta)), qm, qi_at(ctx, ignore, point_at(f, tb))};
  result.rays += 2;
  if (sq[0] == qm && sq[2] == qm) {
    result.pieces.push_back({t0, t1, qm, len});
    return;
  }
  ++result.disagreements;
  std::vector<double> cuts{t0};
  for (std::size_t i = 0; i + 1 < 3; ++i) {
    if (sq[i] == sq[i + 1]) continue;
    double lo = st[i], hi = st[i + 1];
    for (int k = 0; k < kMaxBisections && length_px(ctx, f, lo, hi) > 1e-3; ++k) {
      const double mid = 0.5 * (lo + hi);
      const int q = qi_at(ctx, ignore, point_at(f, mid));
      ++result.rays;
      (q == sq[i] ? lo : hi) = mid;
    }
    cuts.push_back(0.5 * (lo + hi));
  }
  cuts.push_back(t1);
  // Each part takes the QI of its own midpoint, not of the sample that led to it: a sample
  // that happened to graze an edge must not label a whole part.
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const int q = qi_at(ctx, ignore, point_at(f, 0.5 * (cuts[i] + cuts[i + 1])));
    ++result.rays;
    result.pieces.push_back({cuts[i], cuts[i + 1], q, length_px(ctx, f, cuts[i], cuts[i + 1])});
  }
}

// A mesh edge whose faces all face away from the eye, seen from anywhere along it.
bool faces_away(const Context& ctx, const FeatureEdge& f) {
  if (f.edge == kNoEdge) return false;
  const TopoEdge& e = ctx.surface.edge(f.edge);
  if (!e.is_manifold() || !e.consistent) return false;
  for (const std::uint32_t face : ctx.surface.faces_of(f.edge)) {
    const glm::dvec3& n = ctx.surface.face_normal(face);
    if (n == glm::dvec3(0.0)) return false;
    // The face's plane, not the edge, decides: dot(n, p - eye) is the same for all its points.
    const double away = (ctx.camera.projection == Projection::perspective) ? glm::dot(n, ctx.surface.corner(face, 0) - ctx.eye)
                                                  : glm::dot(n, ctx.forward);
    if (!(away > 0)) return false;
  }
  return true;
}

FeatureResult process_feature(const Context& ctx, const FeatureEdge& f, std::uint32_t feature, Scratch& scratch) {
  FeatureResult result;
  double lo, hi;
  if (f.a == f.b || !clip_segment(ctx.frustum, f.a, f.b, lo, hi)) return result;
  result.in_view = true;
  result.t_lo = lo, result.t_hi = hi;
  const bool smooth = !ctx.options.smooth_features.empty() && ctx.options.smooth_features[feature];
  if (ctx.hidden_when_back_facing && !smooth && faces_away(ctx, f)) {
    result.pieces.push_back({lo, hi, 1, length_px(ctx, f, lo, hi)});
    ++result.skipped;
    return result;
  }
  const IgnoreSets& ignore = scratch.ignore;
  fill_ignore_sets(ctx, f, smooth, scratch.ignore);

  std::vector<double>& ts = scratch.ts;
  ts.assign({lo, hi});
  add_crossing_splits(ctx, f, feature, lo, hi, scratch, result);
  if (ctx.options.pierce_rays) add_pierce_splits(ctx, f, ignore, lo, hi, ts, result);
  std::sort(ts.begin(), ts.end());
  // Splits closer than this (in t) would make pieces too short to matter or to ray-cast.
  const double merge_t = 1e-12;
  std::vector<double>& cuts = scratch.cuts;
  cuts.assign(1, lo);
  for (const double t : ts)
    if (t > cuts.back() + merge_t && t < hi - merge_t) cuts.push_back(t);
  cuts.push_back(hi);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) resolve_piece(ctx, f, ignore, cuts[i], cuts[i + 1], result);
  merge_pieces(result.pieces);
  return result;
}

void add_lengths(const std::vector<FeatureResult>& results, double& visible, double& hidden) {
  visible = hidden = 0;
  for (const FeatureResult& r : results)
    for (const RawPiece& p : r.pieces) (p.qi == 0 ? visible : hidden) += p.length_px;
}

bool closed_and_beyond_near_plane(const Mesh& mesh, const Topology& topology, const Camera& camera) {
  const bool closed = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, topology.edges.size(), 4096), true,
      [&](const tbb::blocked_range<std::size_t>& r, bool ok) {
        for (std::size_t e = r.begin(); ok && e != r.end(); ++e)
          ok = topology.edges[e].is_manifold() && topology.edges[e].consistent;
        return ok;
      },
      [](bool a, bool b) { return a && b; });
  if (!closed || mesh.triangle_count() == 0) return false;
  const Bounds3 bounds = mesh_bounds(mesh);
  const glm::dvec3 eye = camera_eye(camera), forward = camera_forward(camera);
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 corner((i & 1) ? bounds.hi.x : bounds.lo.x, (i & 2) ? bounds.hi.y : bounds.lo.y,
                            (i & 4) ? bounds.hi.z : bounds.lo.z);
    if (!(glm::dot(forward, corner - eye) > effective_near(camera))) return false;
  }
  return true;
}

}  // namespace

double piece_length_px(const Camera& camera, const FeatureEdge& feature, const EdgePiece& piece) {
  const Projector projector(camera);
  return glm::length(xy(projector.project(point_at(feature, piece.t1))) - xy(projector.project(point_at(feature, piece.t0))));
}

VisibilityResult resolve_visibility(const Mesh& mesh, const Topology& topology, const RayScene& scene,
                                    const Camera& camera, std::span<const FeatureEdge> features,
                                    std::span<const FeatureEdge> occluders, const VisibilityOptions& options) {
  return resolve_visibility(ViewSurface(mesh, topology), scene, camera, features, occluders, options);
}

VisibilityResult resolve_visibility(const ViewSurface& surface, const RayScene& scene, const Camera& camera,
                                    std::span<const FeatureEdge> features, std::span<const FeatureEdge> occluders,
                                    const VisibilityOptions& options) {
  const Mesh& mesh = surface.input_mesh();
  const Topology& topology = surface.input_topology();
  LW_CHECK(topology.face_edges.size() == mesh.triangle_count());
  if (options.max_qi < options.min_qi || options.min_qi < 0)
    throw InputError("visibility: QI range [" + std::to_string(options.min_qi) + ", " +
                     std::to_string(options.max_qi) + "] is empty or negative");
  if (!(options.min_visible_px >= 0) || !(options.max_gap_px >= 0))
    throw InputError("visibility: cleanup lengths must be >= 0 pixels");

  using Clock = std::chrono::steady_clock;
  auto seconds_since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  Clock::time_point t0 = Clock::now();
  const Projector projector(camera);
  const Frustum frustum = make_frustum(camera);
  std::vector<Segment2> segments = occluders_in_view(projector, frustum, occluders);
  Grid grid = build_grid(camera, segments, options.max_quad_entries);
  const double radius = scene.scene_radius();
  Context ctx{surface,
              scene,
              camera,
              options,
              projector,
              frustum,
              std::move(segments),
              std::move(grid),
              build_fans(surface, features, options.smooth_features),
              camera_eye(camera),
              camera_forward(camera),
              effective_near(camera),
              options.origin_offset_rel * radius,
              options.neighbor_ignore_rel * radius,
              1e-7 * std::max(camera.width, camera.height),
              1e-9 * radius,
              int(std::min<long long>(std::max(1LL, (long long)options.max_qi + 1), 1 << 20))};
  ctx.hidden_when_back_facing = ctx.qi_cap == 1 && closed_and_beyond_near_plane(mesh, topology, camera);

  LW_CHECK(features.size() < kNone);
  LW_CHECK(options.smooth_features.empty() || options.smooth_features.size() == features.size());
  const double seconds_setup = seconds_since(t0);
  t0 = Clock::now();
  std::vector<FeatureResult> results(features.size());
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, features.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      Scratch& local = scratch.local();
                      for (std::size_t i = r.begin(); i != r.end(); ++i)
                        results[i] = process_feature(ctx, features[i], std::uint32_t(i), local);
                    });

  VisibilityResult out;
  VisibilityStats& stats = out.stats;
  stats.seconds_setup = seconds_setup;
  stats.seconds_split_and_rays = seconds_since(t0);
  t0 = Clock::now();
  stats.features = features.size();
  stats.occluders_in_view = ctx.occluders.size();
  stats.crowded_cells = ctx.grid.crowded.size();
  stats.squares_saturated_by_budget = ctx.grid.saturated_by_budget;
  for (const FeatureResult& r : results) {
    stats.features_in_view += r.in_view;
    stats.crossing_tests += r.crossing_tests;
    stats.crossing_splits += r.crossing_splits;
    stats.pierce_splits += r.pierce_splits;
    stats.rays += r.rays;
    stats.disagreements += r.disagreements;
    stats.crowded_cell_splits += r.crowded_splits;
    stats.known_hidden += r.skipped;
  }
  add_lengths(results, stats.visible_px_exact, stats.hidden_px_exact);
  if (options.cleanup) clean_up(features, results, options, stats);
  add_lengths(results, stats.visible_px, stats.hidden_px);
  stats.seconds_cleanup = seconds_since(t0);

  for (std::size_t i = 0; i < results.size(); ++i)
    for (const RawPiece& p : results[i].pieces)
      if (p.qi >= options.min_qi && p.qi <= options.max_qi) out.pieces.push_back({std::uint32_t(i), p.t0, p.t1, p.qi});
  return out;
}

}  // namespace lw
