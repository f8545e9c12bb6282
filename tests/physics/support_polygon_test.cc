#include "gaitspace/physics/support_polygon.h"

#include <gtest/gtest.h>

namespace gaitspace::physics {
namespace {

TEST(ConvexHull, DropsInteriorAndCollinearPointsCounterClockwise) {
  const std::vector<Eigen::Vector2d> hull = ConvexHull(
      {{0, 0}, {1, 0}, {0.5, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.2, 0.7}, {1, 1}});
  ASSERT_EQ(hull.size(), 4u);
  double area2 = 0;  // shoelace: positive for counter-clockwise
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_DOUBLE_EQ(area2, 2.0);
}

TEST(ConvexHull, DegenerateSetsKeepTheirPoints) {
  EXPECT_TRUE(ConvexHull({}).empty());
  EXPECT_EQ(ConvexHull({{1, 2}, {1, 2}}).size(), 1u);
  EXPECT_EQ(ConvexHull({{0, 0}, {1, 1}}).size(), 2u);
  EXPECT_EQ(ConvexHull({{0, 0}, {1, 1}, {2, 2}}).size(), 2u);  // collinear: the segment's ends
}


}  // namespace
}  // namespace gaitspace::physics
