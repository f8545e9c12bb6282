// The forward-simulation tier: invalid inputs first, then properties of the controllers and the
// rollout on a shared real clip (DESIGN §4 tier 3). A fixture fails on any MuJoCo warning.
#include "controllers/rollout.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "controllers/balance_feedback_controller.h"
#include "controllers/forward_check.h"
#include "controllers/forward_metrics.h"
#include "controllers/pd_controller.h"
#include "controllers/root_assist_controller.h"
#include "controllers/stable_pd_controller.h"
#include "controllers/whole_body_controller.h"
#include "gaitspace/physics/check.h"
#include "mujoco_warning_test.h"
#include "test_paths.h"

namespace gaitspace::controllers {
namespace {

using ::testing::HasSubstr;

using physics::Humanoid;
using physics::MjModelPtr;
using physics::Reference;

struct Scene {
  Humanoid humanoid;
  MjModelPtr model;
  Reference reference;
};

// Humanoid, model and reference of one shared clip (a failure is a test failure).
std::unique_ptr<Scene> LoadScene(const std::string& path) {
  Expected<motion::Motion> clip = motion::ReadMotion(path);
  EXPECT_TRUE(clip.ok()) << path << ": " << clip.error();
  if (!clip) return nullptr;
  Expected<Humanoid> h = physics::BuildClipHumanoid(*clip, {});
  EXPECT_TRUE(h.ok()) << path << ": " << h.error();
  if (!h) return nullptr;
  Expected<MjModelPtr> m = physics::LoadModel(*h);
  EXPECT_TRUE(m.ok()) << m.error();
  if (!m) return nullptr;
  Expected<Reference> r = physics::ReferenceFromClip(*h, m->get(), *clip, {});
  EXPECT_TRUE(r.ok()) << r.error();
  if (!r) return nullptr;
  auto s = std::make_unique<Scene>();
  s->humanoid = std::move(h).value();
  s->model = std::move(m).value();
  s->reference = std::move(r).value();
  return s;
}

std::string ClipPath(const std::string& name) { return testing::SharedClipsDir() + "/" + name; }

class RolloutTest : public testing::MujocoWarningTest {
 protected:
  static void SetUpTestSuite() { scene_ = LoadScene(ClipPath("dataset-2_walk_normal_001.bvh")).release(); }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }
  void SetUp() override {
    MujocoWarningTest::SetUp();
    ASSERT_NE(scene_, nullptr);
  }
  // Runs and checks that the rollout itself succeeded; `frames` reference frames (0: all).
  static RolloutResult Run(Controller& c, int frames, RolloutOptions o = {}) {
    o.max_frames = frames;
    Expected<RolloutResult> r = Rollout(scene_->humanoid, scene_->model.get(), scene_->reference, c, o);
    EXPECT_TRUE(r.ok()) << r.error();
    return r ? std::move(r).value() : RolloutResult{};
  }
  static double Metric(const RolloutResult& r, const char* name) {
    return r.metrics.Get(name).value_or(std::numeric_limits<double>::quiet_NaN());
  }
  static int Frames(double seconds) { return static_cast<int>(seconds / scene_->reference.dt_s) + 1; }

  static Scene* scene_;
};
Scene* RolloutTest::scene_ = nullptr;

TEST(RolloutOptionsTest, InvalidOptionsAreRejected) {
  std::string why;
  EXPECT_TRUE(RolloutOptions{}.IsValid(&why)) << why;
  RolloutOptions o;
  o.max_frames = 1;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.fall_height_fraction = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.fall_tilt_deg = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.tracking_stride = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.contact_band_m = -1;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.trace_stride = 0;
  EXPECT_FALSE(o.IsValid(&why));
  PdGains g;
  g.omega = 0;
  EXPECT_FALSE(g.IsValid(&why));
  g = {};
  g.zeta = std::nan("");
  EXPECT_FALSE(g.IsValid(&why));
  WholeBodyOptions w;
  EXPECT_TRUE(w.IsValid(&why)) << why;
  w.residual_weight = 0;
  EXPECT_FALSE(w.IsValid(&why));
  w = {};
  w.inertia_floor = 0;
  EXPECT_FALSE(w.IsValid(&why));
  RootAssistOptions ra;
  ra.force_kp = -1;
  EXPECT_FALSE(ra.IsValid(&why));
}

TEST(ControllerRegistryTest, EveryNameFindsItsEntryAndBuildsAController) {
  const std::vector<std::string> names = ControllerNames();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), kDefaultController);
  for (const std::string& n : names) {
    const ControllerEntry* e = FindController(n);
    ASSERT_NE(e, nullptr) << n;
    EXPECT_EQ(e->name, n);
    EXPECT_EQ(std::count(names.begin(), names.end(), n), 1) << n << " registered twice";
    ForwardOptions o;
    o.controller = n;
    EXPECT_TRUE(o.IsValid(nullptr)) << n;
    EXPECT_NE(e->make(o), nullptr) << n;
  }
  EXPECT_EQ(FindController("mpc"), nullptr);
  ForwardOptions unknown;
  unknown.controller = "mpc";
  std::string why;
  EXPECT_FALSE(unknown.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("mpc")) << why;
}

TEST_F(RolloutTest, MismatchedInputsAreErrors) {
  PdController pd;
  Reference empty;
  EXPECT_FALSE(Rollout(scene_->humanoid, scene_->model.get(), empty, pd).ok());
  Reference one = scene_->reference;
  one.num_frames = 1;
  // .eval(): assigning a matrix its own block would free the block's storage mid-copy.
  one.qpos = one.qpos.leftCols(1).eval();
  one.qvel = one.qvel.leftCols(1).eval();
  one.qacc = one.qacc.leftCols(1).eval();
  EXPECT_FALSE(Rollout(scene_->humanoid, scene_->model.get(), one, pd).ok());
  Humanoid other = scene_->humanoid;
  other.nv += 1;
  EXPECT_FALSE(Rollout(other, scene_->model.get(), scene_->reference, pd).ok());
  RolloutOptions bad;
  bad.tracking_stride = 0;
  EXPECT_FALSE(Rollout(scene_->humanoid, scene_->model.get(), scene_->reference, pd, bad).ok());
  PdController bad_gains(PdGains{-1, 1, 0});
  EXPECT_FALSE(Rollout(scene_->humanoid, scene_->model.get(), scene_->reference, bad_gains).ok());
}

TEST_F(RolloutTest, SampleReferenceHitsFramesAndInterpolatesBetween) {
  const mjModel* m = scene_->model.get();
  const Reference& r = scene_->reference;
  ReferenceSample a, mid;
  SampleReference(m, r, 10 * r.dt_s, &a);
  EXPECT_EQ(a.qpos, Eigen::VectorXd(r.qpos.col(10)));
  EXPECT_EQ(a.qvel, Eigen::VectorXd(r.qvel.col(10)));
  SampleReference(m, r, 10.5 * r.dt_s, &mid);
  EXPECT_TRUE(mid.qvel.isApprox(0.5 * (r.qvel.col(10) + r.qvel.col(11)), 1e-12));
  // Root height lies between the two frames'.
  EXPECT_GE(mid.qpos[2], std::min(r.qpos(2, 10), r.qpos(2, 11)) - 1e-12);
  EXPECT_LE(mid.qpos[2], std::max(r.qpos(2, 10), r.qpos(2, 11)) + 1e-12);
  // Past the end: the last frame.
  SampleReference(m, r, 1e6, &a);
  EXPECT_EQ(a.qpos, Eigen::VectorXd(r.qpos.col(r.num_frames - 1)));
}

TEST_F(RolloutTest, EveryForwardMetricIsReportedAndFinite) {
  WholeBodyController c;
  const RolloutResult r = Run(c, Frames(0.5));
  EXPECT_TRUE(r.instabilities.empty());
  for (const physics::MetricInfo& info : physics::AllMetrics()) {
    if (info.tier != physics::Tier::kForward) continue;
    ASSERT_TRUE(r.metrics.Get(info.name).has_value()) << info.name;
  }
  EXPECT_TRUE(r.metrics.NonFinite().empty());
  EXPECT_EQ(r.steps, static_cast<int>(std::floor(0.5 / scene_->model->opt.timestep + 1e-9)));
}

TEST_F(RolloutTest, SameRolloutTwiceIsBitIdentical) {
  RolloutOptions o;
  o.trace = true;
  WholeBodyController a, b;
  const RolloutResult ra = Run(a, Frames(0.5), o), rb = Run(b, Frames(0.5), o);
  EXPECT_EQ(ra.metrics.Values(), rb.metrics.Values());
  ASSERT_EQ(ra.trace.size(), rb.trace.size());
  for (size_t i = 0; i < ra.trace.size(); ++i) {
    EXPECT_EQ(ra.trace[i].p_WRoot, rb.trace[i].p_WRoot);
    EXPECT_EQ(ra.trace[i].assist_force, rb.trace[i].assist_force);
  }
  // The controller object is reusable: Reset starts it afresh.
  const RolloutResult rc = Run(a, Frames(0.5), o);
  EXPECT_EQ(ra.metrics.Values(), rc.metrics.Values());
}

TEST_F(RolloutTest, TorqueLimitsAreNeverExceededAndSaturationIsCounted) {
  // Stiff PD asks for more than the limits; the applied torques never exceed them.
  RolloutOptions o;
  o.trace = true;
  PdController stiff(PdGains{80.0, 1.0, 0.05});
  const RolloutResult r = Run(stiff, Frames(0.5), o);
  EXPECT_TRUE(r.instabilities.empty());
  EXPECT_GT(Metric(r, "saturation_frac"), 0.0);
  EXPECT_LE(Metric(r, "torque_peak_ratio"), 1.0 + 1e-12);
  int saturated = 0;
  for (const TraceRow& row : r.trace) saturated += row.saturated;
  EXPECT_GT(saturated, 0);
  // A soft PD stays inside with fewer saturated samples.
  PdController soft(PdGains{5.0, 1.0, 0.05});
  const RolloutResult s = Run(soft, Frames(0.5));
  EXPECT_LT(Metric(s, "saturation_frac"), Metric(r, "saturation_frac"));
  EXPECT_LE(Metric(s, "torque_peak_ratio"), 1.0 + 1e-12);
}

TEST_F(RolloutTest, NanReferenceIsAnInstabilityNotACrash) {
  Reference bad = scene_->reference;
  bad.qacc(10, 200) = std::numeric_limits<double>::quiet_NaN();
  bad.qpos(2, 400) = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 3; ++k) {
    std::unique_ptr<Controller> c;
    if (k == 0) c = std::make_unique<PdController>();
    if (k == 1) c = std::make_unique<StablePdController>();
    if (k == 2) c = std::make_unique<WholeBodyController>();
    RolloutOptions o;
    o.max_frames = Frames(1.0);
    Expected<RolloutResult> r = Rollout(scene_->humanoid, scene_->model.get(), bad, *c, o);
    ASSERT_TRUE(r.ok()) << r.error();
    ASSERT_FALSE(r->instabilities.empty()) << c->name();
    EXPECT_THAT(r->instabilities[0], HasSubstr("not finite")) << r->instabilities[0];
    EXPECT_LT(r->steps, 400);
    EXPECT_TRUE(r->metrics.NonFinite().empty());
  }
  // A NaN first frame: nothing is simulated.
  bad.qvel(7, 0) = std::numeric_limits<double>::quiet_NaN();
  PdController pd;
  Expected<RolloutResult> r = Rollout(scene_->humanoid, scene_->model.get(), bad, pd);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->instabilities.empty());
  EXPECT_EQ(r->steps, 0);
}

TEST_F(RolloutTest, PdTrackingErrorShrinksAsGainsRise) {
  // Held up by the root assist, so the error is the joints' own, not a fall's.
  double last = std::numeric_limits<double>::infinity();
  for (double omega : {4.0, 8.0, 16.0, 32.0}) {
    RootAssistOptions o;
    o.joints.omega = omega;
    RootAssistController c(o);
    const RolloutResult r = Run(c, Frames(1.0));
    EXPECT_TRUE(r.instabilities.empty());
    const double e = Metric(r, "tracking_error_deg");
    EXPECT_LT(e, last) << "omega " << omega;
    last = e;
  }
}

TEST_F(RolloutTest, StablePdToleratesGainsThatBreakExplicitPd) {
  // omega h = 2.5 is beyond explicit Euler's bound; Tan et al.'s stable PD stays finite.
  const double omega = 2.5 / scene_->model->opt.timestep;
  StablePdController spd(PdGains{omega, 1.0, 0.05});
  const RolloutResult r = Run(spd, Frames(0.3));
  EXPECT_TRUE(r.instabilities.empty());
  EXPECT_TRUE(r.metrics.NonFinite().empty());
}

TEST_F(RolloutTest, BodyHeldOffTheFloorNeedsAboutOneBodyWeightOfAssist) {
  Reference lifted = scene_->reference;
  lifted.qpos.row(2).array() += 0.5;  // soles 0.5 m above the floor: no contact can help
  RolloutOptions o;
  o.max_frames = Frames(1.0);
  o.trace = true;
  for (int k = 0; k < 2; ++k) {
    std::unique_ptr<Controller> c;
    if (k == 0) c = std::make_unique<WholeBodyController>();
    if (k == 1) c = std::make_unique<RootAssistController>();
    Expected<RolloutResult> r = Rollout(scene_->humanoid, scene_->model.get(), lifted, *c, o);
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_TRUE(r->instabilities.empty());
    EXPECT_FALSE(r->fell) << c->name();
    for (const TraceRow& row : r->trace) ASSERT_EQ(row.contacts, 0) << c->name() << " t " << row.time_s;
    // Weight plus the motion's own vertical accelerations (a walk's are ~0.1 g).
    EXPECT_NEAR(Metric(*r, "assist_force_mean_bw"), 1.0, 0.1) << c->name();
  }
}

TEST_F(RolloutTest, DefaultControllerTracksARealWalkWithLessAssistThanPdRootAssist) {
  WholeBodyController c;
  const RolloutResult r = Run(c, Frames(2.5));
  EXPECT_TRUE(r.instabilities.empty());
  EXPECT_FALSE(r.fell);
  std::printf(
      "normal_001 2.5 s whole_body: assist mean %.3f p95 %.3f bw, tracking %.2f deg %.3f m, slip %.3f, "
      "torque rms %.2f N m/kg, peak ratio %.2f, saturation %.4f, CoT %.2f\n",
      Metric(r, "assist_force_mean_bw"), Metric(r, "assist_force_p95_bw"), Metric(r, "tracking_error_deg"),
      Metric(r, "tracking_error_m"), Metric(r, "foot_slip_m_per_m"), Metric(r, "torque_rms_nm_per_kg"),
      Metric(r, "torque_peak_ratio"), Metric(r, "saturation_frac"), Metric(r, "cost_of_transport"));
  RecordProperty("assist_force_mean_bw", std::to_string(Metric(r, "assist_force_mean_bw")));
  RecordProperty("tracking_error_deg", std::to_string(Metric(r, "tracking_error_deg")));
  // Contacts pay for most of the weight: far less assist than the PD root assist, which pays
  // for the drift of naive tracking (DESIGN §4: 0.6-0.9 body weights), and well under the one
  // body weight of a body held up by the assist alone.
  RootAssistController baseline;
  const RolloutResult b = Run(baseline, Frames(2.5));
  EXPECT_LT(Metric(r, "assist_force_mean_bw"), 0.5 * Metric(b, "assist_force_mean_bw"));
  // Known gap: the issue 14 targets are met for tracking (<= 3 deg, <= 3 cm) but not for the
  // assist (mean <= 0.1, p95 <= 0.3 body weights). Measured here (Release, this machine) with
  // MuJoCo's contact law and the swing clearance: 2.82 deg, 0.016 m, assist mean 0.175, p95
  // 0.331 (the first version, kHold, at e92fac7: 9.87 deg, 0.037 m, 0.270, 1.10). Over the 43
  // shared clips the medians are 2.6 deg, 0.015 m, 0.13 and 0.27 bw (docs/contact_law.md). The
  // bounds below are those measurements with margin, to catch regressions, not the targets.
  EXPECT_LT(Metric(r, "tracking_error_deg"), 4.0);
  EXPECT_LT(Metric(r, "tracking_error_m"), 0.03);
  EXPECT_LT(Metric(r, "assist_force_mean_bw"), 0.25);
  EXPECT_LT(Metric(r, "assist_force_p95_bw"), 0.5);
}

TEST_F(RolloutTest, UnassistedRunsReportSurvivalTime) {
  WholeBodyOptions o;
  o.assist = false;
  WholeBodyController c(o);
  const RolloutResult r = Run(c, Frames(2.5));
  EXPECT_TRUE(r.instabilities.empty());
  EXPECT_EQ(Metric(r, "assist_force_mean_bw"), 0.0);
  EXPECT_GT(Metric(r, "fall_time_s"), 0.0);
  EXPECT_EQ(Metric(r, "fell") == 1.0, r.fell);
  std::printf("normal_001 whole_body assist off: fell %d at %.2f s\n", r.fell ? 1 : 0, Metric(r, "fall_time_s"));
  // Measured 1.82 s with the contact law and swing clearance (kHold: 1.36 s; the 43 shared clips:
  // docs/contact_law.md): far from the DESIGN stretch goal of 10 unassisted cycles. Regression
  // guard.
  EXPECT_GT(Metric(r, "fall_time_s"), 1.5);
}

TEST(BalanceFeedbackOptionsTest, InvalidOptionsAreRejected) {
  EXPECT_TRUE(BalanceFeedbackOptions().IsValid(nullptr));
  auto bad = [](auto mutate) {
    BalanceFeedbackOptions o;
    mutate(o);
    std::string why;
    EXPECT_FALSE(o.IsValid(&why));
    EXPECT_FALSE(why.empty());
  };
  bad([](BalanceFeedbackOptions& o) { o.sagittal_position_gain = -1; });
  bad([](BalanceFeedbackOptions& o) { o.coronal_velocity_gain = NAN; });
  bad([](BalanceFeedbackOptions& o) { o.torso_kd = -1; });
  bad([](BalanceFeedbackOptions& o) { o.ramp_s = 0; });
  bad([](BalanceFeedbackOptions& o) { o.max_angle_rad = 2; });
  bad([](BalanceFeedbackOptions& o) { o.tracker.residual_weight = 0; });
}

// The balance feedback is reference modulation: where the simulation is on its reference (no
// root error) it is exactly the tracker; a root running ahead of its reference turns the
// swing thigh about the horizontal axis (fwd x up) that swings the foot forward, to catch it.
TEST_F(RolloutTest, BalanceFeedbackIsTheTrackerWithoutErrorAndStepsTowardsAnError) {
  const mjModel* m0 = scene_->model.get();
  MjModelPtr m(mj_copyModel(nullptr, m0));
  physics::MjDataPtr d(mj_makeData(m.get()));
  mju_copy(d->qpos, scene_->reference.qpos.col(0).data(), m->nq);
  mju_copy(d->qvel, scene_->reference.qvel.col(0).data(), m->nv);
  mj_forward(m.get(), d.get());
  ReferenceSample sample;
  SampleReference(m.get(), scene_->reference, 0.0, &sample);
  WholeBodyController tracker;
  BalanceFeedbackController balance;
  ASSERT_TRUE(tracker.Reset(scene_->humanoid, m.get(), d.get()).ok());
  ASSERT_TRUE(balance.Reset(scene_->humanoid, m.get(), d.get()).ok());
  ControlOutput a, b;
  a.joint_torque.setZero(m->nv);
  b.joint_torque.setZero(m->nv);
  ASSERT_TRUE(tracker.Compute(m.get(), d.get(), sample, &a).ok());
  ASSERT_TRUE(balance.Compute(m.get(), d.get(), sample, &b).ok());
  EXPECT_EQ(balance.last_turn().norm(), 0.0);
  EXPECT_TRUE((a.joint_torque.array() == b.joint_torque.array()).all());
  EXPECT_TRUE((a.root_wrench.array() == b.root_wrench.array()).all());

  // 0.15 s into one swing (feedback fully ramped in), the root 0.5 m/s faster than its
  // reference along the walking direction: the first such moment of the clip whose stance is
  // the same at the swing's start and 0.15 s later.
  auto place = [&](double t, double extra_speed) {
    SampleReference(m.get(), scene_->reference, t, &sample);
    mju_copy(d->qpos, sample.qpos.data(), m->nq);
    mju_copy(d->qvel, sample.qvel.data(), m->nv);
    const Eigen::Vector2d f = sample.qvel.head<2>().normalized();
    d->qvel[0] += extra_speed * f.x();
    d->qvel[1] += extra_speed * f.y();
    mj_forward(m.get(), d.get());
    return f;
  };
  bool found = false;
  Eigen::Vector2d fwd;
  for (double t0 = 0.1; t0 < 3.0 && !found; t0 += 0.05) {
    ASSERT_TRUE(balance.Reset(scene_->humanoid, m.get(), d.get()).ok());
    place(t0, 0.0);
    ASSERT_TRUE(balance.Compute(m.get(), d.get(), sample, &b).ok());
    const int stance = balance.stance();
    fwd = place(t0 + 0.15, 0.5);
    ASSERT_TRUE(balance.Compute(m.get(), d.get(), sample, &b).ok());
    found = balance.stance() == stance;
  }
  ASSERT_TRUE(found) << "no single-stance 0.15 s in the clip's first 3 s";
  const Eigen::Vector3d axis = Eigen::Vector3d(fwd.x(), fwd.y(), 0).cross(Eigen::Vector3d::UnitZ());
  const BalanceFeedbackOptions o;
  EXPECT_NEAR(balance.last_turn().dot(axis), o.sagittal_velocity_gain * 0.5, 0.02);
  EXPECT_NEAR(balance.last_turn().z(), 0.0, 1e-12);
}

TEST_F(RolloutTest, BalanceFeedbackUnassistedReportsSurvival) {
  BalanceFeedbackOptions o;
  o.tracker.assist = false;
  BalanceFeedbackController c(o);
  const RolloutResult r = Run(c, Frames(2.5));
  EXPECT_TRUE(r.instabilities.empty());
  EXPECT_EQ(Metric(r, "assist_force_mean_bw"), 0.0);
  std::printf("normal_001 balance_feedback assist off: fell %d at %.2f s\n", r.fell ? 1 : 0, Metric(r, "fall_time_s"));
  // Measured 2.11 s around the contact law (whole_body alone 1.82 s; around kHold 1.43 s against
  // 1.36): foot placement alone does not keep it up (docs/controllers.md). Regression guard.
  EXPECT_GT(Metric(r, "fall_time_s"), 1.5);
}

// The forward tier joins a check's measurements: its metrics and tier name are added, and the
// one verdict then judges them; a check that kept no reference is an error, not a silent skip.
TEST_F(RolloutTest, ForwardTierJoinsACheck) {
  Expected<motion::Motion> clip = motion::ReadMotion(ClipPath("dataset-2_walk_normal_001.bvh"));
  ASSERT_TRUE(clip.ok()) << clip.error();
  physics::CheckOptions co;
  co.reference.cycles = 2;
  Expected<physics::CheckResult> plain = physics::CheckClip(scene_->humanoid, scene_->model.get(), *clip, co);
  ASSERT_TRUE(plain.ok()) << plain.error();
  EXPECT_FALSE(AddForwardTier(scene_->humanoid, scene_->model.get(), {}, &*plain).ok());
  co.keep_reference = true;
  Expected<physics::CheckResult> r = physics::CheckClip(scene_->humanoid, scene_->model.get(), *clip, co);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_TRUE(r->verdict.plausible());
  std::vector<TraceRow> trace;
  ASSERT_TRUE(AddForwardTier(scene_->humanoid, scene_->model.get(), {}, &*r, &trace).ok());
  physics::JudgeCheck(co.thresholds, &*r);
  EXPECT_EQ(r->tiers_run.back(), physics::TierName(physics::Tier::kForward));
  EXPECT_TRUE(r->metrics.Get("assist_force_mean_bw").has_value());
  EXPECT_EQ(static_cast<double>(trace.size()), std::round(r->reference_duration_s / scene_->model->opt.timestep));
  EXPECT_TRUE(r->verdict.plausible()) << "a real walk within the default forward bounds";
  // The tier counts: a stricter assist bound rejects the same walk for its assist.
  physics::ThresholdTable strict = co.thresholds;
  ASSERT_NE(strict.Find("assist_force_mean_bw"), nullptr);
  strict.Find("assist_force_mean_bw")->max = 0.01;
  physics::JudgeCheck(strict, &*r);
  EXPECT_EQ(r->verdict.kind, physics::VerdictKind::kImplausible);
  ASSERT_EQ(r->verdict.reasons.size(), 1u);
  EXPECT_EQ(r->verdict.reasons[0].rfind("assist_force_mean_bw", 0), 0u) << r->verdict.reasons[0];
}

// The measurement table of the report (slow: run with --gtest_also_run_disabled_tests).
TEST(ForwardTable, DISABLED_AllClipsAllControllers) {
  const char* kinds[] = {"whole_body",  "whole_body_off",     "whole_body_hold", "pd",
                         "stable_pd",   "root_assist",        "root_torque_assist",
                         "balance_feedback_off"};
  std::printf(
      "clip,controller,fell,fall_time_s,assist_mean_bw,assist_p95_bw,assist_torque_rms,tracking_deg,"
      "tracking_m,slip,torque_rms,peak_ratio,saturation,cot,instabilities\n");
  for (const std::string& path : testing::SharedClipPaths()) {
    std::unique_ptr<Scene> s = LoadScene(path);
    if (!s) continue;
    for (const char* k : kinds) {
      ForwardOptions o;
      const std::string kind = k;
      o.controller = kind == "whole_body_off" || kind == "whole_body_hold" ? std::string("whole_body")
                     : kind == "balance_feedback_off"                      ? std::string("balance_feedback")
                                                                           : std::string(kind);
      o.assist = kind != "whole_body_off" && kind != "balance_feedback_off";
      if (kind == "whole_body_hold") o.whole_body = WholeBodyOptions::Hold();  // the first version
      Expected<ForwardResult> r = RunForward(s->humanoid, s->model.get(), s->reference, o);
      if (!r) {
        std::printf("%s,%s,error %s\n", path.c_str(), k, r.error().c_str());
        continue;
      }
      auto g = [&](const char* n) { return r->metrics.Get(n).value_or(-1); };
      std::printf("%s,%s,%g,%.2f,%.3f,%.3f,%.3f,%.2f,%.3f,%.3f,%.3f,%.3f,%.4f,%.3f,%zu\n",
                  path.substr(path.rfind('/') + 1).c_str(), k, g("fell"), g("fall_time_s"), g("assist_force_mean_bw"),
                  g("assist_force_p95_bw"), g("assist_torque_rms_nm_per_kg"), g("tracking_error_deg"),
                  g("tracking_error_m"), g("foot_slip_m_per_m"), g("torque_rms_nm_per_kg"), g("torque_peak_ratio"),
                  g("saturation_frac"), g("cost_of_transport"), r->instabilities.size());
      std::fflush(stdout);
    }
  }
}

// The two contact laws side by side (slow: --gtest_also_run_disabled_tests; docs/contact_law.md).
// Environment: GS_DIAG_CLIPS clips under the shared data folder, comma-separated, or "all";
// GS_DIAG_SECONDS the duration (2.5); GS_DIAG_ONLY_LAW only the MuJoCo law, assist on ("off": off);
// GS_DIAG_RHO (law_residual_weight), GS_DIAG_WT (torque_weight), GS_DIAG_OMEGA, GS_DIAG_FLOOR
// (inertia_floor), GS_DIAG_PASSES (law_passes); model edits GS_DIAG_LIMIT_SCALE and
// GS_DIAG_TOE_SCALE (torque limits x), GS_DIAG_SOLIMP, GS_DIAG_TIMECONST, GS_DIAG_IMPRATIO;
// GS_DIAG_CLEARANCE (swing_clearance_m), GS_DIAG_SWING_W
// (swing_weight), GS_DIAG_CONTROL_STRIDE (control_stride); GS_DIAG_SOLES the reference's sole heights in stance, GS_DIAG_TRACE a
// trace every 20 ms.
TEST(ContactLawTable, DISABLED_AllClipsBothLaws) {
  const char* env_clips = std::getenv("GS_DIAG_CLIPS");
  const char* env_s = std::getenv("GS_DIAG_SECONDS");
  const double seconds = env_s != nullptr ? std::atof(env_s) : 2.5;
  std::vector<std::string> clips;
  std::string list = env_clips != nullptr ? env_clips : "bandai-namco-walk/dataset-2_walk_normal_001.bvh";
  if (list == "all") {
    list.clear();
    for (const char* dir : {"bandai-namco-walk", "bandai-namco-walk-dataset-1", "cmu-142"})
      for (const std::string& f : testing::BvhFilesIn(testing::SharedDataDir() + "/" + dir))
        clips.push_back(f);
  }
  for (size_t p = 0; p <= list.size();) {
    const size_t q = std::min(list.find(',', p), list.size());
    if (q > p) clips.push_back(testing::SharedDataDir() + "/" + list.substr(p, q - p));
    p = q + 1;
  }
  for (const std::string& path : clips) {
    std::unique_ptr<Scene> s = LoadScene(path);
    if (!s) continue;
    if (const char* lim = std::getenv("GS_DIAG_TOE_SCALE"))
      for (auto& dof : s->humanoid.dofs)
        if (dof.joint_class == physics::JointClass::kToe) dof.torque_limit_nm *= std::atof(lim);
    if (const char* lim = std::getenv("GS_DIAG_LIMIT_SCALE"))
      for (auto& dof : s->humanoid.dofs) dof.torque_limit_nm *= std::atof(lim);
    const bool only_law = std::getenv("GS_DIAG_ONLY_LAW") != nullptr;
    const bool law_assist = !only_law || std::string(std::getenv("GS_DIAG_ONLY_LAW")) != "off";
    if (const char* v = std::getenv("GS_DIAG_SOLIMP")) {
      for (int g = 0; g < s->model->ngeom; ++g) {
        s->model->geom_solimp[mjNIMP * g] = std::atof(v);
        s->model->geom_solimp[mjNIMP * g + 1] = std::atof(v);
      }
    }
    if (const char* v = std::getenv("GS_DIAG_IMPRATIO")) s->model->opt.impratio = std::atof(v);
    if (const char* v = std::getenv("GS_DIAG_TIMECONST"))
      for (int g = 0; g < s->model->ngeom; ++g) s->model->geom_solref[mjNREF * g] = std::atof(v);
    if (std::getenv("GS_DIAG_SOLES")) {
      physics::MjDataPtr dr(mj_makeData(s->model.get()));
      for (int side = 0; side < 2; ++side) {
        std::vector<double> lows, spreads;
        for (int f = 0; f < s->reference.num_frames; f += 10) {
          mju_copy(dr->qpos, s->reference.qpos.col(f).data(), s->model->nq);
          mj_kinematics(s->model.get(), dr.get());
          std::vector<double> z;
          for (const physics::SolePoint& sp : s->humanoid.soles[static_cast<size_t>(side)])
            z.push_back(physics::SolePointInWorld(dr.get(), sp).z() - s->humanoid.floor_height_m);
          std::sort(z.begin(), z.end());
          if (z.front() < 0.01) {
            lows.push_back(z.front());
            // spread of the lowest 3 points (a flat foot has 3+ points at one height)
            spreads.push_back(z[std::min<size_t>(2, z.size() - 1)] - z.front());
          }
        }
        std::sort(lows.begin(), lows.end());
        std::sort(spreads.begin(), spreads.end());
        if (!lows.empty())
          std::printf("  side %d: %zu sole points, stance frames %zu, lowest point median %.1f mm (p5 %.1f), "
                      "3rd-lowest minus lowest median %.1f mm\n", side, s->humanoid.soles[static_cast<size_t>(side)].size(),
                      lows.size(), 1e3 * lows[lows.size() / 2], 1e3 * lows[lows.size() / 20],
                      1e3 * spreads[spreads.size() / 2]);
      }
    }
    for (ContactLaw law : {ContactLaw::kHold, ContactLaw::kMuJoCo}) {
      for (bool assist : {true, false}) {
        if (only_law && (law == ContactLaw::kHold || assist != law_assist)) continue;
        WholeBodyOptions o = law == ContactLaw::kMuJoCo ? WholeBodyOptions{} : WholeBodyOptions::Hold();
        o.assist = assist;
        if (const char* v = std::getenv("GS_DIAG_RHO")) o.law_residual_weight = std::atof(v);
        if (const char* v = std::getenv("GS_DIAG_WT")) o.torque_weight = std::atof(v);
        if (const char* v = std::getenv("GS_DIAG_OMEGA")) o.gains.omega = std::atof(v);
        if (const char* v = std::getenv("GS_DIAG_STANCE")) o.stance_leg_weight = std::atof(v);
        if (const char* v = std::getenv("GS_DIAG_FLOOR")) o.inertia_floor = std::atof(v);
        if (const char* v = std::getenv("GS_DIAG_PASSES")) o.law_passes = std::atoi(v);
        if (const char* v = std::getenv("GS_DIAG_CLEARANCE")) o.swing_clearance_m = std::atof(v);
        if (const char* v = std::getenv("GS_DIAG_SWING_W")) o.swing_weight = std::atof(v);
        if (const char* v = std::getenv("GS_DIAG_CONTROL_STRIDE")) o.control_stride = std::atoi(v);
        WholeBodyController c(o);
        RolloutOptions ro;
        ro.max_frames = static_cast<int>(seconds / s->reference.dt_s) + 1;
        const bool trace = std::getenv("GS_DIAG_TRACE") != nullptr;
        ro.trace = trace;
        ro.trace_stride = 20;
        const auto t0 = std::chrono::steady_clock::now();
        Expected<RolloutResult> r = Rollout(s->humanoid, s->model.get(), s->reference, c, ro);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ASSERT_TRUE(r.ok()) << r.error();
        auto g = [&](const char* n) { return r->metrics.Get(n).value_or(-1); };
        std::printf("%s %s %s: fell %d at %.2f s, assist %.3f p95 %.3f bw, tracking %.2f deg %.3f m, gap %.3g, "
                    "sat %.4f, %.1f s wall%s\n",
                    path.substr(path.rfind('/') + 1).c_str(), law == ContactLaw::kHold ? "hold" : "mujoco",
                    assist ? "on" : "off", r->fell ? 1 : 0, r->simulated_s, g("assist_force_mean_bw"),
                    g("assist_force_p95_bw"), g("tracking_error_deg"), g("tracking_error_m"), r->plan_gap_rms,
                    g("saturation_frac"), wall, r->instabilities.empty() ? "" : (" " + r->instabilities[0]).c_str());
        {
          physics::MjDataPtr dr(mj_makeData(s->model.get()));
          for (const TraceRow& row : r->trace) {
            mju_copy(dr->qpos, s->reference.qpos.col(static_cast<int>(row.time_s / s->reference.dt_s + 0.5)).data(), s->model->nq);
            mj_kinematics(s->model.get(), dr.get());
            double lo[2];
            for (int side = 0; side < 2; ++side) {
              lo[side] = 1e9;
              for (const physics::SolePoint& sp : s->humanoid.soles[static_cast<size_t>(side)])
                lo[side] = std::min(lo[side], physics::SolePointInWorld(dr.get(), sp).z() - s->humanoid.floor_height_m);
            }
            std::printf("  soles t %.3f con %d sim %.1f %.1f ref %.1f %.1f mm\n", row.time_s, row.contacts,
                        1e3 * row.lowest_sole_m[0], 1e3 * row.lowest_sole_m[1], 1e3 * lo[0], 1e3 * lo[1]);
          }
        }
        for (const TraceRow& row : r->trace)
          std::printf("  t %.3f con %d fn %.0f assist %.0f %.0f %.0f root %.3f %.3f %.3f ref %.3f %.3f %.3f maxtau %.0f\n",
                      row.time_s, row.contacts, row.contact_normal_force_n, row.assist_force.x(), row.assist_force.y(),
                      row.assist_force.z(), row.p_WRoot.x(), row.p_WRoot.y(), row.p_WRoot.z(),
                      s->reference.qpos(0, static_cast<int>(row.time_s / s->reference.dt_s + 0.5)),
                      s->reference.qpos(1, static_cast<int>(row.time_s / s->reference.dt_s + 0.5)),
                      s->reference.qpos(2, static_cast<int>(row.time_s / s->reference.dt_s + 0.5)), row.max_abs_torque_nm);
        std::fflush(stdout);
      }
    }
  }
}

}  // namespace
}  // namespace gaitspace::controllers
