// forward_check.h: which thresholds a forward tier is judged by, and the forward bounds'
// calibration kept as a test (docs/calibration.md): with the default tracker every real walk
// of every shared source passes them, and the edits that are no walk (root raised, legs
// swinging in phase, legs frozen under a gliding body) fail them on their own, on one take of
// each source. The other edits are the inverse-dynamics tier's (physics/check_test.cc).
#include "controllers/forward_check.h"
#include "controllers/subject.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "edits.h"
#include "gaitspace/gait/gait_cycles.h"
#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/physics/check.h"
#include "mujoco_warning_test.h"
#include "rerig.h"
#include "test_paths.h"
#include "walks.h"

namespace gaitspace::controllers {
namespace {

bool HasForwardRow(const physics::ThresholdTable& t) {
  for (const physics::Threshold& row : t.rows) {
    if (physics::FindMetric(row.metric)->tier == physics::Tier::kForward) return true;
  }
  return false;
}

TEST(ForwardCheckTest, DefaultBoundsJudgeTheCalibratedTrackerOnly) {
  const physics::ThresholdTable all = physics::DefaultThresholds();
  ASSERT_TRUE(HasForwardRow(all));
  EXPECT_EQ(DefaultThresholdsFor(std::nullopt).rows.size(), all.rows.size());
  const ForwardOptions calibrated;
  EXPECT_TRUE(IsCalibratedForward(calibrated));
  EXPECT_EQ(DefaultThresholdsFor(calibrated).rows.size(), all.rows.size());
  ForwardOptions tuned = calibrated;
  tuned.whole_body.root_xy_omega = 10;  // gains are the user's: still judged
  EXPECT_TRUE(IsCalibratedForward(tuned));

  ForwardOptions pd, unassisted, hold;
  pd.controller = "pd";
  unassisted.assist = false;
  hold.whole_body = WholeBodyOptions::Hold();
  for (const ForwardOptions& o : {pd, unassisted, hold}) {
    EXPECT_FALSE(IsCalibratedForward(o));
    const physics::ThresholdTable t = DefaultThresholdsFor(o);
    EXPECT_FALSE(HasForwardRow(t));
    EXPECT_NE(t.Find("id_residual_mean_bw"), nullptr);  // the other tiers' bounds stay
  }
}

// One real walk (or edit) judged the way `check` judges it by default.
struct Judged {
  physics::CheckResult result;
  bool ok = false;
};

Judged CheckWithForward(const motion::Motion& clip, const std::string& what) {
  Judged j;
  Expected<Subject> subject = Subject::FromClip(clip, JudgeOptions{}, what);
  EXPECT_TRUE(subject.ok()) << subject.error();
  if (!subject) return j;
  Expected<physics::CheckResult> r = subject->Check({});
  EXPECT_TRUE(r.ok()) << what << ": " << r.error();
  if (!r) return j;
  j.result = std::move(r).value();
  j.ok = true;
  return j;
}

std::string Reasons(const physics::Verdict& v) {
  std::string s;
  for (const std::string& r : v.reasons) s += r + "; ";
  return s;
}

// The reasons that name a forward metric.
std::vector<std::string> ForwardReasons(const physics::Verdict& v) {
  std::vector<std::string> out;
  for (const std::string& r : v.reasons) {
    const std::string metric = r.substr(0, r.find(' '));
    const physics::MetricInfo* info = physics::FindMetric(metric);
    if (info != nullptr && info->tier == physics::Tier::kForward) out.push_back(r);
  }
  return out;
}

class ForwardCalibration : public testing::MujocoWarningTest {
 protected:
  // Every clip of `dir` (count of them) plausible with the forward tier judged.
  static void EveryClipPasses(const std::string& dir, size_t count) {
    const std::vector<std::string> clips = testing::BvhFilesIn(dir);
    ASSERT_EQ(clips.size(), count) << dir;
    for (const std::string& path : clips) {
      Expected<motion::Motion> clip = motion::ReadMotion(path);
      ASSERT_TRUE(clip.ok()) << clip.error();
      ExpectWalkPasses(*clip, path);
    }
  }
  static void ExpectWalkPasses(const motion::Motion& clip, const std::string& what) {
    const Judged j = CheckWithForward(clip, what);
    if (!j.ok) return;
    EXPECT_TRUE(j.result.verdict.plausible()) << what << ": " << Reasons(j.result.verdict);
    EXPECT_EQ(j.result.tiers_run.size(), 3u) << what;
    EXPECT_LE(*j.result.metrics.Get("assist_force_mean_bw"), 0.3) << what;
    EXPECT_EQ(*j.result.metrics.Get("fell"), 0.0) << what;
  }
  // Raised 15 cm, legs in phase, legs frozen: each fails on a forward bound by itself.
  static void ExpectNoWalksFail(const motion::Motion& clip, const std::string& what) {
    const std::vector<std::pair<std::string, motion::Motion>> edits = {
        {"raised 15 cm", testing::RootRaised(clip, 0.15)},
        {"legs in phase", testing::LegShifted(clip, HalfStrideFrames(clip))},
        {"legs frozen", testing::LegsFrozen(clip)},
    };
    for (const auto& [name, edit] : edits) {
      const Judged j = CheckWithForward(edit, what + ", " + name);
      if (!j.ok) continue;
      EXPECT_FALSE(ForwardReasons(j.result.verdict).empty())
          << what << ", " << name << ": " << Reasons(j.result.verdict) << " assist "
          << j.result.metrics.Get("assist_force_mean_bw").value_or(-1);
    }
  }
  // Half a stride in frames, from the gait cycles the check finds (as make_edits).
  static int HalfStrideFrames(const motion::Motion& clip) {
    Expected<gait::GaitCycles> c = gait::FindGaitCycles(clip);
    EXPECT_TRUE(c.ok()) << c.error();
    return c ? static_cast<int>(std::lround(0.5 * c->segment.period_s / clip.clip.frame_time)) : 1;
  }
};

TEST_F(ForwardCalibration, EveryDatasetTwoWalkPasses) {
  EveryClipPasses(testing::SharedDataDir() + "/bandai-namco-walk", 28);
}

TEST_F(ForwardCalibration, EveryDatasetOneWalkPasses) {
  EveryClipPasses(testing::SharedDataDir() + "/bandai-namco-walk-dataset-1", 14);
}

TEST_F(ForwardCalibration, TheCmuTakeAndTheWalkerReRiggedPass) {
  EveryClipPasses(testing::SharedDataDir() + "/cmu-142", 1);
  const motion::Motion walk120 = testing::Walk(motion::WalkStyle(), 5, 120);
  const motion::Motion walk100 = testing::Walk(motion::WalkStyle(), 5, 100);
  ExpectWalkPasses(testing::CmuLikeRig(walk120), "walker, CMU-like rig");
  ExpectWalkPasses(testing::NineteenJointRig(walk100), "walker, 19-joint rig");
}

TEST_F(ForwardCalibration, EditsThatAreNoWalkFailTheForwardTierAlone) {
  for (const std::string& path : {testing::SharedDataDir() + "/bandai-namco-walk/dataset-2_walk_normal_001.bvh",
                                  testing::BvhFilesIn(testing::SharedDataDir() + "/bandai-namco-walk-dataset-1").at(0),
                                  testing::BvhFilesIn(testing::SharedDataDir() + "/cmu-142").at(0)}) {
    Expected<motion::Motion> clip = motion::ReadMotion(path);
    ASSERT_TRUE(clip.ok()) << clip.error();
    ExpectNoWalksFail(*clip, path);
  }
  ExpectNoWalksFail(testing::NineteenJointRig(testing::Walk(motion::WalkStyle(), 5, 100)), "walker, 19-joint rig");
}

}  // namespace
}  // namespace gaitspace::controllers
