// reference.h: options, the sampled coordinates against the motion they come from, and
// velocities and accelerations consistent with the positions.
#include "gaitspace/physics/reference.h"

#include <cmath>
#include <cstdio>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/stride_period.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "physics_fixtures.h"
#include "walks.h"

namespace gaitspace::physics {
namespace {

using ::testing::HasSubstr;

using testing::BuildOrDie;

TEST(ReferenceTest, OptionsNameTheBadField) {
  const std::pair<const char*, ReferenceOptions> bad[] = {
      {"dt_s", [] { ReferenceOptions o; o.dt_s = 0; return o; }()},
      {"cycles", [] { ReferenceOptions o; o.cycles = 0; return o; }()},
      {"smoothing_s", [] { ReferenceOptions o; o.smoothing_s = -1; return o; }()},
  };
  for (const auto& [field, o] : bad) {
    std::string e;
    EXPECT_FALSE(o.IsValid(&e)) << field;
    EXPECT_THAT(e, HasSubstr(field)) << e;
  }
}

// Central differences of neighbouring samples agree with the stored derivatives: to O(dt^2) for
// velocities (rad/s or m/s); accelerations within acc_rel of their largest magnitude.
void ExpectConsistentDerivatives(const mjModel* m, const Reference& r, double vel_tol, double acc_rel) {
  Eigen::VectorXd v(m->nv);
  double worst_v = 0, worst_a = 0;
  for (int t = 1; t + 1 < r.num_frames; ++t) {
    mj_differentiatePos(const_cast<mjModel*>(m), v.data(), 2 * r.dt_s, r.qpos.col(t - 1).data(), r.qpos.col(t + 1).data());
    worst_v = std::max(worst_v, (v - r.qvel.col(t)).cwiseAbs().maxCoeff());
    worst_a = std::max(worst_a, ((r.qvel.col(t + 1) - r.qvel.col(t - 1)) / (2 * r.dt_s) - r.qacc.col(t)).cwiseAbs().maxCoeff());
  }
  const double acc_scale = r.qacc.cwiseAbs().maxCoeff();
  std::printf("[ measured ] derivative consistency: velocity %.2g, acceleration %.2g of max %.3g\n", worst_v,
              worst_a, acc_scale);
  EXPECT_LT(worst_v, vel_tol);
  EXPECT_LT(worst_a, acc_rel * acc_scale);
}

TEST(ReferenceTest, GaitReferenceSpansItsCyclesWithConsistentDerivatives) {
  const motion::Motion walk = gaitspace::testing::Walk(motion::WalkStyle(), 4, 30);
  testing::Built b = BuildOrDie(walk);
  gait::GaitFitOptions fo;
  fo.name = "normal";
  Expected<gait::GaitModel> g = gait::FitGait(walk, fo);
  ASSERT_TRUE(g.ok()) << g.error();
  ReferenceOptions o;
  o.cycles = 3;
  o.dt_s = 0.002;
  Expected<Reference> r = ReferenceFromGait(b.humanoid, b.model.get(), g->Series(), *g->space, o);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_NEAR(r->duration_s(), 3.0 / g->frequency_hz, o.dt_s);
  EXPECT_EQ(r->speed_mps, g->speed_mps);
  EXPECT_EQ(r->qpos.rows(), b.model->nq);
  EXPECT_EQ(r->qvel.rows(), b.model->nv);
  ExpectConsistentDerivatives(b.model.get(), *r, 1e-3, 0.01);
  // The root advances one stride length per stride.
  const int per_stride = static_cast<int>(std::lround(1.0 / (g->frequency_hz * o.dt_s)));
  EXPECT_NEAR(r->qpos(0, per_stride) - r->qpos(0, 0), g->speed_mps / g->frequency_hz, 0.02);
}

TEST(ReferenceTest, GaitOnAnotherSkeletonIsAnError) {
  const motion::Motion walk = gaitspace::testing::Walk(motion::WalkStyle(), 4, 30);
  const motion::Motion tall = gaitspace::testing::Walk(motion::WalkStyle(), 4, 30, 1.95);
  testing::Built b = BuildOrDie(walk);
  Expected<gait::GaitModel> g = gait::FitGait(tall, {});
  ASSERT_TRUE(g.ok()) << g.error();
  Expected<Reference> r = ReferenceFromGait(b.humanoid, b.model.get(), g->Series(), *g->space, {});
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error(), HasSubstr("not the humanoid's")) << r.error();
}

// Without smoothing the clip reference passes through the clip's frames (in the canonical
// frame of its steady segment): every body within a micrometre at every clip frame.
TEST(ReferenceTest, UnsmoothedClipReferenceInterpolatesTheClip) {
  const motion::Motion walk = gaitspace::testing::Walk(motion::WalkStyle(), 4, 50);
  testing::Built b = BuildOrDie(walk);
  ReferenceOptions o;
  o.smoothing_s = 0;
  o.dt_s = 0.0005;
  Expected<Reference> r = ReferenceFromClip(b.humanoid, b.model.get(), walk, o);
  ASSERT_TRUE(r.ok()) << r.error();
  Expected<gait::GaitCycles> cycles = gait::FindGaitCycles(walk);
  ASSERT_TRUE(cycles.ok()) << cycles.error();
  const gait::WalkSegment* seg = &cycles->segment;
  MjDataPtr d(mj_makeData(b.model.get()));
  Eigen::Matrix3Xd p;
  double worst = 0;
  int compared = 0;
  // The walker's clip of whole strides is a seamless loop, played for the 10 strides asked.
  EXPECT_TRUE(seg->loop);
  EXPECT_NEAR(r->duration_s(), 10 * seg->period_s, 4 * o.dt_s);  // sampled clear of both ends
  // Clip frame k sits at t = k / 50 s; samples start at 0.5 ms: index 40 k - 1. The first play
  // of the loop is the clip itself.
  for (int k = 1; 40 * k - 1 < r->num_frames && k < seg->num_frames; ++k) {
    mju_copy(d->qpos, r->qpos.col(40 * k - 1).data(), b.model->nq);
    mj_kinematics(b.model.get(), d.get());
    motion::ComputeWorldPositions(walk.skeleton, walk.clip.frame(seg->first_frame + k), seg->frame.X_CW() * walk.X_WS(), &p);
    for (int j = 0; j < walk.skeleton.num_joints(); ++j) {
      const HumanoidJoint& hj = b.humanoid.joints[static_cast<size_t>(j)];
      if (hj.kind == JointKind::kNone || hj.kind == JointKind::kEndSite) continue;
      worst = std::max(worst, (Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * hj.body_id) - p.col(j)).norm());
    }
    ++compared;
  }
  EXPECT_GT(compared, 100);
  EXPECT_LT(worst, 1e-6);
  // Velocities only: a cubic spline's acceleration has kinks at the knots (its third derivative
  // jumps), so neighbouring-sample differences of qvel miss qacc there by O(jerk jump x dt).
  ExpectConsistentDerivatives(b.model.get(), *r, 2e-3, INFINITY);
  // With the default smoothing both agree.
  Expected<Reference> smooth = ReferenceFromClip(b.humanoid, b.model.get(), walk, {});
  ASSERT_TRUE(smooth.ok()) << smooth.error();
  ExpectConsistentDerivatives(b.model.get(), *smooth, 2e-3, 0.02);
  const motion::WalkStyle style;
  EXPECT_NEAR(r->speed_mps, style.speed_mps, 0.01 * style.speed_mps);
  EXPECT_NEAR(1.0 / r->frequency_hz, motion::StridePeriod(style), 0.01 * motion::StridePeriod(style));
  testing::ExpectNoWarnings(d.get());
}

}  // namespace
}  // namespace gaitspace::physics
