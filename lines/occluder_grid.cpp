#include "lines/occluder_grid.h"

namespace lw::detail {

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


namespace {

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

}  // namespace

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

std::vector<Segment2> occluders_in_view(const Projector& projector, const Frustum& frustum,
                                        std::span<const FeatureEdge> occluders) {
  std::vector<Segment2> out;
  out.reserve(occluders.size());
  for (const FeatureEdge& o : occluders) {
    double lo, hi;
    if (o.a == o.b || !clip_segment(frustum, o.a, o.b, lo, hi)) continue;
    const ImagePoint p = projector.project(point_at(o, lo)), q = projector.project(point_at(o, hi));
    out.push_back({xy(p), xy(q), p.depth, q.depth, o.a, o.b});
  }
  return out;
}

}  // namespace lw::detail
