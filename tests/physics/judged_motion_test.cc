// judged_motion.h: what `blend --bvh` writes is the motion the verdict judged. Without a
// clean-up it is the sampled blend itself; with one, the cleaned motion, which `check` of the
// file as a clip judges as `check` of the gait judged it.
#include "gaitspace/physics/judged_motion.h"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/physics/check.h"
#include "physics_fixtures.h"
#include "test_paths.h"

namespace gaitspace::physics {
namespace {

// Two dataset-1 takes whose raw models skid (happy, active: implausible raw, plausible
// cleaned, ContactCleanupSets), fitted with `fit`'s defaults into one set, with its humanoid.
struct TwoStyles {
  gait::GaitSet set;
  testing::Built body;
};

TwoStyles FitTwoStyles() {
  const std::string dir = gaitspace::testing::SharedDataDir() + "/bandai-namco-walk-dataset-1/dataset-1_walk_";
  TwoStyles out;
  out.set = testing::FitEachClipOrDie({dir + "happy_002.bvh", dir + "active_002.bvh"}, {"happy", "active"});
  if (out.set.gaits.size() == 2) out.body = testing::BuildSetBodyOrDie(out.set);
  return out;
}

// The two styles fitted once for every test (a fit of two real takes takes seconds).
class JudgedMotionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { two_ = new TwoStyles(FitTwoStyles()); }
  static void TearDownTestSuite() {
    delete two_;
    two_ = nullptr;
  }
  void SetUp() override { ASSERT_TRUE(two_->body.model); }

  static TwoStyles* two_;
  const gait::GaitSet& set = two_->set;
  const Humanoid* h = &two_->body.humanoid;
  const MjModelPtr* m = &two_->body.model;
};
TwoStyles* JudgedMotionTest::two_ = nullptr;

TEST_F(JudgedMotionTest, WithoutACleanUpItIsTheSampledBlend) {
  Expected<gait::PostureSeries> s = gait::BlendGaits(set, std::vector<double>{0.5, 0.5});
  ASSERT_TRUE(s.ok()) << s.error();
  gait::GaitSamplingOptions so;
  Expected<JudgedMotion> j = SampleJudgedGait(*h, m->get(), *s, *set.space, so, std::nullopt);
  ASSERT_TRUE(j.ok()) << j.error();
  Expected<motion::Motion> raw = gait::SampleGait(*s, *set.space, so);
  ASSERT_TRUE(raw.ok()) << raw.error();
  EXPECT_FALSE(j->cleaned);
  EXPECT_EQ(j->motion.clip.values, raw->clip.values);
}

// Each input written cleaned and checked as a clip gets the verdict `check` gave the gait, and
// the raw blend written as a clip is no better. Measured (4 strides): happy 0.042 bw as a gait,
// 0.033 as the cleaned clip, 0.101 as the raw clip; active 0.029 / 0.029 / 0.032.
TEST_F(JudgedMotionTest, TheCleanedClipIsJudgedAsTheGaitWas) {
  for (size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(set.gaits[i].name);
    std::vector<double> w(2, 0.0);
    w[i] = 1.0;
    Expected<gait::PostureSeries> s = gait::BlendGaits(set, w);
    ASSERT_TRUE(s.ok()) << s.error();
    CheckOptions o;
    o.reference.cycles = 4;
    Expected<CheckResult> as_gait = CheckGait(*h, m->get(), *s, *set.space, o);
    ASSERT_TRUE(as_gait.ok()) << as_gait.error();
    gait::GaitSamplingOptions so;
    so.cycles = 4;
    Expected<JudgedMotion> cleaned = SampleJudgedGait(*h, m->get(), *s, *set.space, so, ContactCleanupOptions{});
    ASSERT_TRUE(cleaned.ok()) << cleaned.error();
    ASSERT_TRUE(cleaned->cleaned) << cleaned->why;
    Expected<JudgedMotion> raw = SampleJudgedGait(*h, m->get(), *s, *set.space, so, std::nullopt);
    ASSERT_TRUE(raw.ok()) << raw.error();
    EXPECT_NE(cleaned->motion.clip.values, raw->motion.clip.values);
    // Each file is judged as a clip, on the humanoid a clip of it builds.
    const CheckResult as_clip = testing::CheckClipOrDie(cleaned->motion), raw_clip = testing::CheckClipOrDie(raw->motion);
    std::printf("[ measured ] %s: gait %s %.3f bw, cleaned clip %s %.3f bw, raw clip %s %.3f bw\n",
                set.gaits[i].name.c_str(), VerdictName(as_gait->verdict.kind).data(),
                *as_gait->metrics.Get("id_residual_mean_bw"), VerdictName(as_clip.verdict.kind).data(),
                *as_clip.metrics.Get("id_residual_mean_bw"), VerdictName(raw_clip.verdict.kind).data(),
                *raw_clip.metrics.Get("id_residual_mean_bw"));
    EXPECT_TRUE(as_gait->verdict.plausible());
    EXPECT_EQ(as_clip.verdict.kind, as_gait->verdict.kind);
    // The clean-up never hurts. (The raw blend's stance feet slip: happy's beyond the slip
    // allowance, implausible at ~0.10 bw; active's within it, ~0.03 bw as cleaned.)
    EXPECT_GE(*raw_clip.metrics.Get("id_residual_mean_bw"), *as_clip.metrics.Get("id_residual_mean_bw") - 0.005);
  }
}

// A clip's verdict does not depend on how many strides it holds: each input and the 50/50 blend,
// cleaned and raw, written with 4 and with 10 strides (seamless loops: a clip of 4 is played on
// to the 10 judged) get one verdict, their residual mean within 0.01 bw or 15 %. Measured: within
// 0.004 bw but happy's raw blend (it skids): 0.238 bw at 4 strides, 0.212 at 10, both implausible.
TEST_F(JudgedMotionTest, FourAndTenStridesOfOneBlendAgree) {
  for (const std::vector<double>& w : std::vector<std::vector<double>>{{1, 0}, {0, 1}, {0.5, 0.5}}) {
    Expected<gait::PostureSeries> s = gait::BlendGaits(set, w);
    ASSERT_TRUE(s.ok()) << s.error();
    for (const bool clean : {true, false}) {
      SCOPED_TRACE(std::to_string(w[0]) + (clean ? " cleaned" : " raw"));
      std::optional<ContactCleanupOptions> cleanup;
      if (clean) cleanup = ContactCleanupOptions{};
      std::vector<CheckResult> r;
      for (const int cycles : {4, 10}) {
        gait::GaitSamplingOptions so;
        so.cycles = cycles;
        Expected<JudgedMotion> j = SampleJudgedGait(*h, m->get(), *s, *set.space, so, cleanup);
        ASSERT_TRUE(j.ok()) << j.error();
        r.push_back(testing::CheckClipOrDie(j->motion));
      }
      std::printf("[ measured ] happy %.1f, %s: 4 strides %s %.3f bw (p95 %.3f), 10 strides %s %.3f bw (p95 %.3f)\n", w[0],
                  clean ? "cleaned" : "raw", VerdictName(r[0].verdict.kind).data(), *r[0].metrics.Get("id_residual_mean_bw"),
                  *r[0].metrics.Get("id_residual_p95_bw"), VerdictName(r[1].verdict.kind).data(),
                  *r[1].metrics.Get("id_residual_mean_bw"), *r[1].metrics.Get("id_residual_p95_bw"));
      EXPECT_EQ(r[0].verdict.kind, r[1].verdict.kind);
      const double mean4 = *r[0].metrics.Get("id_residual_mean_bw"), mean10 = *r[1].metrics.Get("id_residual_mean_bw");
      EXPECT_NEAR(mean4, mean10, std::max(0.01, 0.15 * mean10));
    }
  }
}

}  // namespace
}  // namespace gaitspace::physics
