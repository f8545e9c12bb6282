// foot_fit.h: the frame the soles are fitted in is a typical flat-foot frame of the stance, toes
// that bend with the floor make a toe box, toes that never bend or bend down through the floor
// a rigid foot.
#include "gaitspace/physics/foot_fit.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/procedural_walker.h"
#include "gaitspace/physics/body_topology.h"
#include "physics_fixtures.h"
#include "walks.h"

namespace gaitspace::physics {
namespace {

// The walker bends its toes by its toe-off pitch at push-off (toe_bend = -pitch, 40 deg in the
// normal style); standing in its rest pose it never bends them.
TEST(FootFit, ToeBendRangeIsTheToesBending) {
  const motion::WalkStyle style;
  const motion::Motion walk = gaitspace::testing::Walk(style, 2, 60);
  Expected<BodyTopology> t = ClassifyBody(walk);
  ASSERT_TRUE(t.ok()) << t.error();
  for (const FootChain& foot : t->feet) {
    ASSERT_GE(foot.toe, 0);
    // Bent by the toe-off pitch at push-off, a little more early in the swing (the bend's
    // Hermite curve overshoots as it straightens).
    EXPECT_GE(ToeBendRangeDeg(walk, foot), style.toe_off_deg - 0.5);
    EXPECT_LE(ToeBendRangeDeg(walk, foot), style.toe_off_deg + 10);
  }
  const motion::Motion stand = testing::StandingWalker();
  Expected<BodyTopology> ts = ClassifyBody(stand);
  ASSERT_TRUE(ts.ok()) << ts.error();
  EXPECT_LT(ToeBendRangeDeg(stand, ts->feet[0]), 1e-6);
}

// Whether the walker's foot on `side` stands flat in frame f: its four sole points (heel, both
// balls, toe tip) within 5 mm of one height (the foot's length is 27 cm: about 1 deg).
bool FootIsFlat(const motion::Motion& walk, const FootChain& foot, int f) {
  std::vector<Eigen::Isometry3d> X;
  motion::ComputeWorldTransforms(walk.skeleton, walk.clip.frame(f), walk.X_WS(), &X);
  double lo = INFINITY, hi = -INFINITY;
  for (const motion::WalkerSolePoint& p : motion::WalkerSolePoints()) {
    const int j = p.segment == motion::FootSegment::kFoot ? foot.ankle : foot.toe;
    const double z = (X[static_cast<size_t>(j)] * p.position).z();
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  return hi - lo < 0.005;
}

// Of a walk whose first frames the feet are pitched toe down lower than ever after (a take that
// starts oddly), the soles are still fitted in a frame where the walker's foot is flat; a
// one-frame argmin of the joints' heights would take a pitched frame.
TEST(FootFit, SolesAreFittedInATypicalFlatFootFrame) {
  const motion::WalkStyle style;
  const double fps = 60;
  motion::Motion walk = gaitspace::testing::Walk(style, 3, fps);
  Expected<BodyTopology> t = ClassifyBody(walk);
  ASSERT_TRUE(t.ok()) << t.error();
  for (size_t k = 0; k < 2; ++k) {
    const int f = FlatStanceFrame(walk, t->feet[k], t->standing_height_m);
    EXPECT_TRUE(FootIsFlat(walk, t->feet[k], f)) << "frame " << f;
  }
  // Frames 0-2 lowered 3 cm with both feet pitched 30 deg toe down (their ankles and toes lower
  // than anywhere in the walk, the foot far from flat).
  const motion::Skeleton& sk = walk.skeleton;
  auto toe_height = [&](int f, const FootChain& foot) {
    Eigen::Matrix3Xd p;
    motion::ComputeWorldPositions(sk, walk.clip.frame(f), walk.X_WS(), &p);
    return p(2, foot.toe);
  };
  for (int f = 0; f < 3; ++f) {
    std::span<double> row = walk.clip.frame(f);
    row[static_cast<size_t>(sk.joint(0).first_channel + 1)] -= 0.03;  // Hips Y (source Y up)
    for (const FootChain& foot : t->feet) {
      double& pitch = row[static_cast<size_t>(sk.joint(foot.ankle).first_channel + 1)];  // ZXY: X
      const double before = toe_height(f, foot);
      pitch += 30.0 * std::numbers::pi / 180.0;
      if (toe_height(f, foot) > before) pitch -= 60.0 * std::numbers::pi / 180.0;  // the other way is down
      ASSERT_LT(toe_height(f, foot), before - 0.03);
    }
  }
  for (size_t k = 0; k < 2; ++k) {
    const int f = FlatStanceFrame(walk, t->feet[k], t->standing_height_m);
    EXPECT_GE(f, 3);
    EXPECT_TRUE(FootIsFlat(walk, t->feet[k], f)) << "frame " << f;
  }
}

// Toes that never bend are part of a rigid foot: one sole box, ending at the ball of the foot.
TEST(FootFit, ToesThatNeverBendMakeOneRigidSole) {
  const motion::Motion stand = testing::StandingWalker();
  Expected<BodyTopology> t = ClassifyBody(stand);
  ASSERT_TRUE(t.ok()) << t.error();
  const FootFit rigid = FitFoot(stand, t->feet[0], t->forward_W, 0.0, t->standing_height_m);
  ASSERT_EQ(rigid.boxes.size(), 1u);
  EXPECT_EQ(rigid.boxes[0].joint, t->feet[0].ankle);
  const double foot_length = kFootLength * t->standing_height_m;
  EXPECT_NEAR(rigid.footprint_m, (kHeelBack + kBallForward) * foot_length, 0.02);
  const motion::Motion walk = gaitspace::testing::Walk(motion::WalkStyle(), 2, 60);
  Expected<BodyTopology> tw = ClassifyBody(walk);
  ASSERT_TRUE(tw.ok()) << tw.error();
  EXPECT_EQ(FitFoot(walk, tw->feet[0], tw->forward_W, 0.0, tw->standing_height_m).boxes.size(), 2u);
}

// The walker's toes bent the other way (down through the floor at push-off, as a toe solved from
// noisy markers can be): their toe box would dig deeper than a rigid foot's sole by more than
// kToeDepthMargin of stature, so the foot is fitted rigid; the walker's own toes keep theirs.
TEST(FootFit, ToesBendingThroughTheFloorMakeARigidSole) {
  motion::Motion walk = gaitspace::testing::Walk(motion::WalkStyle(), 3, 60);
  Expected<BodyTopology> t = ClassifyBody(walk);
  ASSERT_TRUE(t.ok()) << t.error();
  for (const FootChain& foot : t->feet) {
    ASSERT_EQ(FitFoot(walk, foot, t->forward_W, 0.0, t->standing_height_m).boxes.size(), 2u);
  }
  for (const FootChain& foot : t->feet) {
    const motion::Joint& toe = walk.skeleton.joint(foot.toe);
    for (int f = 0; f < walk.clip.num_frames; ++f) {
      for (size_t c = 0; c < toe.channels.size(); ++c) {
        if (motion::IsRotation(toe.channels[c])) walk.clip.at(f, toe.first_channel + static_cast<int>(c)) *= -1.0;
      }
    }
  }
  for (const FootChain& foot : t->feet) {
    EXPECT_GE(ToeBendRangeDeg(walk, foot), kRigidToeDeg);  // they still bend
    const FootFit fit = FitFoot(walk, foot, t->forward_W, 0.0, t->standing_height_m);
    ASSERT_EQ(fit.boxes.size(), 1u);
    EXPECT_EQ(fit.boxes[0].joint, foot.ankle);
  }
}

}  // namespace
}  // namespace gaitspace::physics
