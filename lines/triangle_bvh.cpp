// Broad phase for intersection lines: a bounding-volume hierarchy over triangle boxes, built in
// Morton order of the centroids and collided with itself. CGAL's box_self_intersection_d did
// the same job about ten times slower on a 1M-triangle mesh (its segment tree is built for
// arbitrary boxes; mesh triangles are small and spatially coherent).
//
// Work is bounded two ways. Each node knows the vertices all of its faces share (at most
// three): two nodes whose faces all share an edge, or all share one vertex with a simple fan,
// hold no pair the visitor needs, so a fan of 100k slivers around one corner (whose boxes all
// overlap) is skipped at the root instead of pair by pair; so are two nodes lying in one
// axis-aligned plane. And a budget of work units (node pairs and face pairs compared) stops
// the search on inputs that really have quadratically many overlapping boxes.
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <limits>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>

#include "lines/triangle_bvh.h"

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

// The vertices every face of a group has: sorted, `count` of them valid.
struct SharedVertices {
  std::array<std::uint32_t, 3> v{};
  int count = 0;
};

SharedVertices vertices_of(const glm::uvec3& t) {
  SharedVertices s;
  for (int k = 0; k < 3; ++k) s.v[std::size_t(s.count++)] = t[k];
  std::sort(s.v.begin(), s.v.end());
  s.count = int(std::unique(s.v.begin(), s.v.end()) - s.v.begin());
  return s;
}

SharedVertices common(const SharedVertices& a, const SharedVertices& b) {
  SharedVertices s;
  s.count = int(std::set_intersection(a.v.begin(), a.v.begin() + a.count, b.v.begin(), b.v.begin() + b.count,
                                      s.v.begin()) -
                s.v.begin());
  return s;
}

struct Node {
  Box box;
  std::uint32_t begin = 0, end = 0;           // prims of this subtree
  std::uint32_t left = kNoChild, right = kNoChild;
  // How many vertices all prims of the subtree share (shared_ has them): read with the node,
  // so the rare pair of nodes that both have some is the only one that looks them up.
  std::int32_t shared_count = 0;
  bool is_leaf() const { return left == kNoChild; }
};

// Work units already spent by all tasks, and the limit. Tasks count locally and add their
// count here every kFlushWork units, so the shared counter is touched rarely.
struct WorkBudget {
  std::atomic<std::size_t> spent{0};
  std::atomic<std::size_t> visited{0};
  std::size_t limit = 0;
  // Read by every node pair of every task: on a cache line of its own, away from the counters
  // the tasks add to.
  alignas(64) std::atomic<bool> exhausted{false};
};

constexpr std::size_t kFlushWork = 4096;
// A pair handed to the visitor costs it far more than a box test (the narrow phase's filters).
constexpr std::size_t kVisitWork = 8;

// One task's count, added to the budget when it grows large and when the task ends.
struct LocalWork {
  WorkBudget& budget;
  std::size_t work = 0, visited = 0;
  explicit LocalWork(WorkBudget& b) : budget(b) {}
  LocalWork(const LocalWork&) = delete;
  LocalWork& operator=(const LocalWork&) = delete;
  ~LocalWork() { flush(); }
  void add(std::size_t units) {
    work += units;
    if (work >= kFlushWork) flush();
  }
  void flush() {
    if (work == 0 && visited == 0) return;
    const std::size_t total = budget.spent.fetch_add(work, std::memory_order_relaxed) + work;
    budget.visited.fetch_add(visited, std::memory_order_relaxed);
    work = visited = 0;
    if (total > budget.limit) budget.exhausted.store(true, std::memory_order_relaxed);
  }
  bool stopped() const { return budget.exhausted.load(std::memory_order_relaxed); }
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

}  // namespace

class FaceTree {
 public:
  FaceTree(const Mesh& mesh, std::span<const std::uint32_t> faces) {
    fill_in_morton_order(mesh, faces);
    if (!prims_.empty()) {
      nodes_.reserve(4 * prims_.size() / kLeafSize + 2);
      shared_.reserve(nodes_.capacity());
      build(0, std::uint32_t(prims_.size()));
    }
  }

  BoxOverlapSearch collide_with_itself(std::span<const std::uint8_t> skip_shared, std::size_t max_work, bool parallel,
                                       const FacePairVisitor& visit) {
    skip_shared_ = skip_shared;
    parallel_depth_ = parallel ? kParallelDepth : 0;
    WorkBudget budget;
    budget.limit = max_work;
    if (!nodes_.empty()) {
      LocalWork work(budget);
      self(0, 0, work, visit);
    }
    return {budget.spent.load(), budget.visited.load(), !budget.exhausted.load()};
  }

 private:
  std::vector<Prim> prims_;
  std::vector<std::uint64_t> codes_;  // parallel to prims_
  std::vector<Node> nodes_;
  std::vector<SharedVertices> shared_;  // per node: the vertices all prims of its subtree have
  std::span<const std::uint8_t> skip_shared_;
  int parallel_depth_ = kParallelDepth;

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
    shared_.push_back({});
    Node node;
    SharedVertices shared;
    node.begin = begin;
    node.end = end;
    if (end - begin <= kLeafSize) {
      node.box = prims_[begin].box;
      shared = vertices_of(prims_[begin].vertices);
      for (std::uint32_t i = begin + 1; i < end; ++i) {
        node.box = merged(node.box, prims_[i].box);
        shared = common(shared, vertices_of(prims_[i].vertices));
      }
    } else {
      const std::uint32_t mid = split_point(begin, end);
      node.left = build(begin, mid);
      node.right = build(mid, end);
      node.box = merged(nodes_[node.left].box, nodes_[node.right].box);
      shared = common(shared_[node.left], shared_[node.right]);
    }
    node.shared_count = shared.count;
    nodes_[index] = node;
    shared_[index] = shared;
    return index;
  }

  void visit_if_overlapping(const Prim& p, const Prim& q, LocalWork& work, const FacePairVisitor& visit) const {
    if (overlap(p.box, q.box) && !skipped(p, q, skip_shared_)) {
      ++work.visited;
      work.add(kVisitWork);
      visit(std::min(p.face, q.face), std::max(p.face, q.face));
    }
  }

  // Can no pair of prims across the two groups give an intersection line? Every such pair
  // shares at least the vertices both groups have in common, so skipped() holds for all of them
  // when that is an edge or a simple-fan vertex. And when both boxes are flat on one axis at the
  // same value, every face of both lies in that plane: coplanar overlap draws no curve (the
  // narrow phase drops such pairs), and flat meshes are often axis-aligned.
  bool all_pairs_skipped(std::uint32_t ia, std::uint32_t ib) const {
    const Node& a = nodes_[ia];
    const Node& b = nodes_[ib];
    if (a.shared_count > 0 && b.shared_count > 0) {  // rare on ordinary meshes: test it first
      const SharedVertices both = common(shared_[ia], shared_[ib]);
      if (both.count >= 2 || (both.count == 1 && !skip_shared_.empty() && skip_shared_[both.v[0]])) return true;
    }
    for (int k = 0; k < 3; ++k)
      if (a.box.lo[k] == a.box.hi[k] && b.box.lo[k] == b.box.hi[k] && a.box.lo[k] == b.box.lo[k]) return true;
    return false;
  }

  void self(std::uint32_t n, int depth, LocalWork& work, const FacePairVisitor& visit) const {
    const Node& node = nodes_[n];
    work.add(1);
    if (work.stopped() || all_pairs_skipped(n, n)) return;
    if (node.is_leaf()) {
      const std::uint32_t size = node.end - node.begin;
      work.add(std::size_t(size) * (size - 1) / 2);
      for (std::uint32_t i = node.begin; i < node.end; ++i)
        for (std::uint32_t j = i + 1; j < node.end; ++j) visit_if_overlapping(prims_[i], prims_[j], work, visit);
      return;
    }
    if (depth < parallel_depth_) {
      tbb::parallel_invoke([&] { LocalWork w(work.budget); self(node.left, depth + 1, w, visit); },
                           [&] { LocalWork w(work.budget); self(node.right, depth + 1, w, visit); },
                           [&] { LocalWork w(work.budget); cross(node.left, node.right, depth + 1, w, visit); });
    } else {
      self(node.left, depth + 1, work, visit);
      self(node.right, depth + 1, work, visit);
      cross(node.left, node.right, depth + 1, work, visit);
    }
  }

  void cross(std::uint32_t a, std::uint32_t b, int depth, LocalWork& work, const FacePairVisitor& visit) const {
    const Node& na = nodes_[a];
    const Node& nb = nodes_[b];
    work.add(1);
    if (!overlap(na.box, nb.box) || work.stopped() || all_pairs_skipped(a, b)) return;
    if (na.is_leaf() && nb.is_leaf()) {
      work.add(std::size_t(na.end - na.begin) * (nb.end - nb.begin));
      // Only prims that reach into the other leaf's box can overlap one of its prims: most
      // leaf pairs touch at a corner, and testing each side against the other's box first
      // leaves a pair or two of the 64.
      std::array<std::uint32_t, kLeafSize> from_a, from_b;
      std::size_t count_a = 0, count_b = 0;
      for (std::uint32_t i = na.begin; i < na.end; ++i)
        if (overlap(prims_[i].box, nb.box)) from_a[count_a++] = i;
      if (count_a == 0) return;
      for (std::uint32_t j = nb.begin; j < nb.end; ++j)
        if (overlap(prims_[j].box, na.box)) from_b[count_b++] = j;
      for (std::size_t i = 0; i < count_a; ++i)
        for (std::size_t j = 0; j < count_b; ++j) visit_if_overlapping(prims_[from_a[i]], prims_[from_b[j]], work, visit);
      return;
    }
    // Descend into the bigger subtree (or the only inner node).
    const bool split_b = na.is_leaf() || (!nb.is_leaf() && nb.end - nb.begin > na.end - na.begin);
    const std::uint32_t keep = split_b ? a : b;
    const Node& split = split_b ? nb : na;
    if (depth < parallel_depth_) {
      tbb::parallel_invoke([&] { LocalWork w(work.budget); cross(keep, split.left, depth + 1, w, visit); },
                           [&] { LocalWork w(work.budget); cross(keep, split.right, depth + 1, w, visit); });
    } else {
      cross(keep, split.left, depth + 1, work, visit);
      cross(keep, split.right, depth + 1, work, visit);
    }
  }
};

void for_each_box_overlap(const Mesh& mesh, std::span<const std::uint32_t> faces,
                          std::span<const std::uint8_t> skip_shared, const FacePairVisitor& visit) {
  FaceTree tree(mesh, faces);
  tree.collide_with_itself(skip_shared, std::numeric_limits<std::size_t>::max(), true, visit);
}

BoxOverlapSearch for_each_box_overlap_within(const Mesh& mesh, std::span<const std::uint32_t> faces,
                                             std::span<const std::uint8_t> skip_shared, std::size_t max_work,
                                             bool parallel, const FacePairVisitor& visit) {
  FaceTree tree(mesh, faces);
  return tree.collide_with_itself(skip_shared, max_work, parallel, visit);
}

FaceBoxTree::FaceBoxTree(const Mesh& mesh, std::span<const std::uint32_t> faces)
    : tree_(std::make_unique<FaceTree>(mesh, faces)) {}
FaceBoxTree::~FaceBoxTree() = default;
FaceBoxTree::FaceBoxTree(FaceBoxTree&&) noexcept = default;
FaceBoxTree& FaceBoxTree::operator=(FaceBoxTree&&) noexcept = default;

BoxOverlapSearch FaceBoxTree::collide_with_itself(std::span<const std::uint8_t> skip_shared, std::size_t max_work,
                                                  bool parallel, const FacePairVisitor& visit) {
  return tree_->collide_with_itself(skip_shared, max_work, parallel, visit);
}

}  // namespace lw::detail
