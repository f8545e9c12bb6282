// FindHeelStrikes (phase_alignment.h): invalid gaits first, then the walker, whose heel strikes
// are known (right stance from t = kT, left from (k + 1/2) T), as an exact Fourier series and
// as fitted gait models on several rigs.
#include "gaitspace/gait/phase_alignment.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/procedural_walker.h"
#include "rerig.h"
#include "test_paths.h"
#include "walks.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

using testing::PhaseDistance;
using testing::Walk;

// The walker's exact gait as a PostureSeries: one stride sampled at N frames, each posture
// coordinate expanded in its discrete Fourier series (H harmonics). Phase p is walker time
// p T: phase 0 is a right heel strike, 0.5 a left one.
struct TrueGait {
  PostureSpace space;
  PostureSeries series;
};

TrueGait MakeTrueGait(const motion::WalkStyle& style) {
  constexpr int kN = 240, kH = 60;
  const double period = motion::StridePeriod(style);
  const motion::Motion walk = Walk(style, 1, kN / period);
  EXPECT_EQ(walk.clip.num_frames, kN + 1);
  const int root = motion::MeasureBody({walk.skeleton, walk.clip}, walk.X_WS()).body_root;
  CanonicalFrame frame;
  frame.yaw = -kPi / 2;  // the walker walks along world -Y
  Expected<PostureSpace> space = PostureSpace::Create(walk, root, frame, 0, kN);
  EXPECT_TRUE(space.ok()) << space.error();
  const Eigen::MatrixXd P = space->FromFrames(walk, 0, kN, frame, style.speed_mps);  // (N x m)
  PostureSeries s;
  s.constant = P.colwise().mean().transpose();
  s.sine = Eigen::MatrixXd::Zero(P.cols(), kH);
  s.cosine = Eigen::MatrixXd::Zero(P.cols(), kH);
  for (int h = 1; h <= kH; ++h) {
    for (int i = 0; i < kN; ++i) {
      const double a = 2 * kPi * h * i / kN;
      s.sine.col(h - 1) += (2.0 / kN) * std::sin(a) * P.row(i).transpose();
      s.cosine.col(h - 1) += (2.0 / kN) * std::cos(a) * P.row(i).transpose();
    }
  }
  s.frequency_hz = 1.0 / period;
  s.speed_mps = style.speed_mps;
  return {std::move(space).value(), s};
}

TEST(PhaseAlignmentTest, RejectsAGaitThatDoesNotWalkForward) {
  const TrueGait gait = MakeTrueGait(motion::WalkStyle());
  for (double v : {0.0, -1.0, std::nan("")}) {
    PostureSeries s = gait.series;
    s.speed_mps = v;
    Expected<HeelStrikes> h = FindHeelStrikes(s, gait.space);
    ASSERT_FALSE(h.ok()) << v;
    EXPECT_THAT(h.error(), HasSubstr("forward walking speed")) << h.error();
  }
  // A frozen posture carried forward: the ankles never slow down, so no heel strike.
  PostureSeries frozen = gait.series;
  frozen.sine.setZero();
  frozen.cosine.setZero();
  Expected<HeelStrikes> h = FindHeelStrikes(frozen, gait.space);
  ASSERT_FALSE(h.ok());
  EXPECT_THAT(h.error(), HasSubstr("no heel strike")) << h.error();
  // An invalid frequency fails in sampling.
  PostureSeries still = gait.series;
  still.frequency_hz = 0;
  EXPECT_FALSE(FindHeelStrikes(still, gait.space).ok());
}

TEST(PhaseAlignmentTest, RejectsASkeletonWithoutTwoFeet) {
  using motion::Channel;
  std::vector<motion::Joint> joints;
  joints.push_back({"root",
                    -1,
                    {0, 0, 0},
                    {Channel::kXposition, Channel::kYposition, Channel::kZposition, Channel::kZrotation,
                     Channel::kXrotation, Channel::kYrotation}});
  joints.push_back({"root_End", 0, {0, 0, -0.9}, {}, 0, true});
  motion::Motion m;
  m.skeleton = *motion::Skeleton::Create(std::move(joints));
  m.clip.frame_time = 0.1;
  m.clip.num_frames = 2;
  m.clip.num_channels = 6;
  m.clip.values = {0, 0, 1, 0, 0, 0, 0.1, 0, 1, 0, 0, 0};
  Expected<PostureSpace> space = PostureSpace::Create(m, 0, CanonicalFrame{}, 0, 2);
  ASSERT_TRUE(space.ok()) << space.error();
  PostureSeries s;
  s.constant = Eigen::VectorXd::Zero(6);
  s.constant[0] = 1.0;
  s.sine = Eigen::MatrixXd::Zero(6, 1);
  s.cosine = Eigen::MatrixXd::Zero(6, 1);
  s.sine(0, 0) = 0.02;
  s.frequency_hz = 1.0;
  s.speed_mps = 1.0;
  Expected<HeelStrikes> h = FindHeelStrikes(s, *space);
  ASSERT_FALSE(h.ok());
  EXPECT_THAT(h.error(), HasSubstr("two feet")) << h.error();
}

TEST(PhaseAlignmentTest, FindsTheWalkersHeelStrikesAtTheirKnownPhases) {
  for (const auto& [name, style] : testing::WalkStyles()) {
    SCOPED_TRACE(name);
    // Ground truth: the right stance starts at t = 0, the left half a stride later.
    const double period = motion::StridePeriod(style);
    ASSERT_FALSE(motion::FootInStance(style, motion::Side::kLeft, 0.5 * period - 1e-6));
    ASSERT_TRUE(motion::FootInStance(style, motion::Side::kLeft, 0.5 * period + 1e-6));
    ASSERT_TRUE(motion::FootInStance(style, motion::Side::kRight, 1e-6));
    const TrueGait gait = MakeTrueGait(style);
    Expected<HeelStrikes> h = FindHeelStrikes(gait.series, gait.space);
    ASSERT_TRUE(h.ok()) << h.error();
    const motion::Skeleton& sk = gait.space.skeleton();
    EXPECT_EQ(h->left_ankle, sk.FindJoint("LeftFoot"));
    EXPECT_EQ(h->right_ankle, sk.FindJoint("RightFoot"));
    EXPECT_GE(h->left_phase, 0.0);
    EXPECT_LT(h->left_phase, 1.0);
    EXPECT_GE(h->right_phase, 0.0);
    EXPECT_LT(h->right_phase, 1.0);
    EXPECT_LT(PhaseDistance(h->left_phase, 0.5), 0.02) << h->left_phase;
    EXPECT_LT(PhaseDistance(h->right_phase, 0.0), 0.02) << h->right_phase;
    std::printf("[ measured ] %s: left heel strike %+.4f, right %+.4f strides from the truth\n", name.c_str(),
                std::remainder(h->left_phase - 0.5, 1.0), std::remainder(h->right_phase, 1.0));
  }
}

// Off the 1/200 sampling grid on purpose: on it the result is exactly shifted.
const std::vector<double> kShifts = {0.0123, 0.1037, 0.2571, 0.3719, 0.5003, 0.8111, 0.9991, -0.3033};

double WorstShiftError(const TrueGait& gait) {
  Expected<HeelStrikes> h0 = FindHeelStrikes(gait.series, gait.space);
  EXPECT_TRUE(h0.ok()) << h0.error();
  double worst = 0;
  for (double d : kShifts) {
    Expected<HeelStrikes> h = FindHeelStrikes(gait.series.Shifted(d), gait.space);
    EXPECT_TRUE(h.ok()) << h.error();
    if (!h.ok() || !h0.ok()) return 1.0;
    worst = std::max(worst, PhaseDistance(h->left_phase, h0->left_phase - d));
    worst = std::max(worst, PhaseDistance(h->right_phase, h0->right_phase - d));
  }
  return worst;
}

// For DESIGN §3's test (blending a gait with a time-shifted copy returns it, <= 1e-6 rad) the
// alignment must not depend on the sample grid: with joint rates up to ~5 rad per stride,
// 1e-6 rad needs the strike to ~1e-7 of a stride. The crossing is refined on the continuous
// series. (Before commit affa326 (phase_alignment.cc) it was interpolated linearly
// between the 200 samples and moved by up to 1.1e-4 of a stride with the grid.)
TEST(PhaseAlignmentTest, HeelStrikesMoveWithTheGaitsPhaseOrigin) {
  const double worst = WorstShiftError(MakeTrueGait(motion::WalkStyle()));
  std::printf("[ measured ] heel strike moved with the phase origin to %.2g strides\n", worst);
  EXPECT_LT(worst, 1e-9);
}

TEST(PhaseAlignmentTest, FittedWalkerIsAlignedAtItsLeftHeelStrike) {
  for (const auto& [name, style] : testing::WalkStyles()) {
    SCOPED_TRACE(name);
    const motion::Motion walk = Walk(style, 5, 30);
    const double period = motion::StridePeriod(style);
    // The paper form (K = 4, harmonics 1, 1, 2, 2) and a richer model (K = 10, H = 4).
    for (const int harmonics : {0, 4}) {
      GaitFitOptions o;
      o.name = name;
      o.harmonics = harmonics;
      o.num_components = harmonics == 0 ? 4 : 10;
      GaitFitSummary summary;
      Expected<GaitModel> model = FitGait(walk, o, &summary);
      ASSERT_TRUE(model.ok()) << model.error();
      Expected<HeelStrikes> h = FindHeelStrikes(model->Series(), *model->space);
      ASSERT_TRUE(h.ok()) << h.error();
      EXPECT_LT(PhaseDistance(h->left_phase, 0.0), 0.01) << h->left_phase;
      EXPECT_LT(PhaseDistance(h->right_phase, 0.5), 0.05) << h->right_phase;
      // The shift applied puts the left heel strike near the walker's (time (k + 1/2) T). The
      // model is a smoothed walk: two harmonics round the foot's landing off, so the strike
      // found on it comes late (measured: paper form 3.2-4.5 %, K = 10, H = 4 0.9-1.5 % of a
      // stride; the exact walk: well within 2 %, above).
      const double t_left =
          summary.first_frame * walk.clip.frame_time + summary.left_heel_strike_phase / model->frequency_hz;
      EXPECT_LT(PhaseDistance(t_left / period, 0.5), harmonics == 0 ? 0.06 : 0.025) << t_left / period;
    }
  }
}

TEST(PhaseAlignmentTest, OtherRigsFindTheSameHeelStrikes) {
  const motion::Motion walk = Walk(motion::WalkStyle{}, 4, 60);
  const double period = motion::StridePeriod(motion::WalkStyle{});
  for (const motion::Motion& rig : testing::OtherRigs(walk)) {
    SCOPED_TRACE(rig.skeleton.num_joints());
    GaitFitOptions fo;
    fo.name = "rig";
    GaitFitSummary summary;
    Expected<GaitModel> model = FitGait(rig, fo, &summary);
    ASSERT_TRUE(model.ok()) << model.error();
    Expected<HeelStrikes> h = FindHeelStrikes(model->Series(), *model->space);
    ASSERT_TRUE(h.ok()) << h.error();
    // Left is the +Y side of the canonical frame whatever the rig's up axis and units.
    const std::string left = rig.skeleton.joint(h->left_ankle).name;
    const std::string right = rig.skeleton.joint(h->right_ankle).name;
    EXPECT_EQ(left.rfind("Left", 0), 0u) << left;
    EXPECT_EQ(right.rfind("Right", 0), 0u) << right;
    EXPECT_LT(PhaseDistance(h->left_phase, 0.0), 0.01);
    const double t_left =
        summary.first_frame * rig.clip.frame_time + summary.left_heel_strike_phase / model->frequency_hz;
    EXPECT_LT(PhaseDistance(t_left / period, 0.5), 0.06) << t_left / period;
  }
}

// The header's rule: the ankle is the foot leaf's first ancestor whose lowest point over the
// stride is at least 2.5 % of the standing height above the floor: the heel-side joint, never a
// toe joint or toe tip. (Before commit affa326 (phase_alignment.cc) the walk up started at
// the leaf itself and compared its stride-mean height, which includes the swing lift: toe points
// average 4-5 cm against a 4.1-4.4 cm threshold, so the toe end site was taken on 11 of the 28
// shared clips, on one foot or both, and on the fitted walker and both other rigs.)
TEST(PhaseAlignmentTest, AnkleIsTheHeelSideJointNotTheToes) {
  {
    // The fitted walker, on its own rig and two others.
    motion::WalkOptions o;
    o.cycles = 4;
    o.fps = 60;
    const motion::Motion walk = *motion::SynthesizeWalk(o);
    for (const motion::Motion& rig : {walk, testing::CmuLikeRig(walk), testing::NineteenJointRig(walk)}) {
      SCOPED_TRACE(rig.skeleton.num_joints());
      Expected<GaitModel> model = FitGait(rig, {});
      ASSERT_TRUE(model.ok()) << model.error();
      Expected<HeelStrikes> h = FindHeelStrikes(model->Series(), *model->space);
      ASSERT_TRUE(h.ok()) << h.error();
      EXPECT_EQ(rig.skeleton.joint(h->left_ankle).name, "LeftFoot");
      EXPECT_EQ(rig.skeleton.joint(h->right_ankle).name, "RightFoot");
    }
  }
  for (const std::string& path : testing::SharedClipPaths()) {
    SCOPED_TRACE(path);
    Expected<motion::Motion> m = motion::ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    Expected<GaitModel> model = FitGait(*m, {});
    ASSERT_TRUE(model.ok()) << model.error();
    Expected<HeelStrikes> h = FindHeelStrikes(model->Series(), *model->space);
    ASSERT_TRUE(h.ok()) << h.error();
    EXPECT_EQ(m->skeleton.joint(h->left_ankle).name, "Foot_L");
    EXPECT_EQ(m->skeleton.joint(h->right_ankle).name, "Foot_R");
  }
}

}  // namespace
}  // namespace gaitspace::gait
