// Broad phase for intersection lines: a bounding-volume hierarchy over triangle boxes, built in
// Morton order of the centroids and collided with itself. CGAL's box_self_intersection_d did
// the same job about ten times slower on a 1M-triangle mesh (its segment tree is built for
// arbitrary boxes; mesh triangles are small and spatially coherent).
#include <algorithm>
#include <bit>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>

#include "lines/extract_detail.h"

namespace lw::detail {
namespace {

constexpr std::uint32_t kLeafSize = 8;
constexpr int kParallelDepth = 10;  // tasks for the top 2^10 subtrees: enough for any core count
constexpr std::uint32_t kNoChild = 0xffffffffu;

struct Box {
  glm::vec3 lo{0.0f}, hi{0.0f};
};

// Closed boxes: touching counts, so exactly touching triangles are still tested.
bool overlap(const Box& a, const Box& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
         a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
}

Box merged(const Box& a, const Box& b) { return {glm::min(a.lo, b.lo), glm::max(a.hi, b.hi)}; }

struct Prim {
  Box box;
  std::uint32_t face = 0;
  glm::uvec3 vertices{0u};
};

// Pairs the visitor never needs to see: faces sharing an edge (or all three corners) meet only
// along it unless coplanar, and coplanar overlap draws no curve; faces sharing one vertex
// whose fan is simple meet only there.
bool skipped(const Prim& p, const Prim& q, std::span<const std::uint8_t> skip_shared) {
  int shared = 0;
  std::uint32_t vertex = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (p.vertices[i] == q.vertices[j]) {
        ++shared;
        vertex = p.vertices[i];
      }
  return shared >= 2 || (shared == 1 && !skip_shared.empty() && skip_shared[vertex]);
}

struct Node {
  Box box;
  std::uint32_t begin = 0, end = 0;           // prims of this subtree
  std::uint32_t left = kNoChild, right = kNoChild;
  bool is_leaf() const { return left == kNoChild; }
};

// Spreads the low 21 bits of x to every third bit.
std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

class FaceTree {
 public:
  FaceTree(const Mesh& mesh, std::span<const std::uint32_t> faces) {
    fill_in_morton_order(mesh, faces);
    if (!prims_.empty()) {
      nodes_.reserve(4 * prims_.size() / kLeafSize + 2);
      build(0, std::uint32_t(prims_.size()));
    }
  }

  void collide_with_itself(std::span<const std::uint8_t> skip_shared, const FacePairVisitor& visit) {
    skip_shared_ = skip_shared;
    if (!nodes_.empty()) self(0, 0, visit);
  }

 private:
  std::vector<Prim> prims_;
  std::vector<std::uint64_t> codes_;  // parallel to prims_
  std::vector<Node> nodes_;
  std::span<const std::uint8_t> skip_shared_;

  static Box box_of(const Mesh& mesh, std::uint32_t f) {
    const glm::uvec3& t = mesh.triangles[f];
    const glm::vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    return {glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c))};
  }

  // Sorts the faces by the Morton code of their box centres (ties by face: deterministic), so
  // runs of the array are compact in space, and stores their boxes in that order.
  void fill_in_morton_order(const Mesh& mesh, std::span<const std::uint32_t> faces) {
    Box bounds{glm::vec3(1e30f), glm::vec3(-1e30f)};
    for (const std::uint32_t f : faces) {
      const Box b = box_of(mesh, f);
      const glm::vec3 c = 0.5f * (b.lo + b.hi);
      bounds = merged(bounds, {c, c});
    }
    const glm::vec3 extent = glm::max(bounds.hi - bounds.lo, glm::vec3(1e-30f));
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(faces.size());
    tbb::parallel_for(std::size_t(0), faces.size(), [&](std::size_t i) {
      const Box b = box_of(mesh, faces[i]);
      const glm::vec3 q = glm::clamp((0.5f * (b.lo + b.hi) - bounds.lo) / extent, 0.0f, 1.0f) * 2097151.0f;
      const std::uint64_t code = spread_bits(std::uint64_t(q.x)) << 2 | spread_bits(std::uint64_t(q.y)) << 1 |
                                 spread_bits(std::uint64_t(q.z));
      keyed[i] = {code, faces[i]};
    });
    tbb::parallel_sort(keyed.begin(), keyed.end());
    prims_.resize(faces.size());
    codes_.resize(faces.size());
    tbb::parallel_for(std::size_t(0), keyed.size(), [&](std::size_t i) {
      const std::uint32_t f = keyed[i].second;
      prims_[i] = {box_of(mesh, f), f, mesh.triangles[f]};
      codes_[i] = keyed[i].first;
    });
  }

  // Splits where the highest differing Morton bit flips (Karras 2012), so children are compact
  // cells of the octree; identical codes split in the middle.
  std::uint32_t split_point(std::uint32_t begin, std::uint32_t end) const {
    const std::uint64_t first = codes_[begin], last = codes_[end - 1];
    if (first == last) return begin + (end - begin) / 2;
    const int bit = 63 - std::countl_zero(first ^ last);
    const auto it = std::partition_point(codes_.begin() + begin, codes_.begin() + end,
                                         [&](std::uint64_t c) { return ((c >> bit) & 1u) == 0; });
    return std::uint32_t(it - codes_.begin());
  }

  std::uint32_t build(std::uint32_t begin, std::uint32_t end) {
    const auto index = std::uint32_t(nodes_.size());
    nodes_.push_back({});
    Node node;
    node.begin = begin;
    node.end = end;
    if (end - begin <= kLeafSize) {
      node.box = prims_[begin].box;
      for (std::uint32_t i = begin + 1; i < end; ++i) node.box = merged(node.box, prims_[i].box);
    } else {
      const std::uint32_t mid = split_point(begin, end);
      node.left = build(begin, mid);
      node.right = build(mid, end);
      node.box = merged(nodes_[node.left].box, nodes_[node.right].box);
    }
    nodes_[index] = node;
    return index;
  }

  void visit_if_overlapping(const Prim& p, const Prim& q, const FacePairVisitor& visit) const {
    if (overlap(p.box, q.box) && !skipped(p, q, skip_shared_)) visit(std::min(p.face, q.face), std::max(p.face, q.face));
  }

  void self(std::uint32_t n, int depth, const FacePairVisitor& visit) const {
    const Node& node = nodes_[n];
    if (node.is_leaf()) {
      for (std::uint32_t i = node.begin; i < node.end; ++i)
        for (std::uint32_t j = i + 1; j < node.end; ++j) visit_if_overlapping(prims_[i], prims_[j], visit);
      return;
    }
    if (depth < kParallelDepth) {
      tbb::parallel_invoke([&] { self(node.left, depth + 1, visit); },
                           [&] { self(node.right, depth + 1, visit); },
                           [&] { cross(node.left, node.right, depth + 1, visit); });
    } else {
      self(node.left, depth + 1, visit);
      self(node.right, depth + 1, visit);
      cross(node.left, node.right, depth + 1, visit);
    }
  }

  void cross(std::uint32_t a, std::uint32_t b, int depth, const FacePairVisitor& visit) const {
    const Node& na = nodes_[a];
    const Node& nb = nodes_[b];
    if (!overlap(na.box, nb.box)) return;
    if (na.is_leaf() && nb.is_leaf()) {
      for (std::uint32_t i = na.begin; i < na.end; ++i)
        for (std::uint32_t j = nb.begin; j < nb.end; ++j) visit_if_overlapping(prims_[i], prims_[j], visit);
      return;
    }
    // Descend into the bigger subtree (or the only inner node).
    const bool split_b = na.is_leaf() || (!nb.is_leaf() && nb.end - nb.begin > na.end - na.begin);
    const std::uint32_t keep = split_b ? a : b;
    const Node& split = split_b ? nb : na;
    if (depth < kParallelDepth) {
      tbb::parallel_invoke([&] { cross(keep, split.left, depth + 1, visit); },
                           [&] { cross(keep, split.right, depth + 1, visit); });
    } else {
      cross(keep, split.left, depth + 1, visit);
      cross(keep, split.right, depth + 1, visit);
    }
  }
};

}  // namespace

void for_each_box_overlap(const Mesh& mesh, std::span<const std::uint32_t> faces,
                          std::span<const std::uint8_t> skip_shared, const FacePairVisitor& visit) {
  FaceTree tree(mesh, faces);
  tree.collide_with_itself(skip_shared, visit);
}

}  // namespace lw::detail
