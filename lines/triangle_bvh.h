#pragma once
// Broad phase for intersection lines with a bound on its work (lines/triangle_bvh.cpp). The
// unbounded form, for_each_box_overlap, is declared in lines/extract_detail.h.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "lines/extract_detail.h"

namespace lw::detail {

struct BoxOverlapSearch {
  // Work units spent: one per pair of tree nodes compared, one per pair of faces compared in
  // the leaves (whether or not the pair was then skipped), and 8 more per pair visited.
  std::size_t work = 0;
  std::size_t visited = 0;  // pairs handed to the visitor
  bool complete = true;     // false: the budget ran out and some pairs were never looked at
};

// for_each_box_overlap that stops once about `max_work` work units are spent. Groups of faces
// that all share an edge, or all share one vertex marked in skip_shared, are skipped as a whole
// at the tree nodes, so fans of slivers around one vertex cost no work per pair.
//   parallel = true:  tasks in parallel; when the budget runs out the subset of pairs visited
//                     depends on thread timing.
//   parallel = false: one thread, a fixed order: the pairs visited before the budget runs out
//                     are the same from run to run.
BoxOverlapSearch for_each_box_overlap_within(const Mesh& mesh, std::span<const std::uint32_t> faces,
                                             std::span<const std::uint8_t> skip_shared, std::size_t max_work,
                                             bool parallel, const FacePairVisitor& visit);

class FaceTree;
// The same search in two steps: the tree over the faces' boxes, built once (alongside other
// work, and kept for a second, single-threaded search when the first ran out of budget), then
// any number of searches. The mesh and the faces must outlive it.
class FaceBoxTree {
 public:
  FaceBoxTree(const Mesh& mesh, std::span<const std::uint32_t> faces);
  ~FaceBoxTree();
  FaceBoxTree(FaceBoxTree&&) noexcept;
  FaceBoxTree& operator=(FaceBoxTree&&) noexcept;
  BoxOverlapSearch collide_with_itself(std::span<const std::uint8_t> skip_shared, std::size_t max_work,
                                       bool parallel, const FacePairVisitor& visit);

 private:
  std::unique_ptr<FaceTree> tree_;
};

}  // namespace lw::detail
