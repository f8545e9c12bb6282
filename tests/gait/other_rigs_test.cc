// Walks of other rigs than the shared clips' (CMU-style 31 joints, ZYX, 120 fps, CMU units;
// 19 joints, ZXY, 100 fps, metres, Z up): read back through BVH, their conventions, body
// measures and stride period come out as for the original walk.
#include <gtest/gtest.h>

#include "gaitspace/gait/stride_period.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/procedural_walker.h"
#include "rerig.h"

namespace gaitspace {
namespace {

motion::Motion Walk(double fps) {
  motion::WalkOptions o;
  o.fps = fps;
  o.cycles = 5;
  return *motion::SynthesizeWalk(o);
}

motion::Motion ThroughBvh(const motion::Motion& m) {
  Expected<motion::BvhDocument> doc = motion::ParseBvh(motion::FormatBvh(motion::Denormalize(m)), "rig");
  EXPECT_TRUE(doc.ok()) << doc.error();
  return motion::Normalize(std::move(doc).value());
}

// Every node of `a` that has the same name in `b` is at the same world position.
void ExpectSameWorldMotion(const motion::Motion& a, const motion::Motion& b) {
  ASSERT_EQ(a.clip.num_frames, b.clip.num_frames);
  Eigen::Matrix3Xd pa, pb;
  int compared = 0;
  for (int f = 0; f < a.clip.num_frames; f += 7) {
    motion::ComputeWorldPositions(a.skeleton, a.clip.frame(f), a.X_WS(), &pa);
    motion::ComputeWorldPositions(b.skeleton, b.clip.frame(f), b.X_WS(), &pb);
    for (int i = 0; i < a.skeleton.num_joints(); ++i) {
      if (a.skeleton.joint(i).end_site) continue;
      const int k = b.skeleton.FindJoint(a.skeleton.joint(i).name);
      if (k < 0) continue;
      ASSERT_LT((pa.col(i) - pb.col(k)).norm(), 1e-6) << a.skeleton.joint(i).name << " frame " << f;
      ++compared;
    }
  }
  EXPECT_GT(compared, 0);
}

void ExpectLikeTheWalk(const motion::Motion& walk, const motion::Motion& rig) {
  const motion::BodyMeasures a = motion::MeasureBody({walk.skeleton, walk.clip}, walk.X_WS());
  const motion::BodyMeasures b = motion::MeasureBody({rig.skeleton, rig.clip}, rig.X_WS());
  // The floor is the lowest joint or end site, so a rig without toe joints (whose lowest node
  // is the toe joint, ~2 cm up) reads a few percent shorter.
  EXPECT_NEAR(b.standing_height, a.standing_height, 0.03 * a.standing_height);
  const double truth = motion::StridePeriod(motion::WalkOptions().style);
  Expected<gait::StridePeriod> p = gait::EstimateStridePeriod(rig);
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_NEAR(p->period_s, truth, 0.01 * truth);
}

TEST(OtherRigsTest, CmuStyle31JointsZyx120Fps) {
  const motion::Motion walk = Walk(120);
  const motion::Motion rig = ThroughBvh(testing::CmuLikeRig(walk));
  int joints = 0;
  for (const motion::Joint& j : rig.skeleton.joints()) {
    if (j.end_site) continue;
    ++joints;
    const std::vector<motion::Channel>& c = j.channels;
    ASSERT_GE(c.size(), 3u);
    EXPECT_EQ(c[c.size() - 3], motion::Channel::kZrotation);
    EXPECT_EQ(c[c.size() - 1], motion::Channel::kXrotation);
  }
  EXPECT_EQ(joints, 31);
  EXPECT_NEAR(rig.clip.fps(), 120.0, 1e-9);
  EXPECT_EQ(rig.source.unit, motion::LengthUnit::kCmu);
  EXPECT_EQ(rig.source.up, motion::UpAxis::kY);
  ExpectSameWorldMotion(walk, rig);
  ExpectLikeTheWalk(walk, rig);
}

TEST(OtherRigsTest, NineteenJointsZxy100FpsMetresZUp) {
  const motion::Motion walk = Walk(100);
  const motion::Motion rig = ThroughBvh(testing::NineteenJointRig(walk));
  int joints = 0;
  for (const motion::Joint& j : rig.skeleton.joints()) joints += j.end_site ? 0 : 1;
  EXPECT_EQ(joints, 19);
  EXPECT_EQ(rig.source.unit, motion::LengthUnit::kMetre);
  EXPECT_EQ(rig.source.up, motion::UpAxis::kZ);
  ExpectSameWorldMotion(walk, rig);
  ExpectLikeTheWalk(walk, rig);
}

}  // namespace
}  // namespace gaitspace
