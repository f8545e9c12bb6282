// contact_cleanup.h: invalid options and inputs first; then properties on the shared clips: a
// real clip's reference is changed only a little and stays plausible, a fitted gait model's
// sliding feet skate less and need less unexplained root force after the clean-up, plants the
// legs cannot reach (the root's travel scaled) are a reported failure, only the legs move, the
// cleaned qvel matches the cleaned qpos, and the result is deterministic. A fixture fails on any MuJoCo warning.
#include "gaitspace/physics/contact_cleanup.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/physics/check.h"
#include "gaitspace/physics/inverse_dynamics.h"
#include "gaitspace/physics/kinematic_metrics.h"
#include "mujoco_warning_test.h"
#include "physics_fixtures.h"
#include "test_paths.h"

namespace gaitspace::physics {
namespace {

using ::testing::HasSubstr;

// Fails the test on any MuJoCo warning.
class ContactCleanupTest : public gaitspace::testing::MujocoWarningTest {};

std::string ClipPath(const std::string& stem) {
  for (const std::string& p : gaitspace::testing::SharedClipPaths()) {
    if (p.find(stem) != std::string::npos) return p;
  }
  ADD_FAILURE() << stem << " missing from " << gaitspace::testing::SharedClipsDir();
  return "";
}

struct ClipCase {
  motion::Motion clip;
  Humanoid humanoid;
  MjModelPtr model;
  Reference reference;
};

// A shared clip's humanoid and the reference of its first `cycles` strides.
const ClipCase& Clip(const std::string& stem, int cycles = 3) {
  static std::vector<std::pair<std::string, std::unique_ptr<ClipCase>>> cache;
  for (const auto& [k, v] : cache) {
    if (k == stem) return *v;
  }
  auto c = std::make_unique<ClipCase>();
  Expected<motion::Motion> m = motion::ReadMotion(ClipPath(stem));
  EXPECT_TRUE(m.ok()) << m.error();
  c->clip = std::move(m).value();
  Expected<Humanoid> h = BuildClipHumanoid(c->clip, {});
  EXPECT_TRUE(h.ok()) << h.error();
  c->humanoid = std::move(h).value();
  Expected<MjModelPtr> model = LoadModel(c->humanoid);
  EXPECT_TRUE(model.ok()) << model.error();
  c->model = std::move(model).value();
  ReferenceOptions ro;
  ro.cycles = cycles;
  Expected<Reference> r = ReferenceFromClip(c->humanoid, c->model.get(), c->clip, ro);
  EXPECT_TRUE(r.ok()) << r.error();
  c->reference = std::move(r).value();
  cache.emplace_back(stem, std::move(c));
  return *cache.back().second;
}

struct Judged {
  double skate = 0, residual_mean = 0, residual_p95 = 0;
};

Judged Judge(const Humanoid& h, const mjModel* m, const Reference& r) {
  MjDataPtr d(mj_makeData(m));
  const MetricSet k = KinematicMetrics(h, m, d.get(), r);
  Expected<InverseDynamicsResult> id = InverseDynamics(h, m, r);
  EXPECT_TRUE(id.ok()) << id.error();
  if (!id.ok()) return {};
  return {*k.Get("skate_m_per_m"), *id->metrics.Get("id_residual_mean_bw"), *id->metrics.Get("id_residual_p95_bw")};
}

Reference CleanOrDie(const Humanoid& h, const mjModel* m, const Reference& r, ContactCleanupSummary* s,
                     const ContactCleanupOptions& o = {}) {
  Expected<Reference> out = CleanFootContacts(h, m, r, o, s);
  EXPECT_TRUE(out.ok()) << out.error();
  return out.ok() ? std::move(out).value() : r;
}

// Every qpos outside the two legs (root, trunk, arms, head) is bit-identical, as are the
// velocities and accelerations of every dof outside the legs, except the root's height where
// the clean-up lowered the root (root_drop_m > 0): that moved by at most root_drop_m.
void ExpectOnlyLegsMoved(const Humanoid& h, const Reference& a, const Reference& b, double root_drop_m) {
  std::vector<bool> leg_dof(static_cast<size_t>(h.nv), false), leg_qpos(static_cast<size_t>(h.nq), false);
  for (size_t j = 0; j < h.joints.size(); ++j) {
    const HumanoidJoint& hj = h.joints[j];
    const bool leg = h.topology.segment[j] == SegmentClass::kThigh || h.topology.segment[j] == SegmentClass::kShank ||
                     h.topology.segment[j] == SegmentClass::kFoot;
    if (hj.kind == JointKind::kFree && root_drop_m > 0) {
      leg_qpos[static_cast<size_t>(hj.qpos_address + 2)] = true;
      leg_dof[static_cast<size_t>(hj.dof_address + 2)] = true;
      EXPECT_LE((a.qpos.row(hj.qpos_address + 2) - b.qpos.row(hj.qpos_address + 2)).cwiseAbs().maxCoeff(),
                root_drop_m + 1e-12);
    }
    if (!leg || hj.num_dofs == 0) continue;
    for (int k = 0; k < hj.num_dofs; ++k) leg_dof[static_cast<size_t>(hj.dof_address + k)] = true;
    const int nq = hj.kind == JointKind::kBall ? 4 : hj.num_dofs;
    for (int k = 0; k < nq; ++k) leg_qpos[static_cast<size_t>(hj.qpos_address + k)] = true;
  }
  int moved_outside = 0;
  for (int i = 0; i < h.nq; ++i) {
    if (!leg_qpos[static_cast<size_t>(i)] && !(a.qpos.row(i).array() == b.qpos.row(i).array()).all()) ++moved_outside;
  }
  for (int i = 0; i < h.nv; ++i) {
    if (leg_dof[static_cast<size_t>(i)]) continue;
    if (!(a.qvel.row(i).array() == b.qvel.row(i).array()).all()) ++moved_outside;
    if (!(a.qacc.row(i).array() == b.qacc.row(i).array()).all()) ++moved_outside;
  }
  EXPECT_EQ(moved_outside, 0);
}

// The cleaned qvel against an independent difference of the cleaned qpos over two steps:
// max |qvel - d(q_{t-1}, q_{t+1}) / 2dt| relative to max |qvel|.
double VelocityInconsistency(const mjModel* m, const Reference& r) {
  Eigen::VectorXd v(m->nv);
  double worst = 0, scale = 1e-9;
  for (int t = 1; t + 1 < r.num_frames; ++t) {
    mj_differentiatePos(m, v.data(), 2 * r.dt_s, r.qpos.col(t - 1).data(), r.qpos.col(t + 1).data());
    worst = std::max(worst, (v - r.qvel.col(t)).tail(m->nv - 6).cwiseAbs().maxCoeff());
    scale = std::max(scale, r.qvel.col(t).tail(m->nv - 6).cwiseAbs().maxCoeff());
  }
  return worst / scale;
}

TEST(ContactCleanupOptions, RejectsEveryInvalidField) {
  EXPECT_TRUE(ContactCleanupOptions().IsValid(nullptr));
  std::string why;
  auto bad = [&](auto mutate, const char* field) {
    ContactCleanupOptions o;
    mutate(o);
    why.clear();
    EXPECT_FALSE(o.IsValid(&why)) << field;
    EXPECT_THAT(why, HasSubstr(field)) << why;
  };
  bad([](ContactCleanupOptions& o) { o.contact_height_m = 0; }, "contact_height_m");
  bad([](ContactCleanupOptions& o) { o.contact_height_m = NAN; }, "contact_height_m");
  bad([](ContactCleanupOptions& o) { o.contact_speed_mps = -1; }, "contact_speed_mps");
  bad([](ContactCleanupOptions& o) { o.contact_speed_mps = 50; }, "contact_speed_mps");
  bad([](ContactCleanupOptions& o) { o.min_stance_s = -0.1; }, "min_stance_s");
  bad([](ContactCleanupOptions& o) { o.min_gap_s = NAN; }, "min_gap_s");
  bad([](ContactCleanupOptions& o) { o.blend_s = 2; }, "blend_s");
  bad([](ContactCleanupOptions& o) { o.ik_iterations = 0; }, "ik_iterations");
  bad([](ContactCleanupOptions& o) { o.ik_damping = 0; }, "ik_damping");
  bad([](ContactCleanupOptions& o) { o.ik_position_tolerance_m = 0; }, "ik_position_tolerance_m");
  bad([](ContactCleanupOptions& o) { o.ik_orientation_tolerance_deg = 90; }, "ik_orientation_tolerance_deg");
  bad([](ContactCleanupOptions& o) { o.max_unheld_m = -0.01; }, "max_unheld_m");
  bad([](ContactCleanupOptions& o) { o.max_root_drop_m = 0.3; }, "max_root_drop_m");
}

TEST_F(ContactCleanupTest, RejectsInvalidOptionsAndInputsFirst) {
  const ClipCase& c = Clip("walk_normal_001");
  const mjModel* m = c.model.get();
  ContactCleanupOptions bad;
  bad.blend_s = -1;
  EXPECT_FALSE(CleanFootContacts(c.humanoid, m, c.reference, bad, nullptr).ok());
  Reference short_ref = c.reference;
  short_ref.num_frames = 3;
  short_ref.qpos.conservativeResize(Eigen::NoChange, 3);
  short_ref.qvel.conservativeResize(Eigen::NoChange, 3);
  short_ref.qacc.conservativeResize(Eigen::NoChange, 3);
  EXPECT_FALSE(CleanFootContacts(c.humanoid, m, short_ref, {}, nullptr).ok());
  Reference wrong = c.reference;
  wrong.qvel.conservativeResize(m->nv - 1, Eigen::NoChange);
  EXPECT_FALSE(CleanFootContacts(c.humanoid, m, wrong, {}, nullptr).ok());
  Reference nan = c.reference;
  nan.qpos(8, nan.num_frames / 2) = NAN;
  Expected<Reference> r = CleanFootContacts(c.humanoid, m, nan, {}, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error(), HasSubstr("finite")) << r.error();
  Humanoid other = c.humanoid;
  other.nq += 1;
  EXPECT_FALSE(CleanFootContacts(other, m, c.reference, {}, nullptr).ok());
}

// A real walk's feet already stand still: the clean-up moves them little, only the legs
// move, velocities stay consistent, and the reference stays plausible.
TEST_F(ContactCleanupTest, RealClipChangesLittleAndStaysPlausible) {
  for (const char* stem : {"walk_normal_001", "walk_elderly_001", "walk_active_001"}) {
    const ClipCase& c = Clip(stem);
    const mjModel* m = c.model.get();
    ContactCleanupSummary s;
    const Reference out = CleanOrDie(c.humanoid, m, c.reference, &s);
    const Judged before = Judge(c.humanoid, m, c.reference), after = Judge(c.humanoid, m, out);
    std::printf("[ clip     ] %s: %s\n  skate %.3f -> %.3f m/m, residual mean %.4f -> %.4f, p95 %.4f -> %.4f bw\n",
                stem, s.BriefReport().c_str(), before.skate, after.skate, before.residual_mean, after.residual_mean,
                before.residual_p95, after.residual_p95);
    EXPECT_GE(s.stance_phases[0], 2) << stem;
    EXPECT_GE(s.stance_phases[1], 2) << stem;
    EXPECT_TRUE(s.ik_converged) << stem << ": " << s.BriefReport();
    // Measured on the 28 clips (10 strides): corrections <= 3.7 cm, residual mean change -0.013
    // to +0.020 bw (median +0.002), p95 -0.036 to +0.020: a real walk's feet already stand still.
    EXPECT_LT(s.max_correction_m, 0.05) << stem;
    EXPECT_LT(after.skate, before.skate + 0.02) << stem;
    EXPECT_LT(after.residual_mean, before.residual_mean + 0.03) << stem;
    EXPECT_LT(after.residual_p95, before.residual_p95 + 0.03) << stem;
    EXPECT_LT(after.residual_mean, 0.1) << stem;  // the calibrated threshold
    EXPECT_LT(after.residual_p95, 0.3) << stem;
    ExpectOnlyLegsMoved(c.humanoid, c.reference, out, s.max_root_drop_m);
    EXPECT_LT(VelocityInconsistency(m, out), 1e-3) << stem;
  }
}

// The root's travel scaled: the stance feet slide forward, and holding them with the root
// where it is needs longer legs. Within max_unheld_m (1.1x) the reach limit gives up a little
// of the hold, smoothly and reported, and the result is judged, not garbage (the old per-frame
// IK jumped: residual 0.02 -> 1.83 bw); beyond it (1.3x) the clean-up is a reported failure.
Reference ScaledTravel(const Reference& r, double scale) {
  Reference slid = r;
  const double x0 = slid.qpos(0, 0), y0 = slid.qpos(1, 0);
  slid.qpos.row(0) = ((slid.qpos.row(0).array() - x0) * scale + x0).matrix();
  slid.qpos.row(1) = ((slid.qpos.row(1).array() - y0) * scale + y0).matrix();
  slid.qvel.topRows(2) *= scale;
  slid.qacc.topRows(2) *= scale;
  slid.speed_mps *= scale;
  return slid;
}

TEST_F(ContactCleanupTest, PlantsOfAScaledTravelAreHeldWithinReachElseAReportedFailure) {
  const ClipCase& c = Clip("walk_normal_002");
  const mjModel* m = c.model.get();
  const Reference slid = ScaledTravel(c.reference, 1.1);
  ContactCleanupSummary s;
  const Reference out = CleanOrDie(c.humanoid, m, slid, &s);
  const Judged before = Judge(c.humanoid, m, slid), after = Judge(c.humanoid, m, out);
  std::printf("[ travel   ] x1.1: %s\n  skate %.3f -> %.3f m/m, residual mean %.4f -> %.4f, p95 %.4f -> %.4f bw\n",
              s.BriefReport().c_str(), before.skate, after.skate, before.residual_mean, after.residual_mean,
              before.residual_p95, after.residual_p95);
  EXPECT_GT(s.reach_limited_frames, 0);
  EXPECT_LE(s.max_reach_shortfall_m, ContactCleanupOptions().max_unheld_m);
  EXPECT_LT(after.skate, before.skate);
  EXPECT_LT(after.residual_mean, before.residual_mean + 0.05);
  ExpectOnlyLegsMoved(c.humanoid, slid, out, s.max_root_drop_m);
  EXPECT_LT(VelocityInconsistency(m, out), 1e-3);

  ContactCleanupSummary s_far;
  Expected<Reference> far = CleanFootContacts(c.humanoid, m, ScaledTravel(c.reference, 1.3), {}, &s_far);
  std::printf("[ travel   ] x1.3: %s\n", s_far.BriefReport().c_str());
  ASSERT_FALSE(far.ok());
  EXPECT_THAT(far.error(), HasSubstr("reach")) << far.error();
  EXPECT_GT(s_far.max_reach_shortfall_m, ContactCleanupOptions().max_unheld_m);
}

// Where a plant is beyond the leg's reach, lowering the root (by a smooth envelope, within
// max_root_drop_m) brings it back: the same edit that fails with the root held is cleaned, the
// root's height is the only non-leg coordinate that moved, and its velocity stays consistent.
TEST_F(ContactCleanupTest, LoweringTheRootReachesPlantsTheHeldRootCannot) {
  const ClipCase& c = Clip("walk_normal_002");
  const mjModel* m = c.model.get();
  const Reference slid = ScaledTravel(c.reference, 1.2);
  ContactCleanupOptions held;
  held.max_root_drop_m = 0;
  ContactCleanupSummary s_held, s;
  EXPECT_FALSE(CleanFootContacts(c.humanoid, m, slid, held, &s_held).ok());
  std::printf("[ drop     ] held: %s\n", s_held.BriefReport().c_str());
  EXPECT_EQ(s_held.max_root_drop_m, 0.0);
  const Reference out = CleanOrDie(c.humanoid, m, slid, &s);
  std::printf("[ drop     ] lowered: %s\n", s.BriefReport().c_str());
  EXPECT_GT(s.max_root_drop_m, 0.005);
  EXPECT_LE(s.max_root_drop_m, ContactCleanupOptions().max_root_drop_m);
  EXPECT_LT(s.max_reach_shortfall_m, s_held.max_reach_shortfall_m);
  ExpectOnlyLegsMoved(c.humanoid, slid, out, s.max_root_drop_m);
  EXPECT_LT(VelocityInconsistency(m, out), 1e-3);
}

// A fitted gait model (normal's four takes, the paper's form) slides its stance feet
// (docs/fidelity.md); the clean-up fixes them. Deterministic: two runs are bit-identical.
TEST_F(ContactCleanupTest, FittedGaitSkatesLessAndNeedsLessResidualDeterministically) {
  std::vector<motion::Motion> takes;
  for (const char* stem : {"walk_normal_001", "walk_normal_002", "walk_normal_003", "walk_normal_004"}) {
    Expected<motion::Motion> mo = motion::ReadMotion(ClipPath(stem));
    ASSERT_TRUE(mo.ok()) << mo.error();
    takes.push_back(std::move(mo).value());
  }
  std::vector<const motion::Motion*> ptrs;
  for (const motion::Motion& t : takes) ptrs.push_back(&t);
  gait::GaitFitOptions fo;
  fo.name = "normal";
  Expected<gait::GaitModel> model = gait::FitGait(ptrs, fo);
  ASSERT_TRUE(model.ok()) << model.error();
  const testing::BuiltGait b = testing::BuildGaitOrDie(std::move(model).value());
  ASSERT_TRUE(b.body.model);
  const Humanoid* h = &b.body.humanoid;
  const MjModelPtr* m = &b.body.model;
  ReferenceOptions ro;
  ro.cycles = 3;
  Expected<Reference> r = ReferenceFromGait(*h, m->get(), b.series, *b.set.space, ro);
  ASSERT_TRUE(r.ok()) << r.error();
  ContactCleanupSummary s;
  const Reference out = CleanOrDie(*h, m->get(), *r, &s);
  const Judged before = Judge(*h, m->get(), *r), after = Judge(*h, m->get(), out);
  std::printf("[ gait     ] normal: %s\n  skate %.3f -> %.3f m/m, residual mean %.4f -> %.4f, p95 %.4f -> %.4f bw\n",
              s.BriefReport().c_str(), before.skate, after.skate, before.residual_mean, after.residual_mean,
              before.residual_p95, after.residual_p95);
  EXPECT_GE(s.stance_phases[0] + s.stance_phases[1], 4);
  // Measured (3 strides): skate 0.463 -> 0.375 m/m, residual mean 0.281 -> 0.170 bw, p95 0.52
  // both (before sliding contacts could carry load, issue 13: 0.835 -> 0.346; about a third of
  // the frames still have no static sole point, see the report).
  EXPECT_LT(after.skate, 0.9 * before.skate);
  EXPECT_LT(after.residual_mean, 0.65 * before.residual_mean);
  ExpectOnlyLegsMoved(*h, *r, out, s.max_root_drop_m);
  EXPECT_LT(VelocityInconsistency(m->get(), out), 1e-3);
  ContactCleanupSummary s2;
  const Reference again = CleanOrDie(*h, m->get(), *r, &s2);
  EXPECT_TRUE((again.qpos.array() == out.qpos.array()).all());
  EXPECT_TRUE((again.qvel.array() == out.qvel.array()).all());
  EXPECT_TRUE((again.qacc.array() == out.qacc.array()).all());
  EXPECT_EQ(s2.BriefReport(), s.BriefReport());
}

}  // namespace
}  // namespace gaitspace::physics

namespace gaitspace::physics {
namespace {

// The clean-up never hurts: the 14 dataset-1 takes fitted as one set (`fit` defaults), each
// input gait at weight 1 judged cleaned and raw (`check --feet raw`). Every input is plausible
// cleaned (issue 13), wherever raw is plausible cleaned is too, and the cleaned residual is at
// most 0.01 bw higher. Measured: 14 of 14 plausible cleaned against 12 raw (raw happy 0.10 bw:
// its planted feet slip beyond the allowance, inverse_dynamics.h; raw tired's stance feet slide
// under load). Sad's model failed the kinematic skate bound (0.47 m/m, a swing foot skimming
// the floor) until slip was judged by its load (loaded slide 0.017 m/m). Before the knee was
// held to its flexion axis in the IK, musical and proud were implausible cleaned only (1.56 /
// 0.34 bw against 0.05 / 0.003 raw): their ball-joint knees snapped between IK basins.
TEST(ContactCleanupSets, CleaningTheDatasetOneInputsNeverHurts) {
  const std::vector<std::string> paths =
      gaitspace::testing::BvhFilesIn(gaitspace::testing::SharedDataDir() + "/bandai-namco-walk-dataset-1");
  ASSERT_EQ(paths.size(), 14u);
  std::vector<std::string> names;
  for (const std::string& p : paths) {
    const size_t from = p.rfind("walk_") + 5;
    names.push_back(p.substr(from, p.rfind('_') - from));  // "musical" of ..._walk_musical_002.bvh
  }
  const gait::GaitSet set = testing::FitEachClipOrDie(paths, names);
  ASSERT_EQ(set.gaits.size(), paths.size());
  const testing::Built b = testing::BuildSetBodyOrDie(set);
  ASSERT_TRUE(b.model);
  const Humanoid* h = &b.humanoid;
  const MjModelPtr* m = &b.model;
  int plausible_cleaned = 0, plausible_raw = 0;
  for (size_t i = 0; i < set.gaits.size(); ++i) {
    std::vector<double> w(set.gaits.size(), 0.0);
    w[i] = 1.0;
    Expected<gait::PostureSeries> s = gait::BlendGaits(set, w);
    ASSERT_TRUE(s.ok()) << s.error();
    CheckOptions cleaned, raw;
    raw.contact_cleanup.reset();
    Expected<CheckResult> c = CheckGait(*h, m->get(), *s, *set.space, cleaned);
    Expected<CheckResult> r = CheckGait(*h, m->get(), *s, *set.space, raw);
    ASSERT_TRUE(c.ok() && r.ok());
    SCOPED_TRACE(set.gaits[i].name);
    plausible_cleaned += c->verdict.plausible();
    plausible_raw += r->verdict.plausible();
    if (r->verdict.plausible()) {
      EXPECT_TRUE(c->verdict.plausible()) << (c->verdict.reasons.empty() ? "" : c->verdict.reasons.front());
    }
    EXPECT_LE(*c->metrics.Get("id_residual_mean_bw"), *r->metrics.Get("id_residual_mean_bw") + 0.01);
    EXPECT_TRUE(c->verdict.plausible()) << (c->verdict.reasons.empty() ? "" : c->verdict.reasons.front());
    std::printf("[ measured ] dataset-1 %-14s cleaned %s %.3f bw, raw %s %.3f bw %s\n", set.gaits[i].name.c_str(),
                VerdictName(c->verdict.kind).data(), *c->metrics.Get("id_residual_mean_bw"),
                VerdictName(r->verdict.kind).data(), *r->metrics.Get("id_residual_mean_bw"),
                r->verdict.reasons.empty() ? "" : r->verdict.reasons.front().c_str());
  }
  EXPECT_GE(plausible_cleaned, plausible_raw);
}

}  // namespace
}  // namespace gaitspace::physics
