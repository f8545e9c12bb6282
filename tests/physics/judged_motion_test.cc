// judged_motion.h: what `blend --bvh` writes is the motion the verdict judged. Without a
// clean-up it is the sampled blend itself; with one, the cleaned motion, which `check` of the
// file as a clip judges as `check` of the gait judged it.
#include "gaitspace/physics/judged_motion.h"

#include <cstdio>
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

TEST(JudgedMotion, WithoutACleanUpItIsTheSampledBlend) {
  const TwoStyles two = FitTwoStyles();
  ASSERT_TRUE(two.body.model);
  const gait::GaitSet& set = two.set;
  const Humanoid* h = &two.body.humanoid;
  const MjModelPtr* m = &two.body.model;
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

// Each input written cleaned and checked as a clip gets the verdict `check` gave the gait; the
// raw blend written as a clip does not (it skids). Measured (4 strides): happy 0.044 bw as a
// gait, 0.043 as the cleaned clip, 0.218 as the raw clip; active 0.046 / 0.050 / 0.119.
TEST(JudgedMotion, TheCleanedClipIsJudgedAsTheGaitWas) {
  const TwoStyles two = FitTwoStyles();
  ASSERT_TRUE(two.body.model);
  const gait::GaitSet& set = two.set;
  const Humanoid* h = &two.body.humanoid;
  const MjModelPtr* m = &two.body.model;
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
    auto check_clip = [](const motion::Motion& clip) {
      Expected<Humanoid> hc = BuildClipHumanoid(clip, {});
      EXPECT_TRUE(hc.ok()) << hc.error();
      Expected<MjModelPtr> mc = LoadModel(*hc);
      EXPECT_TRUE(mc.ok()) << mc.error();
      Expected<CheckResult> r = CheckClip(*hc, mc->get(), clip, {});
      EXPECT_TRUE(r.ok()) << r.error();
      return std::move(r).value();
    };
    const CheckResult as_clip = check_clip(cleaned->motion), raw_clip = check_clip(raw->motion);
    std::printf("[ measured ] %s: gait %s %.3f bw, cleaned clip %s %.3f bw, raw clip %s %.3f bw\n",
                set.gaits[i].name.c_str(), VerdictName(as_gait->verdict.kind).data(),
                *as_gait->metrics.Get("id_residual_mean_bw"), VerdictName(as_clip.verdict.kind).data(),
                *as_clip.metrics.Get("id_residual_mean_bw"), VerdictName(raw_clip.verdict.kind).data(),
                *raw_clip.metrics.Get("id_residual_mean_bw"));
    EXPECT_TRUE(as_gait->verdict.plausible());
    EXPECT_EQ(as_clip.verdict.kind, as_gait->verdict.kind);
    EXPECT_FALSE(raw_clip.verdict.plausible());
  }
}

}  // namespace
}  // namespace gaitspace::physics
