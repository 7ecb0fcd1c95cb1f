#include "lines/visibility.h"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <tuple>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

#include "geometry/error.h"
#include "lines/chain.h"

namespace lw {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// ---------------------------------------------------------------------------------------------
// Camera helpers

// project() from camera.h with camera_from_world computed once (project inverts the matrix on
// every call). Same formulas; test_visibility checks that the two agree.
struct Projector {
  glm::dmat4 camera_from_world_m{1.0};
  bool perspective = true;
  double ndc_x_scale = 1, ndc_y_scale = 1;  // ndc = camera xy * scale (/ depth for perspective)
  double width = 1, height = 1;

  explicit Projector(const Camera& camera)
      : camera_from_world_m(camera_from_world(camera)),
        perspective(camera.projection == Projection::perspective),
        width(camera.width),
        height(camera.height) {
    if (perspective) {
      const double t = std::tan(0.5 * camera.fov_y_degrees * 3.14159265358979323846 / 180.0);
      ndc_x_scale = 1.0 / (t * camera.aspect());
      ndc_y_scale = 1.0 / t;
    } else {
      const double half_h = 0.5 * camera.ortho_height;
      ndc_x_scale = 1.0 / (half_h * camera.aspect());
      ndc_y_scale = 1.0 / half_h;
    }
  }

  ImagePoint operator()(const glm::dvec3& world) const {
    const glm::dvec3 pc = glm::dvec3(camera_from_world_m * glm::dvec4(world, 1.0));
    const double depth = -pc.z;
    double nx = pc.x * ndc_x_scale, ny = pc.y * ndc_y_scale;
    if (perspective) nx /= depth, ny /= depth;
    return {(nx + 1.0) * 0.5 * width, (1.0 - ny) * 0.5 * height, depth};
  }
};

glm::dvec2 xy(const ImagePoint& p) { return {p.x, p.y}; }

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// A plane as a linear function of world position; the kept side is value >= 0.
struct HalfSpace {
  glm::dvec3 n{0.0};
  double c = 0;
  double value(const glm::dvec3& p) const { return glm::dot(n, p) + c; }
};

// The viewing volume: near, far and the planes through the four image sides.
using Frustum = std::array<HalfSpace, 6>;

double effective_near(const Camera& camera) {
  // Perspective division needs depth > 0; a zero near plane would let points reach the eye.
  if (camera.projection == Projection::perspective)
    return std::max(camera.near_plane, 1e-9 * std::abs(camera.far_plane));
  return camera.near_plane;
}

Frustum make_frustum(const Camera& camera) {
  const glm::dvec3 eye = camera_eye(camera), forward = camera_forward(camera);
  Frustum planes;
  planes[0] = {forward, -glm::dot(forward, eye) - effective_near(camera)};
  planes[1] = {-forward, glm::dot(forward, eye) + camera.far_plane};
  const double w = camera.width, h = camera.height;
  const std::array<std::array<double, 4>, 4> sides{{{0, 0, 0, h}, {w, 0, w, h}, {0, 0, w, 0}, {0, h, w, h}}};
  const Ray centre = camera_ray(camera, 0.5 * w, 0.5 * h);
  const glm::dvec3 inside = centre.origin + centre.direction;
  for (std::size_t i = 0; i < 4; ++i) {
    // The plane holding the camera rays through the two ends of this image side.
    const Ray r0 = camera_ray(camera, sides[i][0], sides[i][1]);
    const Ray r1 = camera_ray(camera, sides[i][2], sides[i][3]);
    const glm::dvec3 q0 = r0.origin, q1 = r0.origin + r0.direction, q2 = r1.origin + r1.direction;
    glm::dvec3 n = glm::cross(q1 - q0, q2 - q0);
    n /= glm::length(n);
    HalfSpace plane{n, -glm::dot(n, q0)};
    if (plane.value(inside) < 0) plane = {-plane.n, -plane.c};
    planes[2 + i] = plane;
  }
  return planes;
}

// The part [lo, hi] of a + t (b - a), t in [0, 1], inside all planes; false when none is.
bool clip_segment(const Frustum& planes, const glm::dvec3& a, const glm::dvec3& b, double& lo, double& hi) {
  lo = 0, hi = 1;
  for (const HalfSpace& plane : planes) {
    const double va = plane.value(a), vb = plane.value(b);
    if (va < 0 && vb < 0) return false;
    if (va >= 0 && vb >= 0) continue;
    const double t = va / (va - vb);
    if (va < 0)
      lo = std::max(lo, t);
    else
      hi = std::min(hi, t);
  }
  return hi > lo;
}

// ---------------------------------------------------------------------------------------------
// Occluders in a uniform image grid

struct Segment2 {
  glm::dvec2 p, q;
  double depth_p = 0, depth_q = 0;
  glm::dvec3 a, b;  // the occluder's own 3D end points, to recognise a feature that is itself
};

// A square of a crowded grid cell's quadtree (see build_crowded_cell).
struct QuadNode {
  glm::dvec2 lo{0.0};
  double size = 0;
  std::uint32_t child = kNone;       // first of four consecutive children; kNone: a leaf
  std::uint32_t begin = 0, end = 0;  // a leaf's occluders in Grid::quad_items
  bool saturated = false;            // crowded and sub-pixel: pairs are not tested inside
  int shared_ends = 0;               // 3D end points every occluder in the square has
  std::array<glm::dvec3, 2> shared_end{};
  bool is_leaf() const { return child == kNone; }
};

// A grid cell with more occluders than this is subdivided (ordinary meshes stay below it: the
// cell size follows the mean occluder length, so a cell holds a handful).
constexpr std::uint32_t kCrowdedCell = 256;
// Crowded squares are not subdivided below this side (pixels); the pairs inside such a square
// are not tested (see visibility.h).
constexpr double kSaturatedCellPx = 0.25;

// The part [s_lo, s_hi] of p + s (q - p), s in [0, 1], inside the square grown by pad on every
// side (Liang-Barsky); false when the segment misses it.
bool clip_to_square(const glm::dvec2& p, const glm::dvec2& q, const glm::dvec2& lo, double size, double pad,
                    double& s_lo, double& s_hi) {
  s_lo = 0, s_hi = 1;
  const glm::dvec2 d = q - p;
  for (int axis = 0; axis < 2; ++axis) {
    const double a = lo[axis] - pad, b = lo[axis] + size + pad;
    if (d[axis] == 0.0) {
      if (p[axis] < a || p[axis] > b) return false;
      continue;
    }
    double t0 = (a - p[axis]) / d[axis], t1 = (b - p[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    s_lo = std::max(s_lo, t0);
    s_hi = std::min(s_hi, t1);
    if (s_lo > s_hi) return false;
  }
  return true;
}

struct Grid {
  double cell = 1;
  int nx = 1, ny = 1;
  std::vector<std::uint32_t> offsets;  // CSR, nx * ny + 1
  std::vector<std::uint32_t> items;
  // Cells with more than kCrowdedCell occluders, sorted, and the root of each one's quadtree.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> crowded;
  std::vector<QuadNode> quad_nodes;
  std::vector<std::uint32_t> quad_items;

  double pad() const { return 1e-7 * cell; }
  std::uint32_t count(std::size_t c) const { return offsets[c + 1] - offsets[c]; }
  std::uint32_t crowded_root(std::size_t c) const {
    const auto it = std::lower_bound(crowded.begin(), crowded.end(), std::make_pair(std::uint32_t(c), std::uint32_t(0)));
    LW_CHECK(it != crowded.end() && it->first == c);
    return it->second;
  }

  int clamp_x(double x) const { return std::clamp(int(std::floor(x / cell)), 0, nx - 1); }
  int clamp_y(double y) const { return std::clamp(int(std::floor(y / cell)), 0, ny - 1); }

  // Calls fn(cell index) for every cell the segment touches (a supercover, column by column,
  // padded a little so a crossing on a cell boundary is seen from both sides).
  template <typename Fn>
  void for_each_cell(const glm::dvec2& p, const glm::dvec2& q, Fn&& fn) const {
    const double pad = this->pad();
    const double x0 = std::min(p.x, q.x), x1 = std::max(p.x, q.x);
    const int cx0 = clamp_x(x0 - pad), cx1 = clamp_x(x1 + pad);
    const double dx = q.x - p.x;
    for (int cx = cx0; cx <= cx1; ++cx) {
      double ylo, yhi;
      if (cx0 == cx1 || dx == 0.0) {
        ylo = std::min(p.y, q.y), yhi = std::max(p.y, q.y);
      } else {
        const double xl = std::max(x0, cx * cell), xr = std::min(x1, (cx + 1) * cell);
        const double yl = p.y + (xl - p.x) * (q.y - p.y) / dx, yr = p.y + (xr - p.x) * (q.y - p.y) / dx;
        ylo = std::min(yl, yr), yhi = std::max(yl, yr);
      }
      const int cy0 = clamp_y(ylo - pad), cy1 = clamp_y(yhi + pad);
      for (int cy = cy0; cy <= cy1; ++cy) fn(std::size_t(cy) * std::size_t(nx) + std::size_t(cx));
    }
  }
};

// The end points (up to two) that every listed occluder has, as 3D points.
void find_shared_ends(std::span<const Segment2> segments, std::span<const std::uint32_t> items, QuadNode& node) {
  node.shared_ends = 0;
  if (items.empty()) return;
  std::array<glm::dvec3, 2> ends{segments[items[0]].a, segments[items[0]].b};
  int n = ends[0] == ends[1] ? 1 : 2;
  for (const std::uint32_t i : items.subspan(1)) {
    int kept = 0;
    for (int k = 0; k < n; ++k)
      if (ends[std::size_t(k)] == segments[i].a || ends[std::size_t(k)] == segments[i].b)
        ends[std::size_t(kept++)] = ends[std::size_t(k)];
    n = kept;
    if (n == 0) return;
  }
  node.shared_ends = n;
  node.shared_end = ends;
}

// A quadtree over one crowded cell: squares with more than kCrowdedCell occluders split in
// four, down to kSaturatedCellPx; a square still crowded at that size is saturated. The work is
// bounded by the occluders' total length in smallest squares, and only crowded regions pay it.
// The same padding as the grid, so a crossing on a square's side is seen from both squares.
void build_crowded_cell(Grid& grid, std::span<const Segment2> segments, std::size_t c) {
  const auto root = std::uint32_t(grid.quad_nodes.size());
  grid.crowded.emplace_back(std::uint32_t(c), root);
  QuadNode top;
  top.lo = {double(c % std::size_t(grid.nx)) * grid.cell, double(c / std::size_t(grid.nx)) * grid.cell};
  top.size = grid.cell;
  grid.quad_nodes.push_back(top);
  struct Pending {
    std::uint32_t node;
    std::vector<std::uint32_t> items;
  };
  std::vector<Pending> stack;
  stack.push_back({root, {grid.items.begin() + grid.offsets[c], grid.items.begin() + grid.offsets[c + 1]}});
  while (!stack.empty()) {
    Pending job = std::move(stack.back());
    stack.pop_back();
    find_shared_ends(segments, job.items, grid.quad_nodes[job.node]);
    QuadNode node = grid.quad_nodes[job.node];
    // A square whose occluders all end at one point (the hub of a fan) is not split further:
    // the features ending there pass over it whole, and any other feature really can cross
    // every one of them.
    if (job.items.size() <= kCrowdedCell || node.size <= kSaturatedCellPx || node.shared_ends > 0) {
      node.saturated = job.items.size() > kCrowdedCell && node.shared_ends == 0;
      node.begin = std::uint32_t(grid.quad_items.size());
      if (!node.saturated) grid.quad_items.insert(grid.quad_items.end(), job.items.begin(), job.items.end());
      node.end = std::uint32_t(grid.quad_items.size());
      grid.quad_nodes[job.node] = node;
      continue;
    }
    node.child = std::uint32_t(grid.quad_nodes.size());
    grid.quad_nodes[job.node] = node;
    const double half = 0.5 * node.size;
    for (int k = 0; k < 4; ++k) {
      QuadNode child;
      child.lo = node.lo + glm::dvec2((k & 1) ? half : 0.0, (k & 2) ? half : 0.0);
      child.size = half;
      Pending next{std::uint32_t(grid.quad_nodes.size()), {}};
      grid.quad_nodes.push_back(child);
      double s0, s1;
      for (const std::uint32_t i : job.items)
        if (clip_to_square(segments[i].p, segments[i].q, child.lo, half, grid.pad(), s0, s1)) next.items.push_back(i);
      stack.push_back(std::move(next));
    }
  }
}

Grid build_grid(const Camera& camera, std::span<const Segment2> segments) {
  Grid grid;
  const double side = std::max(camera.width, camera.height);
  // Cells of half the mean occluder length: a feature then meets only the occluders that pass
  // close to it (measured on a dense contour: 0.5 tests a third as many pairs as 2). But no
  // more than about 8 cells per occluder: fresh memory is slow to touch, and a sparse set of
  // occluders gains nothing from tiny cells.
  double mean = 0;
  for (const Segment2& s : segments) mean += glm::length(s.q - s.p);
  mean /= double(std::max<std::size_t>(segments.size(), 1));
  const double min_cell = std::sqrt(double(camera.width) * camera.height / (8.0 * double(segments.size()) + 1024.0));
  grid.cell = std::clamp(0.5 * mean, std::max(min_cell, side / 4096), side / 4);
  grid.nx = std::max(1, int(std::ceil(camera.width / grid.cell)));
  grid.ny = std::max(1, int(std::ceil(camera.height / grid.cell)));
  const std::size_t cells = std::size_t(grid.nx) * std::size_t(grid.ny);
  // Counting sort into CSR: count, prefix sum, fill (offsets[c] runs ahead, then shifts back).
  std::vector<std::uint32_t>& offsets = grid.offsets;
  offsets.assign(cells + 1, 0);
  for (const Segment2& s : segments) grid.for_each_cell(s.p, s.q, [&](std::size_t c) { ++offsets[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) offsets[c + 1] += offsets[c];
  grid.items.resize(offsets[cells]);
  for (std::size_t i = 0; i < segments.size(); ++i)
    grid.for_each_cell(segments[i].p, segments[i].q, [&](std::size_t c) { grid.items[offsets[c]++] = std::uint32_t(i); });
  for (std::size_t c = cells; c > 0; --c) offsets[c] = offsets[c - 1];
  offsets[0] = 0;
  for (std::size_t c = 0; c < cells; ++c)
    if (grid.count(c) > kCrowdedCell) build_crowded_cell(grid, segments, c);
  return grid;
}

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
void for_each_neighbor_vertex(const Mesh& mesh, const Topology& topology, const FeatureEdge& f, bool smooth, Fn&& fn) {
  if (f.edge != kNoEdge && smooth) {
    for (const std::uint32_t face : topology.faces_of(f.edge))
      for (int k = 0; k < 3; ++k) fn(mesh.triangles[face][k]);
    return;
  }
  if (f.edge != kNoEdge) {
    fn(topology.edges[f.edge].v0);
    fn(topology.edges[f.edge].v1);
    return;
  }
  for (const std::uint32_t face : f.faces)
    if (face != kNoFace)
      for (int k = 0; k < 3; ++k) fn(mesh.triangles[face][k]);
}

VertexFans build_fans(const Mesh& mesh, const Topology& topology, std::span<const FeatureEdge> features,
                      std::span<const std::uint8_t> smooth) {
  VertexFans fans;
  fans.slot.assign(mesh.vertex_count(), kNone);
  std::uint32_t used = 0;
  for (std::size_t i = 0; i < features.size(); ++i)
    for_each_neighbor_vertex(mesh, topology, features[i], !smooth.empty() && smooth[i], [&](std::uint32_t v) {
      if (fans.slot[v] == kNone) fans.slot[v] = used++;
    });
  // A degenerate triangle may name a vertex twice: list it once in that vertex's fan.
  auto distinct = [](const glm::uvec3& t, int k) { return k == 0 || (t[k] != t[0] && (k == 1 || t[2] != t[1])); };
  fans.offsets.assign(std::size_t(used) + 1, 0);
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (const std::uint32_t s = fans.slot[t[k]]; s != kNone && distinct(t, k)) ++fans.offsets[s + 1];
  for (std::size_t s = 0; s < used; ++s) fans.offsets[s + 1] += fans.offsets[s];
  fans.faces.resize(fans.offsets[used]);
  std::vector<std::uint32_t> fill(fans.offsets.begin(), fans.offsets.end() - 1);
  for (std::size_t f = 0; f < mesh.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const glm::uvec3& t = mesh.triangles[f];
      if (const std::uint32_t s = fans.slot[t[k]]; s != kNone && distinct(t, k)) fans.faces[fill[s]++] = std::uint32_t(f);
    }
  return fans;
}

// ---------------------------------------------------------------------------------------------
// Per-feature work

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

struct Context {
  const Mesh& mesh;
  const Topology& topology;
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
  std::vector<std::uint32_t> candidates;
  std::vector<std::uint32_t> stamp;  // per occluder: 1 + the last feature that listed it
  std::vector<std::uint32_t> nodes;  // quadtree squares still to look at
};

void fill_ignore_sets(const Context& ctx, const FeatureEdge& f, bool smooth, IgnoreSets& s) {
  s.own.clear();
  s.all.clear();
  if (f.edge != kNoEdge) {
    LW_CHECK(f.edge < ctx.topology.edges.size());
    const auto faces = ctx.topology.faces_of(f.edge);
    s.own.assign(faces.begin(), faces.end());
  }
  for (const std::uint32_t face : f.faces)
    if (face != kNoFace) s.own.push_back(face);
  std::sort(s.own.begin(), s.own.end());
  s.own.erase(std::unique(s.own.begin(), s.own.end()), s.own.end());
  s.all = s.own;
  s.hubs.clear();
  s.whole_ray = smooth;
  for_each_neighbor_vertex(ctx.mesh, ctx.topology, f, smooth, [&](std::uint32_t v) {
    const auto fan = ctx.fans.fan(v);
    if (fan.size() > kMaxListedFan)
      s.hubs.push_back(v);
    else
      s.all.insert(s.all.end(), fan.begin(), fan.end());
  });
  std::sort(s.all.begin(), s.all.end());
  s.all.erase(std::unique(s.all.begin(), s.all.end()), s.all.end());
}

// ---------------------------------------------------------------------------------------------
// Exact second opinion on Embree's float hits (see the header: "grazing rays")

// The side of the line through p and q on which the ray (o, d) passes: det(p - o, q - o, d).
// The two ends are taken in one fixed order of their coordinates, so the two faces sharing an
// edge get exactly opposite values, rounding included: in double precision a ray passes
// through one of them, or along the edge, never through a crack or through both.
double edge_side(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& p, const glm::dvec3& q) {
  const bool swap = std::tie(q.x, q.y, q.z) < std::tie(p.x, p.y, p.z);
  const glm::dvec3& a = swap ? q : p;
  const glm::dvec3& b = swap ? p : q;
  const double side = glm::dot(d, glm::cross(a - o, b - o));
  return swap ? -side : side;
}

// Bit k set: the ray passes outside triangle f across its edge from corner k to corner k + 1.
// 0: it passes through f (edges included). 7: f is edge-on to the ray or degenerate.
unsigned outside_edges(const Mesh& mesh, std::uint32_t f, const Ray& ray) {
  const glm::dvec3 v[3] = {mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)};
  const double facing = glm::dot(ray.direction, glm::cross(v[1] - v[0], v[2] - v[0]));
  if (!(facing != 0.0)) return 7;
  unsigned outside = 0;
  for (int k = 0; k < 3; ++k) {
    const double side = edge_side(ray.origin, ray.direction, v[k], v[(k + 1) % 3]);
    if ((facing > 0 ? -side : side) > 0) outside |= 1u << k;
  }
  return outside;
}

// What a query ignores, for the check: a sorted list of faces and the hub vertices whose faces
// are ignored too (see IgnoreSets).
struct ExactHitContext {
  const Context* ctx = nullptr;
  std::span<const std::uint32_t> ignored;  // sorted
  std::span<const std::uint32_t> hubs;
};

bool is_ignored_face(const ExactHitContext& c, std::uint32_t f) {
  if (std::binary_search(c.ignored.begin(), c.ignored.end(), f)) return true;
  const glm::uvec3& t = c.ctx->mesh.triangles[f];
  return std::any_of(c.hubs.begin(), c.hubs.end(), [&](std::uint32_t v) { return t.x == v || t.y == v || t.z == v; });
}

// Embree tests triangles in float, so a ray that runs along a surface (leaving a contour edge
// in the plane of an edge-on face next to it) can "hit" the far edge of the next face when in
// exact terms it passes over that edge, inside a face the query ignores, or over a contour
// edge without crossing the surface. The exact test decides which face the ray meets near the
// hit: a hit stands unless the ray passes outside f across exactly one edge and every face
// beyond that edge is ignored or is passed over across that same edge. Near a vertex (outside
// across two edges) or past a border the hit stands: a surface may be there.
bool accept_exact_hit(const void* context, const Ray& ray, const RayHit& hit) {
  const ExactHitContext& c = *static_cast<const ExactHitContext*>(context);
  const Mesh& mesh = c.ctx->mesh;
  const Topology& topology = c.ctx->topology;
  const unsigned outside = outside_edges(mesh, hit.triangle, ray);
  if (outside == 0 || std::popcount(outside) != 1) return true;
  const int k = std::countr_zero(outside);
  const std::uint32_t e = topology.face_edges[hit.triangle][std::size_t(k)];
  // Past a border the hit stands too: another object's face may touch it there unwelded.
  if (e == kNoEdge || topology.faces_of(e).size() < 2) return true;
  const glm::dvec3 a = mesh.corner(hit.triangle, k), b = mesh.corner(hit.triangle, (k + 1) % 3);
  for (const std::uint32_t g : topology.faces_of(e)) {
    if (g == hit.triangle || is_ignored_face(c, g)) continue;
    const unsigned beyond = outside_edges(mesh, g, ray);
    if (beyond == 0) return true;  // the ray meets g: a surface is there
    // Outside g only across the same edge (its two ends): the ray passes over a contour edge.
    bool same_edge = std::popcount(beyond) == 1;
    if (same_edge) {
      const int j = std::countr_zero(beyond);
      const glm::dvec3 p = mesh.corner(g, j), q = mesh.corner(g, (j + 1) % 3);
      same_edge = (p == a && q == b) || (p == b && q == a);
    }
    if (!same_edge) return true;
  }
  return false;
}

// count_hits(ray, ignore.all) when some neighbour fans were too large to list: hit after hit,
// passing over faces with a corner at one of the hubs. Hits closer together than count_hits'
// one-surface distance (1e-6 of the scene radius) are one surface, as there.
int count_hits_past_hubs(const Context& ctx, const IgnoreSets& ignore, Ray ray, int max_count) {
  const double same_surface = 1e-6 * ctx.scene.scene_radius();
  const ExactHitContext ignores{&ctx, ignore.all, ignore.hubs};
  int count = 0;
  double last = -1.0;
  for (int k = 0; k < 256 && count < max_count && ray.tmin < ray.tmax; ++k) {
    const std::optional<RayHit> hit = ctx.scene.intersect(ray, ignore.all, HitCheck{accept_exact_hit, &ignores});
    if (!hit) break;
    const glm::uvec3& t = ctx.mesh.triangles[hit->triangle];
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
  Ray far = ray;
  far.tmin = split;
  const ExactHitContext far_ignores{&ctx, ignore.own, {}};
  int count = ctx.scene.count_hits(far, ignore.own, ctx.qi_cap, HitCheck{accept_exact_hit, &far_ignores});
  if (count < ctx.qi_cap && split > ray.tmin) {
    Ray near = ray;
    near.tmax = split;
    const ExactHitContext near_ignores{&ctx, ignore.all, ignore.hubs};
    count += ignore.hubs.empty()
                 ? ctx.scene.count_hits(near, ignore.all, ctx.qi_cap - count, HitCheck{accept_exact_hit, &near_ignores})
                 : count_hits_past_hubs(ctx, ignore, near, ctx.qi_cap - count);
  }
  return count;
}

glm::dvec3 point_at(const FeatureEdge& f, double t) { return f.a + t * (f.b - f.a); }

// Image-space splits of [lo, hi]: crossings with occluders and occluder ends lying on it.
void add_crossing_splits(const Context& ctx, const FeatureEdge& f, std::uint32_t feature, double lo, double hi,
                         Scratch& scratch, FeatureResult& result) {
  std::vector<double>& ts = scratch.ts;
  if (ctx.occluders.empty()) return;
  const ImagePoint pa = ctx.projector(point_at(f, lo)), pb = ctx.projector(point_at(f, hi));
  const glm::dvec2 p0 = xy(pa), d = xy(pb) - xy(pa);
  const double len = glm::length(d);
  if (!(len > ctx.tol_px)) return;  // seen end-on: no room for a split that matters
  const double s_tol = ctx.tol_px / len;

  // A fraction s of the image segment is a fraction u of the 3D one: perspective-correct, since
  // 1/depth interpolates linearly in the image.
  auto to_t = [&](double s) {
    double u = s;
    if (ctx.projector.perspective) u = s * pa.depth / ((1.0 - s) * pb.depth + s * pa.depth);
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
        if (ctx.projector.perspective) {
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
  for (int k = 0; k < 64 && ray.tmin < ray.tmax; ++k) {
    const std::optional<RayHit> hit = ctx.scene.intersect(ray, ignore.own);
    if (!hit) break;
    ts.push_back(lo + hit->t * (hi - lo));
    ++result.pierce_splits;
    ray.tmin = hit->t + eps;
  }
}

double length_px(const Context& ctx, const FeatureEdge& f, double t0, double t1) {
  return glm::length(xy(ctx.projector(point_at(f, t1))) - xy(ctx.projector(point_at(f, t0))));
}

// The piece [t0, t1] with QI from its midpoint ray, checked (when long enough) by rays at 10%
// and 90%; where they disagree, bisection finds the change and the piece is split there.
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
    for (int k = 0; k < 48 && length_px(ctx, f, lo, hi) > 1e-3; ++k) {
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

// Joins neighbouring pieces of equal QI and drops those marked qi < 0.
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

// A mesh edge whose faces all face away from the eye, seen from anywhere along it.
bool faces_away(const Context& ctx, const FeatureEdge& f) {
  if (f.edge == kNoEdge) return false;
  const TopoEdge& e = ctx.topology.edges[f.edge];
  if (!e.is_manifold() || !e.consistent) return false;
  for (const std::uint32_t face : ctx.topology.faces_of(f.edge)) {
    const glm::dvec3& n = ctx.topology.face_normals[face];
    if (n == glm::dvec3(0.0)) return false;
    // The face's plane, not the edge, decides: dot(n, p - eye) is the same for all its points.
    const double away = ctx.projector.perspective ? glm::dot(n, ctx.mesh.corner(face, 0) - ctx.eye)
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
  std::vector<double> cuts{lo};
  for (const double t : ts)
    if (t > cuts.back() + merge_t && t < hi - merge_t) cuts.push_back(t);
  cuts.push_back(hi);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) resolve_piece(ctx, f, ignore, cuts[i], cuts[i + 1], result);
  merge_pieces(result.pieces);
  return result;
}

// ---------------------------------------------------------------------------------------------
// Cleanup along strands: features of one type joined end to end where exactly two meet.

enum class EndKind : std::uint8_t { free, linked, junction };

std::uint64_t position_bits(double x) { return std::bit_cast<std::uint64_t>(x + 0.0); }  // -0 == +0

struct EndRecord {
  std::array<std::uint64_t, 4> key;  // type, x, y, z
  std::uint32_t end = 0;             // 2 * feature + (0 = a, 1 = b)
  bool operator<(const EndRecord& o) const { return key != o.key ? key < o.key : end < o.end; }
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

std::vector<Segment2> occluders_in_view(const Projector& projector, const Frustum& frustum,
                                        std::span<const FeatureEdge> occluders) {
  std::vector<Segment2> out;
  out.reserve(occluders.size());
  for (const FeatureEdge& o : occluders) {
    double lo, hi;
    if (o.a == o.b || !clip_segment(frustum, o.a, o.b, lo, hi)) continue;
    const ImagePoint p = projector(point_at(o, lo)), q = projector(point_at(o, hi));
    out.push_back({xy(p), xy(q), p.depth, q.depth, o.a, o.b});
  }
  return out;
}

}  // namespace

double piece_length_px(const Camera& camera, const FeatureEdge& feature, const EdgePiece& piece) {
  const Projector projector(camera);
  return glm::length(xy(projector(point_at(feature, piece.t1))) - xy(projector(point_at(feature, piece.t0))));
}

VisibilityResult resolve_visibility(const Mesh& mesh, const Topology& topology, const RayScene& scene,
                                    const Camera& camera, std::span<const FeatureEdge> features,
                                    std::span<const FeatureEdge> occluders, const VisibilityOptions& options) {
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
  Grid grid = build_grid(camera, segments);
  const double radius = scene.scene_radius();
  Context ctx{mesh,
              topology,
              scene,
              camera,
              options,
              projector,
              frustum,
              std::move(segments),
              std::move(grid),
              build_fans(mesh, topology, features, options.smooth_features),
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
