// Known-answer tests of the whole-body tracker's contact law (issue 14): a plan made with
// MuJoCo's own soft-contact law is what MuJoCo then simulates; without a floor, tracking is
// exact; a trajectory MuJoCo itself produced is tracked back without assist. On a shared clip.
#include "controllers/whole_body_controller.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "controllers/rollout.h"
#include "gaitspace/physics/check.h"
#include "mujoco_warning_test.h"
#include "test_paths.h"

namespace gaitspace::controllers {
namespace {

using ::testing::HasSubstr;

class WholeBodyLawTest : public testing::MujocoWarningTest {
 protected:
  static void SetUpTestSuite() {
    const std::string path = testing::SharedClipsDir() + "/dataset-2_walk_normal_001.bvh";
    Expected<motion::Motion> clip = motion::ReadMotion(path);
    ASSERT_TRUE(clip.ok()) << clip.error();
    Expected<physics::Humanoid> h = physics::BuildClipHumanoid(*clip, {});
    ASSERT_TRUE(h.ok()) << h.error();
    Expected<physics::MjModelPtr> m = physics::LoadModel(*h);
    ASSERT_TRUE(m.ok()) << m.error();
    Expected<physics::Reference> r = physics::ReferenceFromClip(*h, m->get(), *clip, {});
    ASSERT_TRUE(r.ok()) << r.error();
    humanoid_ = new physics::Humanoid(std::move(h).value());
    model_ = std::move(m).value().release();
    reference_ = new physics::Reference(std::move(r).value());
  }
  static void TearDownTestSuite() {
    delete humanoid_;
    delete reference_;
    mj_deleteModel(model_);
  }
  void SetUp() override {
    MujocoWarningTest::SetUp();
    ASSERT_NE(reference_, nullptr);
  }
  static int Frames(double seconds) { return static_cast<int>(seconds / reference_->dt_s) + 1; }
  static RolloutResult Run(Controller& c, const mjModel* m, const physics::Reference& ref, int frames) {
    RolloutOptions o;
    o.max_frames = frames;
    Expected<RolloutResult> r = Rollout(*humanoid_, m, ref, c, o);
    EXPECT_TRUE(r.ok()) << r.error();
    return r ? std::move(r).value() : RolloutResult{};
  }
  static double Metric(const RolloutResult& r, const char* name) {
    return r.metrics.Get(name).value_or(std::numeric_limits<double>::quiet_NaN());
  }
  static WholeBodyOptions Law(bool assist) {
    WholeBodyOptions o;
    o.assist = assist;
    return o;
  }

  static physics::Humanoid* humanoid_;
  static mjModel* model_;
  static physics::Reference* reference_;
};
physics::Humanoid* WholeBodyLawTest::humanoid_ = nullptr;
mjModel* WholeBodyLawTest::model_ = nullptr;
physics::Reference* WholeBodyLawTest::reference_ = nullptr;

TEST_F(WholeBodyLawTest, OptionsOfTheLawAreValidated) {
  // Each edit alone makes the options invalid, with an error that names the field.
  auto rejects = [](const char* field, auto edit) {
    WholeBodyOptions o;
    edit(o);
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << field;
    EXPECT_THAT(why, HasSubstr(field)) << why;
  };
  rejects("law_weight", [](WholeBodyOptions& o) { o.law_weight = 0; });
  rejects("root_weight", [](WholeBodyOptions& o) { o.root_weight = -1; });
  rejects("law_passes", [](WholeBodyOptions& o) { o.law_passes = 0; });
  for (double w : {0.0, 1.5}) rejects("stance_leg_weight", [w](WholeBodyOptions& o) { o.stance_leg_weight = w; });
  for (double c : {-0.01, 0.2, std::numeric_limits<double>::quiet_NaN()})
    rejects("swing_clearance_m", [c](WholeBodyOptions& o) { o.swing_clearance_m = c; });
  rejects("swing_weight", [](WholeBodyOptions& o) { o.swing_weight = 0; });
  std::string why;
  EXPECT_TRUE(WholeBodyOptions().IsValid(&why)) << why;
  EXPECT_TRUE(WholeBodyOptions::Hold().IsValid(&why)) << why;
}

// The plan's accelerations are MuJoCo's: its contact forces obey MuJoCo's law per pyramid edge
// and its torques stay within the limits the rollout clamps to. The first law (contacts held
// still) is measured alongside: MuJoCo then simulates something else.
TEST_F(WholeBodyLawTest, PlannedAccelerationsAreSimulated) {
  for (bool assist : {true, false}) {
    WholeBodyController law(Law(assist));
    const RolloutResult r = Run(law, model_, *reference_, Frames(0.5));
    EXPECT_TRUE(r.instabilities.empty());
    std::printf("assist %d, 0.5 s: plan gap %.3g\n", assist ? 1 : 0, r.plan_gap_rms);
    EXPECT_LT(r.plan_gap_rms, 1.0) << "assist " << assist;  // rad/s^2, m/s^2; measured 0.01-0.07 (2.5 s)
    EXPECT_EQ(Metric(r, "saturation_frac"), 0.0) << "assist " << assist;
  }
  WholeBodyController first(WholeBodyOptions::Hold());
  const RolloutResult f = Run(first, model_, *reference_, Frames(0.5));
  std::printf("first law, 0.5 s: plan gap %.3g\n", f.plan_gap_rms);
  EXPECT_GT(f.plan_gap_rms, 5.0);  // measured 22 (1 s)
}

// The reference's swing toe clears the floor by millimetres (and passes below it); the simulated
// swing foot then catches the floor, its leg (at the stance weight while it touches) goes limp
// and the step is lost. Lifting a swinging foot's lowest sole point to 1 cm keeps every step.
TEST_F(WholeBodyLawTest, SwingClearanceKeepsEveryStep) {
  WholeBodyController lifted(Law(true));
  const RolloutResult c = Run(lifted, model_, *reference_, Frames(2.5));
  WholeBodyOptions o = Law(true);
  o.swing_clearance_m = 0;
  WholeBodyController plain(o);
  const RolloutResult p = Run(plain, model_, *reference_, Frames(2.5));
  std::printf("2.5 s: clearance 0 -> 1 cm: tracking %.2f -> %.2f deg, %.3f -> %.3f m, assist %.3f -> %.3f bw, "
              "gap %.3g\n",
              Metric(p, "tracking_error_deg"), Metric(c, "tracking_error_deg"), Metric(p, "tracking_error_m"),
              Metric(c, "tracking_error_m"), Metric(p, "assist_force_mean_bw"), Metric(c, "assist_force_mean_bw"),
              c.plan_gap_rms);
  // Measured 10.6 -> 2.75 deg, 0.152 -> 0.020 m, 0.31 -> 0.11 bw.
  EXPECT_FALSE(c.fell);
  EXPECT_LT(Metric(c, "tracking_error_deg"), 0.5 * Metric(p, "tracking_error_deg"));
  EXPECT_LT(Metric(c, "tracking_error_m"), 0.03);
  EXPECT_LT(Metric(c, "assist_force_mean_bw"), Metric(p, "assist_force_mean_bw"));
  EXPECT_LT(c.plan_gap_rms, 1.0);
}

// Without a floor nothing but the residual holds the body: with the residual nearly free
// (rho 1e-4; at the default rho 3 the plan lets the body sink, since the residual then costs
// more than the tracking error it removes) tracking is exact and the assist is the body's
// weight plus the motion's vertical accelerations.
TEST_F(WholeBodyLawTest, WithoutTheFloorTrackingIsExact) {
  physics::MjModelPtr m(mj_copyModel(nullptr, model_));
  m->opt.disableflags |= mjDSBL_CONTACT;
  WholeBodyOptions o = Law(true);
  o.law_residual_weight = 1e-4;
  o.swing_clearance_m = 0;  // no floor to clear
  WholeBodyController law(o);
  const RolloutResult r = Run(law, m.get(), *reference_, Frames(1.0));
  std::printf("no floor, 1 s: tracking %.4f deg %.4f m, assist %.3f bw\n", Metric(r, "tracking_error_deg"),
              Metric(r, "tracking_error_m"), Metric(r, "assist_force_mean_bw"));
  EXPECT_FALSE(r.fell);
  EXPECT_LT(Metric(r, "tracking_error_deg"), 0.1);
  EXPECT_LT(Metric(r, "tracking_error_m"), 0.001);
  EXPECT_NEAR(Metric(r, "assist_force_mean_bw"), 1.0, 0.1);
}

// A trajectory the simulator produced unassisted is dynamically consistent with the floor and
// the torque limits: tracked from the same start, it needs (almost) no assist.
TEST_F(WholeBodyLawTest, TheSimulatorsOwnTrajectoryIsTrackedWithoutAssist) {
  // Record an unassisted run of the tracker (it stands for 1.5 s on this clip).
  physics::MjModelPtr m(mj_copyModel(nullptr, model_));
  physics::MjDataPtr d(mj_makeData(m.get()));
  const int steps = Frames(0.8) - 1;
  mju_copy(d->qpos, reference_->qpos.col(0).data(), m->nq);
  mju_copy(d->qvel, reference_->qvel.col(0).data(), m->nv);
  mj_forward(m.get(), d.get());
  WholeBodyController unassisted(Law(false));
  ASSERT_TRUE(unassisted.Reset(*humanoid_, m.get(), d.get()).ok());
  physics::Reference own;
  own.dt_s = m->opt.timestep;
  own.num_frames = steps + 1;
  own.qpos.resize(m->nq, own.num_frames);
  own.qvel.resize(m->nv, own.num_frames);
  own.qacc.resize(m->nv, own.num_frames);
  own.speed_mps = reference_->speed_mps;
  ReferenceSample sample;
  ControlOutput out;
  for (int s = 0; s <= steps; ++s) {
    mj_step1(m.get(), d.get());
    own.qpos.col(s) = Eigen::Map<const Eigen::VectorXd>(d->qpos, m->nq);
    own.qvel.col(s) = Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv);
    SampleReference(m.get(), *reference_, s * m->opt.timestep, &sample);
    out.joint_torque.setZero(m->nv);
    ASSERT_TRUE(unassisted.Compute(m.get(), d.get(), sample, &out).ok());
    for (int i = 6; i < m->nv; ++i) {
      const double limit = humanoid_->dofs[static_cast<size_t>(i)].torque_limit_nm;
      d->qfrc_applied[i] = std::clamp(out.joint_torque[i], -limit, limit);
    }
    mj_step2(m.get(), d.get());
    own.qacc.col(s) = Eigen::Map<const Eigen::VectorXd>(d->qacc, m->nv);
  }
  WholeBodyController tracker(Law(true));
  const RolloutResult r = Run(tracker, model_, own, own.num_frames);
  std::printf("own trajectory, 0.8 s: tracking %.3f deg %.4f m, assist mean %.4f p95 %.4f bw, plan gap %.3g\n",
              Metric(r, "tracking_error_deg"), Metric(r, "tracking_error_m"), Metric(r, "assist_force_mean_bw"),
              Metric(r, "assist_force_p95_bw"), r.plan_gap_rms);
  EXPECT_FALSE(r.fell);
  EXPECT_LT(Metric(r, "tracking_error_deg"), 0.5);
  EXPECT_LT(Metric(r, "tracking_error_m"), 0.005);
  EXPECT_LT(Metric(r, "assist_force_mean_bw"), 0.02);
  // The first law on the same trajectory, for contrast.
  WholeBodyController hold(WholeBodyOptions::Hold());
  const RolloutResult h = Run(hold, model_, own, own.num_frames);
  std::printf("own trajectory, first law: tracking %.3f deg %.4f m, assist mean %.4f bw\n",
              Metric(h, "tracking_error_deg"), Metric(h, "tracking_error_m"), Metric(h, "assist_force_mean_bw"));
}

}  // namespace
}  // namespace gaitspace::controllers
