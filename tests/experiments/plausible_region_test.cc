// plausible_region.h: 4-connected regions of plausible grid cells and the hull checks.
#include "point_rows.h"
#include "experiments/plausible_region.h"

#include <gtest/gtest.h>

#include "experiments/weight_sampler.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::experiments {
namespace {

// A 5 x 5 grid over a, b in 0, 0.5, ..., 2 (c = 0): plausible where `plausible(i, j)`.
template <class F>
ResultsCsvContents Grid(F plausible) {
  ResultsCsvContents c;
  c.gait_names = {"a", "b", "c"};
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      c.rows.push_back(gaitspace::testing::PointRow(c.gait_names, static_cast<int>(c.rows.size()), {0.5 * i, 0.5 * j, 0},
                                         plausible(i, j) ? PointVerdict::kPlausible : PointVerdict::kImplausible));
    }
  }
  return c;
}

TEST(PlausibleRegionTest, NoGridRowsIsAnError) {
  ResultsCsvContents c = Grid([](int, int) { return true; });
  for (PointResult& r : c.rows) r.weights[2] = 1;
  EXPECT_FALSE(AnalyseGridRegion(c, 0, 1).ok());
}

TEST(PlausibleRegionTest, OneRegionHoldingTheHull) {
  Expected<RegionReport> r = AnalyseGridRegion(Grid([](int i, int j) { return i + j <= 4; }), 0, 1);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->cells, 25);
  EXPECT_EQ(r->plausible, 15);
  EXPECT_EQ(r->regions, 1);
  EXPECT_EQ(r->segment.points, 3);  // (1, 0), (0.5, 0.5), (0, 1)
  EXPECT_TRUE(r->segment.in_one_region);
  EXPECT_EQ(r->triangle.points, 6);
  EXPECT_TRUE(r->triangle.in_one_region);
}

TEST(PlausibleRegionTest, DiagonalTouchesDoNotJoinAndAHoleBreaksTheHull) {
  // (1, 0) and (0.5, 0.5) plausible, (0, 1) not; a lone plausible cell at the far corner.
  Expected<RegionReport> r = AnalyseGridRegion(
      Grid([](int i, int j) { return (i == 2 && j == 0) || (i == 1 && j == 1) || (i == 4 && j == 4); }), 0, 1);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->regions, 3);  // the two on the diagonal only touch at a corner
  EXPECT_EQ(r->segment.plausible, 2);
  EXPECT_FALSE(r->segment.in_one_region);
}

}  // namespace
}  // namespace gaitspace::experiments
