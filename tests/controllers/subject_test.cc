// subject.h: the one pipeline. A subject's verdict is the one its steps give when run by hand
// (measure, forward tier, judge once); options bind at creation; bad input is an error naming
// the subject; a clip's gait is found once and serves the humanoid and every reference.
#include "controllers/subject.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_fit.h"
#include "mujoco_warning_test.h"
#include "walks.h"

namespace gaitspace::controllers {
namespace {

using ::testing::HasSubstr;

gait::GaitSet WalkerSet() {
  gait::GaitSet set;
  for (const char* style : {"normal", "tired"}) {
    gait::GaitFitOptions o;
    o.name = style;
    o.space = set.space;
    Expected<gait::GaitModel> g = gait::FitGait(gaitspace::testing::Walk(*motion::WalkStyleByName(style), 4, 30), o);
    EXPECT_TRUE(g.ok()) << g.error();
    if (g) {
      EXPECT_TRUE(set.Add(std::move(g).value()).ok());
    }
  }
  return set;
}

JudgeOptions Fast(bool forward) {
  JudgeOptions o;
  o.check.reference.cycles = 2;
  if (!forward) o.forward.reset();
  return o;
}

class SubjectTest : public gaitspace::testing::MujocoWarningTest {};

TEST_F(SubjectTest, ASetsVerdictIsItsStepsRunByHand) {
  const gait::GaitSet set = WalkerSet();
  Expected<Subject> s = Subject::FromSet(set, Fast(true), "walker.json");
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s->GaitNames(), (std::vector<std::string>{"normal", "tired"}));
  EXPECT_EQ(s->clip(), nullptr);
  EXPECT_EQ(s->cycles(), nullptr);
  const std::vector<double> w = {0.5, 1.0};
  Expected<physics::CheckResult> r = s->Check(w);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->tiers_run.back(), physics::TierName(physics::Tier::kForward));

  // The same steps by hand: measure, forward tier, judge once.
  physics::CheckOptions o = Fast(true).check;
  o.keep_reference = true;
  Expected<gait::PostureSeries> blend = gait::BlendGaits(set, w);
  ASSERT_TRUE(blend.ok()) << blend.error();
  Expected<physics::CheckResult> by_hand =
      physics::MeasureGait(s->humanoid(), s->model(), *blend, *set.space, o);
  ASSERT_TRUE(by_hand.ok()) << by_hand.error();
  ASSERT_TRUE(AddForwardTier(s->humanoid(), s->model(), ForwardOptions{}, &*by_hand).ok());
  physics::JudgeCheck(o.thresholds, &*by_hand);
  EXPECT_EQ(r->verdict.kind, by_hand->verdict.kind);
  EXPECT_EQ(r->verdict.reasons, by_hand->verdict.reasons);
  EXPECT_EQ(r->metrics.Values(), by_hand->metrics.Values());

  // Without a forward tier: the two other tiers only, and CheckGait's verdict.
  Expected<Subject> plain = Subject::FromSet(set, Fast(false), "walker.json");
  ASSERT_TRUE(plain.ok()) << plain.error();
  Expected<physics::CheckResult> p = plain->Check(w);
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_EQ(p->tiers_run, (std::vector<std::string>{std::string(physics::TierName(physics::Tier::kKinematic)),
                                                    std::string(physics::TierName(physics::Tier::kInverseDynamics))}));
  EXPECT_FALSE(p->reference.has_value()) << "no forward tier: no reference kept";
  Expected<physics::CheckResult> c = physics::CheckGait(plain->humanoid(), plain->model(), *blend, *set.space, Fast(false).check);
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_EQ(p->verdict.kind, c->verdict.kind);
  EXPECT_EQ(p->metrics.Values(), c->metrics.Values());
}

TEST_F(SubjectTest, AClipIsAnalysedOnceAndTakesNoWeights) {
  const motion::Motion walk = gaitspace::testing::Walk(*motion::WalkStyleByName("normal"), 6, 60);
  Expected<Subject> s = Subject::FromClip(walk, Fast(false), "walk.bvh");
  ASSERT_TRUE(s.ok()) << s.error();
  ASSERT_NE(s->cycles(), nullptr);
  EXPECT_EQ(s->set(), nullptr);
  EXPECT_TRUE(s->GaitNames().empty());
  Expected<std::vector<double>> none = s->ParseWeights("");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
  Expected<std::vector<double>> some = s->ParseWeights("normal=1");
  ASSERT_FALSE(some.ok());
  EXPECT_THAT(some.error(), HasSubstr("walk.bvh: --weights applies to a gait set"));
  EXPECT_FALSE(s->Check({1.0}).ok());
  Expected<physics::CheckResult> r = s->Check({});
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r->verdict.plausible()) << (r->verdict.reasons.empty() ? "" : r->verdict.reasons[0]);
  EXPECT_EQ(r->gait_rule, s->cycles()->rule);
  // The shown reference is of the same gait (same speed), as long as asked.
  Expected<ShownReference> shown = s->Reference({}, 1.5);
  ASSERT_TRUE(shown.ok()) << shown.error();
  EXPECT_GE(shown->reference.duration_s(), 1.5);
  EXPECT_DOUBLE_EQ(shown->reference.speed_mps, s->cycles()->segment.speed_mps);
}

TEST_F(SubjectTest, BadInputIsAnErrorNamingTheSubject) {
  JudgeOptions bad = Fast(false);
  bad.check.reference.cycles = 0;
  Expected<Subject> invalid = Subject::FromSet(WalkerSet(), bad, "walker.json");
  ASSERT_FALSE(invalid.ok());
  EXPECT_THAT(invalid.error(), HasSubstr("--cycles"));
  JudgeOptions unknown = Fast(true);
  unknown.forward->controller = "mpc";
  EXPECT_FALSE(Subject::FromSet(WalkerSet(), unknown, "walker.json").ok());
  Expected<Subject> empty = Subject::FromSet(gait::GaitSet{}, Fast(false), "empty.json");
  ASSERT_FALSE(empty.ok());
  EXPECT_THAT(empty.error(), HasSubstr("empty.json: the gait set is empty"));
  Expected<Subject> missing = Subject::Load("/nonexistent/walk.bvh", Fast(false));
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.error(), HasSubstr("/nonexistent/walk.bvh"));

  Expected<Subject> s = Subject::FromSet(WalkerSet(), Fast(false), "walker.json");
  ASSERT_TRUE(s.ok()) << s.error();
  Expected<std::vector<double>> w = s->ParseWeights("sleepy=1");
  ASSERT_FALSE(w.ok());
  EXPECT_THAT(w.error(), HasSubstr("walker.json: unknown gait 'sleepy' (the set has: normal, tired)"));
  Expected<physics::CheckResult> wrong_count = s->Check({1.0});
  ASSERT_FALSE(wrong_count.ok());
  EXPECT_THAT(wrong_count.error(), HasSubstr("blend: "));
}

TEST_F(SubjectTest, RawFeetAreJudgedRawAndSampledRaw) {
  JudgeOptions raw = Fast(false);
  raw.check.contact_cleanup.reset();
  Expected<Subject> s = Subject::FromSet(WalkerSet(), raw, "walker.json");
  ASSERT_TRUE(s.ok()) << s.error();
  Expected<physics::CheckResult> r = s->Check({0, 2});
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_FALSE(r->cleanup.has_value());
  EXPECT_FALSE(r->metrics.Get("cleanup_foot_shift_m").has_value());
  Expected<physics::JudgedMotion> m = s->SampleJudged({0, 2}, {});
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_FALSE(m->cleaned);
  Expected<Subject> clean = Subject::FromSet(WalkerSet(), Fast(false), "walker.json");
  ASSERT_TRUE(clean.ok()) << clean.error();
  Expected<physics::JudgedMotion> c = clean->SampleJudged({0, 2}, {});
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_TRUE(c->cleaned) << c->why;
}

}  // namespace
}  // namespace gaitspace::controllers
