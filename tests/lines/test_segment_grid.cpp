// The segment hash shared by chain tidying and the plotter: known neighbours of hand-placed
// segments, and its invariant (every segment within cell / 2 of a point is met; none farther
// than 2 sqrt(2) cells) over random segments.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "lines/segment_grid.h"

namespace lw {
namespace {

using glm::dvec2;

std::set<std::uint32_t> near_ids(const SegmentGrid& grid, dvec2 q) {
  std::set<std::uint32_t> ids;
  grid.for_each_near(q, [&](std::uint32_t id) {
    ids.insert(id);
    return false;
  });
  return ids;
}

double distance_to_segment(dvec2 q, dvec2 a, dvec2 b) {
  const dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(q - (a + t * ab));
}

// Cells of side 2: cell (i, j) covers [2i, 2i+2) x [2j, 2j+2).
TEST(SegmentGrid, KnownNeighboursOfHandPlacedSegments) {
  SegmentGrid grid(2.0);
  grid.insert(0, {0.5, 0.5}, {9.5, 0.5});    // along row 0, cells x 0..4
  grid.insert(1, {0.5, 9.5}, {0.5, 9.5});    // a point (zero length), cell (0, 4)
  grid.insert(7, {-3.0, -3.0}, {-1.0, -1.0});  // negative cells (-2, -2) and (-1, -1)
  EXPECT_EQ(near_ids(grid, {5.0, 1.4}), (std::set<std::uint32_t>{0}));    // beside the middle
  EXPECT_EQ(near_ids(grid, {11.0, 0.5}), (std::set<std::uint32_t>{0}));   // one cell past its end
  EXPECT_EQ(near_ids(grid, {13.0, 0.5}), (std::set<std::uint32_t>{}));    // two cells past it
  EXPECT_EQ(near_ids(grid, {5.0, 6.5}), (std::set<std::uint32_t>{}));     // rows 2 and 3 away
  EXPECT_EQ(near_ids(grid, {1.0, 7.0}), (std::set<std::uint32_t>{1}));    // the cell below the point
  EXPECT_EQ(near_ids(grid, {0.5, 2.5}), (std::set<std::uint32_t>{0}));    // row 1: row 0 is near
  EXPECT_EQ(near_ids(grid, {0.1, 0.1}), (std::set<std::uint32_t>{0, 7}));  // cell (0,0): (-1,-1) is near
  EXPECT_EQ(near_ids(grid, {-4.5, -4.5}), (std::set<std::uint32_t>{7}));  // cell (-3,-3)
  EXPECT_EQ(near_ids(grid, {-6.5, -3.0}), (std::set<std::uint32_t>{}));   // cell (-4,-2)
}

// Each segment is met once per cell of the 3x3 it is registered in, in insertion order within
// a cell, and the walk stops when the callback says so.
TEST(SegmentGrid, VisitsEveryRegistrationUntilTold) {
  SegmentGrid grid(1.0);
  grid.insert(3, {0.5, 0.5}, {2.5, 0.5});  // cells (0,0), (1,0), (2,0)
  grid.insert(4, {1.5, 0.2}, {1.5, 0.8});  // cell (1,0) only
  std::vector<std::uint32_t> seen;
  EXPECT_TRUE(grid.for_each_near({1.5, 0.5}, [&](std::uint32_t id) {
    seen.push_back(id);
    return false;
  }));
  std::vector<std::uint32_t> sorted = seen;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::uint32_t>{3, 3, 3, 4}));
  seen.clear();
  grid.for_each_near({1.5, 0.5}, [&](std::uint32_t id) {
    seen.push_back(id);
    return id == 4;
  });
  // Row y = 0 from the left: cell (0, 0) holds 3, cell (1, 0) holds 3 then 4, where it stops.
  EXPECT_EQ(seen, (std::vector<std::uint32_t>{3, 3, 4}));
}

// A crowded neighbourhood (more registrations than the cap) calls nothing and says so; one
// at the cap is walked.
TEST(SegmentGrid, CrowdedNeighbourhoodsAreSkippedPastTheCap) {
  SegmentGrid grid(1.0);
  for (std::uint32_t id = 0; id < 10; ++id) grid.insert(id, {0.5, 0.5}, {0.5, 0.5});
  int calls = 0;
  const auto count = [&](std::uint32_t) {
    ++calls;
    return false;
  };
  EXPECT_FALSE(grid.for_each_near({0.5, 0.5}, count, 9));
  EXPECT_EQ(calls, 0);
  EXPECT_TRUE(grid.for_each_near({0.5, 0.5}, count, 10));
  EXPECT_EQ(calls, 10);
}

// The invariant over random segments of every length and direction, cells of 1.5: a query
// meets each segment within cell / 2 of it, and nothing farther than 2 sqrt(2) cells.
TEST(SegmentGrid, MeetsEverySegmentWithinHalfACellAndNothingFar) {
  const double cell = 1.5;
  SegmentGrid grid(cell);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> where(-40.0, 40.0), length(0.0, 12.0), angle(0.0, 6.283185307179586);
  std::vector<std::pair<dvec2, dvec2>> segments;
  for (std::uint32_t id = 0; id < 400; ++id) {
    const dvec2 a(where(rng), where(rng));
    const double l = length(rng), t = angle(rng);
    const dvec2 b = a + l * dvec2(std::cos(t), std::sin(t));
    segments.emplace_back(a, b);
    grid.insert(id, a, b);
  }
  int close_pairs = 0;
  for (int k = 0; k < 4000; ++k) {
    const dvec2 q(where(rng), where(rng));
    const std::set<std::uint32_t> met = near_ids(grid, q);
    for (std::uint32_t id = 0; id < segments.size(); ++id) {
      const double d = distance_to_segment(q, segments[id].first, segments[id].second);
      if (d <= 0.5 * cell) {
        ++close_pairs;
        EXPECT_TRUE(met.count(id)) << "segment " << id << " at " << d << " from (" << q.x << ", " << q.y << ")";
      }
      if (met.count(id)) {
        EXPECT_LT(d, 2.0 * std::sqrt(2.0) * cell) << id;
      }
    }
  }
  EXPECT_GT(close_pairs, 100);  // the random queries did come close to segments
}

// The build-once grid of chain tidying meets the same segments in the same order as the
// incremental one, for every query: random segments over a range of cells wide enough that its
// table grows several times (and negative cells), plus a crowd of zero-length segments at one
// point for the cap.
TEST(StaticSegmentGrid, SameVisitsAsSegmentGrid) {
  const double cell = 1.5;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> where(-300.0, 300.0), length(0.0, 40.0), angle(0.0, 6.283185307179586);
  std::vector<std::pair<dvec2, dvec2>> segments;
  for (int k = 0; k < 3000; ++k) {
    const dvec2 a(where(rng), where(rng));
    const double l = length(rng), t = angle(rng);
    segments.emplace_back(a, a + l * dvec2(std::cos(t), std::sin(t)));
  }
  for (int k = 0; k < 40; ++k) segments.emplace_back(dvec2(5.25, -7.5), dvec2(5.25, -7.5));
  SegmentGrid grid(cell);
  for (std::uint32_t id = 0; id < segments.size(); ++id) grid.insert(id, segments[id].first, segments[id].second);
  const StaticSegmentGrid fixed(cell, segments.size(), [&](std::uint32_t id) { return segments[id]; });
  std::vector<dvec2> queries{{5.25, -7.5}, {5.0, -6.0}};
  for (int k = 0; k < 3000; ++k) queries.emplace_back(where(rng), where(rng));
  std::size_t visits = 0, skipped = 0;
  for (const dvec2 q : queries)
    for (const std::size_t cap : {std::size_t(30), std::size_t(1000)}) {
      std::vector<std::uint32_t> a, b;
      const bool walked_a = grid.for_each_near(q, [&](std::uint32_t id) { return a.push_back(id), false; }, cap);
      const bool walked_b = fixed.for_each_near(q, [&](std::uint32_t id) { return b.push_back(id), false; }, cap);
      ASSERT_EQ(walked_a, walked_b) << q.x << ", " << q.y;
      ASSERT_EQ(a, b) << q.x << ", " << q.y;
      visits += a.size();
      skipped += !walked_a;
    }
  EXPECT_GT(visits, 10000u);  // the queries did meet segments
  EXPECT_GE(skipped, 2u);     // and the crowd was over the small cap
}

}  // namespace
}  // namespace lw
