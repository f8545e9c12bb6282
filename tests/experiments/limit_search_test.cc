// limit_search.h on analytic plausibility functions: it finds the boundary within the
// tolerance, with far fewer evaluations than a grid of that step, handles a ray plausible
// everywhere and one implausible at its origin, evaluates a shared origin once and stops when
// asked to.
#include "experiments/limit_search.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

namespace gaitspace::experiments {
namespace {

// "Plausible iff max |w_i| < limit", counting the points it is asked about.
struct Analytic {
  double limit = 1.37;
  int calls = 0;
  BatchEvaluator Evaluator() {
    return [this](const std::vector<std::vector<double>>& batch) -> std::optional<std::vector<bool>> {
      std::vector<bool> out;
      for (const std::vector<double>& w : batch) {
        ++calls;
        double m = 0;
        for (double x : w) m = std::max(m, std::abs(x));
        out.push_back(m < limit);
      }
      return out;
    };
  }
};

Ray OneGaitRay() { return {"+a", {0.0}, {1.0}, }; }

// What a grid of `step` over [0, max] answers: the last plausible point before the first
// implausible one, and how many points it evaluates (all of them, or up to the first failure).
struct GridAnswer {
  double last_plausible = 0;
  int points = 0, points_to_first_failure = 0;
};
GridAnswer Grid(double limit, double max, double step) {
  GridAnswer g;
  bool failed = false;
  for (int i = 0; i * step <= max + 1e-9; ++i) {
    ++g.points;
    if (failed) continue;
    ++g.points_to_first_failure;
    if (i * step < limit) {
      g.last_plausible = i * step;
    } else {
      failed = true;
    }
  }
  return g;
}

TEST(LimitSearchTest, InvalidOptionsAreRefused) {
  std::string e;
  EXPECT_TRUE(LimitSearchOptions{}.IsValid(&e)) << e;
  LimitSearchOptions o;
  o.max_t = 0;
  EXPECT_FALSE(o.IsValid(&e));
  o = {};
  o.bracket_step = -1;
  EXPECT_FALSE(o.IsValid(&e));
  o = {};
  o.tolerance = std::nan("");
  EXPECT_FALSE(o.IsValid(&e));
  o = {};
  o.tolerance = 1e-300;
  EXPECT_FALSE(o.IsValid(&e));
}

TEST(LimitSearchTest, FindsTheLimitWithinToleranceWithFarFewerEvaluationsThanAGrid) {
  for (const double limit : {1.37, 0.2, 2.96, 0.5, 1.0}) {
    SCOPED_TRACE(limit);
    Analytic f{limit};
    const LimitSearchOptions o;  // max 3, step 0.5, tolerance 0.05
    const LimitSearchResult r = SearchLimits({OneGaitRay()}, o, f.Evaluator());
    ASSERT_EQ(r.rays.size(), 1u);
    const RayLimit& l = r.rays[0];
    ASSERT_EQ(l.kind, LimitKind::kFound);
    EXPECT_LT(l.last_plausible_t, limit);
    EXPECT_GE(l.first_implausible_t, limit);
    EXPECT_LE(l.first_implausible_t - l.last_plausible_t, o.tolerance);
    EXPECT_EQ(r.evaluations, f.calls);
    EXPECT_EQ(static_cast<size_t>(r.evaluations), l.t.size());
    const GridAnswer g = Grid(limit, o.max_t, o.tolerance);
    EXPECT_NEAR(l.last_plausible_t, g.last_plausible, o.tolerance);  // the same answer
    EXPECT_GE(g.points, 5 * r.evaluations) << "grid " << g.points << " vs search " << r.evaluations;
    std::printf("limit %.2f: search %d evaluations, grid %d (%d up to its first failure), %.1fx fewer\n", limit,
                r.evaluations, g.points, g.points_to_first_failure, static_cast<double>(g.points) / r.evaluations);
  }
}

TEST(LimitSearchTest, PlausibleEverywhereIsNotFoundWithinRange) {
  Analytic f{100.0};
  const LimitSearchResult r = SearchLimits({OneGaitRay()}, {}, f.Evaluator());
  EXPECT_EQ(r.rays[0].kind, LimitKind::kPlausibleThroughout);
  EXPECT_EQ(r.rays[0].last_plausible_t, 3.0);
  EXPECT_EQ(r.evaluations, 7);  // 0, 0.5, ..., 3
  EXPECT_STREQ(LimitKindName(r.rays[0].kind), "not found within range");
}

TEST(LimitSearchTest, ImplausibleAtTheOriginStopsAtOnce) {
  Analytic f{-1.0};
  const LimitSearchResult r = SearchLimits({OneGaitRay()}, {}, f.Evaluator());
  EXPECT_EQ(r.rays[0].kind, LimitKind::kImplausibleAtOrigin);
  EXPECT_EQ(r.evaluations, 1);
}

TEST(LimitSearchTest, TheLastBracketStepIsClippedToTheRange) {
  Analytic f{2.9};
  LimitSearchOptions o;
  o.max_t = 2.2;
  const LimitSearchResult r = SearchLimits({OneGaitRay()}, o, f.Evaluator());
  EXPECT_EQ(r.rays[0].kind, LimitKind::kPlausibleThroughout);
  EXPECT_EQ(r.rays[0].t.back(), 2.2);
}

TEST(LimitSearchTest, RaysShareTheirOriginAndAdvanceInRounds) {
  const std::vector<std::string> names = {"a", "b", "c"};
  const std::vector<Ray> rays = LimitRays(names, -1);
  ASSERT_EQ(rays.size(), 6u);
  EXPECT_EQ(rays[0].name, "+a");
  EXPECT_EQ(rays[1].name, "-a");
  EXPECT_EQ(rays[3].At(2.0), (std::vector<double>{0, -2, 0}));
  Analytic f{1.37};
  const LimitSearchResult r = SearchLimits(rays, {}, f.Evaluator());
  for (const RayLimit& l : r.rays) EXPECT_EQ(l.kind, LimitKind::kFound);
  // Alone each ray needs n evaluations including the origin; together the origin is one.
  Analytic alone{1.37};
  const int one = SearchLimits({rays[0]}, {}, alone.Evaluator()).evaluations;
  EXPECT_EQ(r.evaluations, 6 * (one - 1) + 1);
  EXPECT_EQ(r.rounds, one);
}

TEST(LimitSearchTest, RaysFromAGaitAimAtTheOthers) {
  const std::vector<Ray> rays = LimitRays({"normal", "tired", "proud"}, 0);
  ASSERT_EQ(rays.size(), 4u);
  EXPECT_EQ(rays[0].name, "+tired");
  EXPECT_EQ(rays[0].At(0), (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(rays[0].At(1), (std::vector<double>{0, 1, 0}));      // t = 1 is tired
  EXPECT_EQ(rays[1].At(0.5), (std::vector<double>{1.5, -0.5, 0}));  // away from tired
  EXPECT_EQ(rays[3].name, "-proud");
}

TEST(LimitSearchTest, AStoppedEvaluatorStopsTheSearch) {
  int rounds = 0;
  const LimitSearchResult r = SearchLimits(
      {OneGaitRay()}, {}, [&](const std::vector<std::vector<double>>& batch) -> std::optional<std::vector<bool>> {
        if (++rounds > 2) return std::nullopt;
        return std::vector<bool>(batch.size(), true);
      });
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.rays[0].kind, LimitKind::kStopped);
  EXPECT_EQ(r.evaluations, 2);
}

}  // namespace
}  // namespace gaitspace::experiments
