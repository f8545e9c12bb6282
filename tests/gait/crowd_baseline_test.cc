// crowd_baseline.h: bad input is refused; the naive per-gait crowd poses every character as the
// collapsed evaluator does (to its float accuracy), extrapolated weights included.
#include "gaitspace/gait/crowd_baseline.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/gait/gait_fit.h"
#include "non_finite.h"
#include "walks.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

// Two walker styles fitted (paper form) into one set.
GaitSet TwoStyles() {
  GaitSet set;
  for (const char* name : {"normal", "tired"}) {
    GaitFitOptions o;
    o.name = name;
    o.space = set.space;
    Expected<GaitModel> g = FitGait(testing::Walk(*motion::WalkStyleByName(name), 4, 30), o);
    EXPECT_TRUE(g.ok()) << g.error();
    if (g) {
      EXPECT_TRUE(set.Add(std::move(g).value()).ok());
    }
  }
  return set;
}

TEST(NaiveCrowdPoseTest, BadInputIsRefused) {
  const GaitSet set = TwoStyles();
  EXPECT_THAT(NaiveCrowdPose::Create(GaitSet{}, {}, 1).error(), HasSubstr("posture space"));
  EXPECT_THAT(NaiveCrowdPose::Create(set, std::vector<double>{0.5}, 1).error(), HasSubstr("1 x 2"));
  EXPECT_THAT(NaiveCrowdPose::Create(set, std::vector<double>{0.5, kNaN}, 1).error(), HasSubstr("finite"));
  EXPECT_THAT(NaiveCrowdPose::Create(set, std::vector<double>{-40, 0}, 1).error(), HasSubstr("not positive"));
  EXPECT_TRUE(NaiveCrowdPose::Create(set, std::vector<double>{0.5, 0.5}, 1).ok());
}

TEST(NaiveCrowdPoseTest, PosesAsTheCollapsedEvaluator) {
  const GaitSet set = TwoStyles();
  constexpr int kN = 40;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uw(-0.5, 1.5), up(0.0, 3.0);
  std::vector<double> weights, phases;
  for (int i = 0; i < 2 * kN; ++i) weights.push_back(uw(rng));
  for (int c = 0; c < kN; ++c) phases.push_back(up(rng));
  Expected<NaiveCrowdPose> naive = NaiveCrowdPose::Create(set, weights, kN);
  Expected<CrowdPoseEvaluator> fast = CrowdPoseEvaluator::Create(set, kN);
  ASSERT_TRUE(naive.ok() && fast.ok());
  for (int c = 0; c < kN; ++c) ASSERT_TRUE(fast->SetWeights(c, std::span(weights).subspan(2 * c, 2)).ok());
  ASSERT_EQ(naive->num_rotations(), fast->num_rotations());
  ASSERT_EQ(naive->num_angles(), fast->num_angles());
  const size_t nr = static_cast<size_t>(kN * fast->num_rotations() * 4), na = static_cast<size_t>(kN * fast->num_angles());
  std::vector<float> r1(nr), r2(nr), p1(kN * 3), p2(kN * 3), a1(na), a2(na);
  naive->Evaluate(phases, {r1, p1, a1});
  ASSERT_TRUE(fast->Evaluate(phases, {r2, p2, a2}).ok());
  double worst = 0, worst_m = 0;
  for (size_t k = 0; k < nr; k += 4) {
    const Eigen::Quaterniond a(r1[k], r1[k + 1], r1[k + 2], r1[k + 3]), b(r2[k], r2[k + 1], r2[k + 2], r2[k + 3]);
    const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
    worst = std::max(worst, 2 * std::atan2(d.vec().norm(), std::abs(d.w())));
  }
  for (size_t k = 0; k < p1.size(); ++k) worst_m = std::max(worst_m, double{std::abs(p1[k] - p2[k])});
  EXPECT_LT(worst, 1e-5) << "rad";
  EXPECT_LT(worst_m, 1e-4) << "m";   // the root's x at up to 3 strides
  std::vector<double> a = phases, b = phases;
  naive->AdvancePhases(0.1, a);
  fast->AdvancePhases(0.1, b);
  for (int c = 0; c < kN; ++c) EXPECT_NEAR(a[static_cast<size_t>(c)], b[static_cast<size_t>(c)], 1e-9);
}

}  // namespace
}  // namespace gaitspace::gait
