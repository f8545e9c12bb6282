// sweep_shapes.h: which lines and grids rows lie on, the origin of a line, and the limit each
// way from it (the rows of a limit search give its bracket back).
#include "point_rows.h"
#include "experiments/sweep_shapes.h"

#include <gtest/gtest.h>

#include "experiments/weight_sampler.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::experiments {
namespace {

const std::vector<std::string> kNames = {"a", "b", "c"};

PointResult Row(int id, std::vector<double> w, bool plausible, std::string reason = "skate_m_per_m 0.5 > max 0.45") {
  return gaitspace::testing::PointRow(kNames, id, std::move(w), plausible, reason);
}

ResultsCsvContents Csv(std::vector<PointResult> rows) { return gaitspace::testing::RowsCsv(kNames, std::move(rows)); }

TEST(SweepShapesTest, LimitSearchFromTheAverageGivesItsBracketsBack) {
  // Rays +b and -b from the average, in the limit search's order (bracket steps, bisection).
  int id = 0;
  std::vector<PointResult> rows = {Row(id++, {0, 0, 0}, true)};
  for (double t : {0.5, 1.0, 1.5, 1.25, 1.375}) rows.push_back(Row(id++, {0, t, 0}, t <= 1.25));
  for (double t : {-0.5, -1.0}) rows.push_back(Row(id++, {0, t, 0}, t > -1.0, "id_residual_mean_bw 0.2 > max 0.1"));
  const ResultsCsvContents csv = Csv(rows);
  const SweepShapes s = FindSweepShapes(csv);
  ASSERT_EQ(s.lines.size(), 1u);
  EXPECT_TRUE(s.grids.empty());
  const SweepLine& l = s.lines[0];
  EXPECT_EQ(l.name, "w_b");
  EXPECT_EQ(l.shape.Args(), (std::vector<std::string>{"--direction", "b"}));
  EXPECT_EQ(l.t, (std::vector<double>{-1.0, -0.5, 0, 0.5, 1.0, 1.25, 1.375, 1.5}));
  ASSERT_NE(l.origin, nullptr);
  EXPECT_EQ(l.origin->id, 0);
  EXPECT_EQ(l.up.status, WayStatus::kLimit);
  EXPECT_EQ(l.up.last_plausible_t, 1.25);
  EXPECT_EQ(l.up.first_implausible_t, 1.375);
  EXPECT_EQ(l.up.points, 5);
  ASSERT_NE(l.up.last_plausible, nullptr);
  EXPECT_EQ(l.up.last_plausible->weights[1], 1.25);
  EXPECT_EQ(l.down.status, WayStatus::kLimit);
  EXPECT_EQ(l.down.last_plausible_t, -0.5);
  EXPECT_EQ(l.down.first_implausible_t, -1.0);
  ASSERT_NE(l.down.first_implausible, nullptr);
  EXPECT_EQ(l.down.first_implausible->reasons.front(), "id_residual_mean_bw 0.2 > max 0.1");
}

TEST(SweepShapesTest, WaysThatNeverFailOrFailAtTheOrigin) {
  const ResultsCsvContents ok = Csv({Row(0, {0, 0, 0}, true), Row(1, {0, 0, 1}, true), Row(2, {0, 0, 2}, true)});
  const SweepShapes s = FindSweepShapes(ok);
  ASSERT_EQ(s.lines.size(), 1u);
  EXPECT_EQ(s.lines[0].up.status, WayStatus::kPlausibleThroughout);
  EXPECT_EQ(s.lines[0].up.last_plausible_t, 2);
  EXPECT_EQ(s.lines[0].down.status, WayStatus::kNoPoints);

  const ResultsCsvContents bad = Csv({Row(0, {0, 0, 0}, false), Row(1, {0, 0, 1}, true), Row(2, {0, 0, 2}, true)});
  EXPECT_EQ(FindSweepShapes(bad).lines[0].up.status, WayStatus::kImplausibleAtOrigin);
  // Without the origin measured the way has no known start either.
  const ResultsCsvContents none = Csv({Row(1, {0, 0, 1}, true), Row(2, {0, 0, 2}, true), Row(3, {0, 0, 3}, true)});
  EXPECT_EQ(FindSweepShapes(none).lines[0].origin, nullptr);
  EXPECT_EQ(FindSweepShapes(none).lines[0].up.status, WayStatus::kImplausibleAtOrigin);
  // Too few points for a line.
  EXPECT_TRUE(FindSweepShapes(Csv({Row(0, {0, 0, 0}, true), Row(1, {0, 0, 1}, true)})).lines.empty());
}

TEST(SweepShapesTest, LinesFromAGaitTakeItAsTheirOrigin) {
  // A limit search from c: rays towards a and b, both ways (w_c = 1 - t, w_G = t).
  std::vector<PointResult> rows = {Row(0, {0, 0, 1}, true)};
  int id = 1;
  for (double t : {0.5, 1.0, -0.5, -1.0}) {
    rows.push_back(Row(id++, {t, 0, 1 - t}, std::abs(t) < 1));
    rows.push_back(Row(id++, {0, t, 1 - t}, t > -1));
  }
  const ResultsCsvContents csv = Csv(rows);
  const SweepShapes s = FindSweepShapes(csv);
  ASSERT_EQ(s.lines.size(), 2u);
  EXPECT_EQ(s.lines[0].name, "c -> a");  // c is on both lines, a and b on one each
  EXPECT_EQ(s.lines[0].shape.Args(), (std::vector<std::string>{"--line", "c:a"}));
  EXPECT_EQ(s.lines[1].name, "c -> b");
  EXPECT_EQ(s.lines[0].up.status, WayStatus::kLimit);
  EXPECT_EQ(s.lines[0].up.last_plausible_t, 0.5);
  EXPECT_EQ(s.lines[1].up.status, WayStatus::kPlausibleThroughout);
  EXPECT_EQ(s.lines[1].down.first_implausible_t, -1.0);
}

TEST(SweepShapesTest, GridsAndScatteredSamples) {
  std::vector<PointResult> rows;
  int id = 0;
  for (double y : {0.0, 0.5, 1.0}) {
    for (double x : {0.0, 0.5, 1.0}) rows.push_back(Row(id++, {x, y, 0}, x + y <= 1));
  }
  const ResultsCsvContents grid = Csv(rows);
  const SweepShapes s = FindSweepShapes(grid);
  ASSERT_EQ(s.grids.size(), 1u);
  EXPECT_EQ(s.grids[0].name, "a x b");
  EXPECT_EQ(s.grids[0].shape.Args(), (std::vector<std::string>{"--grid", "a,b"}));
  EXPECT_EQ(s.grids[0].points, 9);
  // Its axes and its anti-diagonal (the hull a-b) are lines too.
  std::vector<std::string> names;
  for (const SweepLine& l : s.lines) names.push_back(l.name);
  EXPECT_EQ(names, (std::vector<std::string>{"w_a", "w_b", "a -> b"}));

  const ResultsCsvContents halton = Csv({Row(0, {0.1, 0.2, 0.3}, true), Row(1, {0.4, 0.5, 0.6}, true),
                                         Row(2, {0.7, 0.8, 0.9}, false), Row(3, {0.2, 0.9, 0.4}, true)});
  const SweepShapes none = FindSweepShapes(halton);
  EXPECT_TRUE(none.lines.empty());
  EXPECT_TRUE(none.grids.empty());
}

}  // namespace
}  // namespace gaitspace::experiments
