// The pieces of a variable-width stroke's outline that every drawer shares.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/polyline.h"

namespace lw {
namespace {

double shoelace(const std::array<glm::dvec2, 4>& q) {
  double area = 0;
  for (int k = 0; k < 4; ++k) area += q[k].x * q[(k + 1) % 4].y - q[(k + 1) % 4].x * q[k].y;
  return 0.5 * area;
}

TEST(TangentQuad, EqualRadiiGiveTheRectangleAlongTheSegment) {
  const auto q = tangent_quad({1, 2}, {11, 2}, 3, 3);
  ASSERT_TRUE(q);
  EXPECT_NEAR(shoelace(*q), 10.0 * 6.0, 1e-12);  // positive: wound like a circle
  for (const glm::dvec2& p : *q) {
    EXPECT_NEAR(std::abs(p.y - 2.0), 3.0, 1e-12);
    EXPECT_TRUE(std::abs(p.x - 1.0) < 1e-12 || std::abs(p.x - 11.0) < 1e-12);
  }
}

TEST(TangentQuad, TouchesBothCirclesAtRightAngles) {
  const glm::dvec2 a(0, 0), b(8, 6);
  const double r0 = 1.0, r1 = 3.0;
  const auto q = tangent_quad(a, b, r0, r1);
  ASSERT_TRUE(q);
  EXPECT_GT(shoelace(*q), 0.0);
  // Corners 0 and 3 lie on the circle at a, 1 and 2 on the one at b; each side 0-1 and 3-2 is
  // tangent to both (perpendicular to the radius at its ends).
  EXPECT_NEAR(glm::length((*q)[0] - a), r0, 1e-12);
  EXPECT_NEAR(glm::length((*q)[3] - a), r0, 1e-12);
  EXPECT_NEAR(glm::length((*q)[1] - b), r1, 1e-12);
  EXPECT_NEAR(glm::length((*q)[2] - b), r1, 1e-12);
  EXPECT_NEAR(glm::dot((*q)[1] - (*q)[0], (*q)[0] - a), 0.0, 1e-9);
  EXPECT_NEAR(glm::dot((*q)[1] - (*q)[0], (*q)[1] - b), 0.0, 1e-9);
}

TEST(TangentQuad, NoneWhenOneDiscHoldsTheOtherOrTheEndsCoincide) {
  EXPECT_FALSE(tangent_quad({0, 0}, {1, 0}, 5, 1));
  EXPECT_FALSE(tangent_quad({2, 3}, {2, 3}, 1, 1));
}

}  // namespace
}  // namespace lw
