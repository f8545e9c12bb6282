// Crowd joint positions (crowd_joints.h) against the double forward kinematics of the same
// posture (BlendGaits -> PostureSeries::Evaluate -> PostureSpace::ToChannels ->
// motion::ComputeWorldTransforms with the source's up axis): within 1e-5 m on the walker, its
// CMU-like re-rig (Y up, 31 joints), a rig with channel angles and static position channels, and
// two real shared clips; both own and shared series; bad sizes refused.
#include "gaitspace/gait/crowd_joints.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/motion.h"
#include "rerig.h"
#include "synthetic_gaits.h"
#include "test_paths.h"
#include "walks.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

// Clips fitted (paper form) into one set.
GaitSet FitSet(const std::vector<motion::Motion>& clips) {
  GaitSet set;
  for (size_t i = 0; i < clips.size(); ++i) {
    GaitFitOptions o;
    o.name = "gait" + std::to_string(i);
    o.space = set.space;
    Expected<GaitModel> g = FitGait(clips[i], o);
    EXPECT_TRUE(g.ok()) << g.error();
    if (g) {
      EXPECT_TRUE(set.Add(std::move(g).value()).ok());
    }
  }
  return set;
}

// The largest distance between CrowdJoints' positions and the double FK, over n characters
// with random weights (every other one on a shared series) and phases.
double WorstError(const GaitSet& set, int n, unsigned seed) {
  Expected<CrowdPoseEvaluator> crowd = CrowdPoseEvaluator::Create(set, n);
  EXPECT_TRUE(crowd.ok()) << crowd.error();
  if (!crowd) return 1e9;
  Expected<CrowdJoints> joints = CrowdJoints::Create(*set.space, *crowd);
  EXPECT_TRUE(joints.ok()) << joints.error();
  if (!joints) return 1e9;
  const int g = static_cast<int>(set.gaits.size());
  std::mt19937 engine(seed);
  std::uniform_real_distribution<double> uw(-0.3, 1.2), up(-2.0, 3.0);
  std::vector<std::vector<double>> weights;
  std::vector<double> phases;
  for (int c = 0; c < n; ++c) {
    std::vector<double> w(static_cast<size_t>(g));
    for (double& x : w) x = uw(engine) / g;
    if (c % 2 == 0) {
      EXPECT_TRUE(crowd->SetWeights(c, w).ok());
    } else {
      Expected<int> t = crowd->AddSharedWeights(w);
      EXPECT_TRUE(t.ok() && crowd->UseShared(c, *t).ok());
    }
    weights.push_back(w);
    phases.push_back(up(engine));
  }
  std::vector<float> rotations(static_cast<size_t>(n) * crowd->num_rotations() * 4), roots(static_cast<size_t>(n) * 3),
      angles(static_cast<size_t>(n) * crowd->num_angles()), positions(static_cast<size_t>(n) * joints->num_joints() * 3);
  EXPECT_TRUE(crowd->Evaluate(phases, {rotations, roots, angles}).ok());
  EXPECT_TRUE(joints->Positions(rotations, roots, angles, n, positions).ok());

  const PostureSpace& space = *set.space;
  const motion::Skeleton& skeleton = space.skeleton();
  double worst = 0;
  std::vector<double> channels(static_cast<size_t>(skeleton.num_channels()));
  std::vector<Eigen::Isometry3d> X_CJ;
  for (int c = 0; c < n; ++c) {
    Expected<PostureSeries> blend = BlendGaits(set, weights[static_cast<size_t>(c)]);
    EXPECT_TRUE(blend.ok());
    const double phase = phases[static_cast<size_t>(c)];
    space.ToChannels(blend->Evaluate(phase), blend->speed_mps / blend->frequency_hz * phase, {}, channels);
    motion::ComputeWorldTransforms(skeleton, channels, motion::WorldFromSource(space.source().up), &X_CJ);
    for (int k = 0; k < joints->num_joints(); ++k) {
      const Eigen::Vector3d want = X_CJ[static_cast<size_t>(joints->joints()[static_cast<size_t>(k)])].translation();
      const float* got = &positions[(static_cast<size_t>(c) * joints->num_joints() + k) * 3];
      worst = std::max(worst, (Eigen::Vector3d(got[0], got[1], got[2]) - want).norm());
    }
  }
  return worst;
}

TEST(CrowdJointsTest, TheBodyRootAndEverythingBelowItInSkeletonOrder) {
  const GaitSet set = FitSet({testing::Walk(motion::WalkStyle{}, 4, 30)});
  Expected<CrowdPoseEvaluator> crowd = CrowdPoseEvaluator::Create(set, 3);
  ASSERT_TRUE(crowd.ok()) << crowd.error();
  Expected<CrowdJoints> joints = CrowdJoints::Create(*set.space, *crowd);
  ASSERT_TRUE(joints.ok()) << joints.error();
  EXPECT_EQ(joints->joints().front(), set.space->body_root());
  EXPECT_EQ(joints->parents().front(), -1);
  for (int k = 1; k < joints->num_joints(); ++k) {
    const int parent = joints->parents()[static_cast<size_t>(k)];
    ASSERT_GE(parent, 0);
    ASSERT_LT(parent, k);
    EXPECT_EQ(set.space->skeleton().joint(joints->joints()[static_cast<size_t>(k)]).parent,
              joints->joints()[static_cast<size_t>(parent)]);
  }
  // The walker's 21 joints and their end sites, all below the hips.
  EXPECT_EQ(joints->num_joints(), set.space->skeleton().num_joints() - set.space->body_root());
}

TEST(CrowdJointsTest, RejectsArraysOfAnotherCrowdAndSpacesOfAnother) {
  const GaitSet set = FitSet({testing::Walk(motion::WalkStyle{}, 4, 30)});
  Expected<CrowdPoseEvaluator> crowd = CrowdPoseEvaluator::Create(set, 2);
  ASSERT_TRUE(crowd.ok());
  Expected<CrowdJoints> joints = CrowdJoints::Create(*set.space, *crowd);
  ASSERT_TRUE(joints.ok());
  std::vector<float> rotations(2 * static_cast<size_t>(crowd->num_rotations()) * 4), roots(6), angles,
      positions(2 * static_cast<size_t>(joints->num_joints()) * 3, -7.0f);
  EXPECT_TRUE(joints->Positions(rotations, roots, angles, 2, positions).ok());
  std::fill(positions.begin(), positions.end(), -7.0f);
  Status st = joints->Positions(rotations, roots, angles, 3, positions);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error(), HasSubstr("3 characters")) << st.error();
  EXPECT_FALSE(joints->Positions(std::span(rotations).first(8), roots, angles, 2, positions).ok());
  EXPECT_FALSE(joints->Positions(rotations, roots, angles, 2, std::span(positions).first(3)).ok());
  EXPECT_FALSE(joints->Positions(rotations, roots, angles, 0, positions).ok());
  for (float x : positions) ASSERT_EQ(x, -7.0f);
  const GaitSet other = testing::SyntheticGaitSet(2, 3u);
  EXPECT_FALSE(CrowdJoints::Create(*other.space, *crowd).ok());
}

TEST(CrowdJointsTest, MatchesTheDoubleForwardKinematicsOnEveryRig) {
  const motion::Motion walk = testing::Walk(motion::WalkStyle{}, 4, 30);
  motion::WalkStyle brisk = *motion::WalkStyleByName("brisk");
  const motion::Motion other = testing::Walk(brisk, 4, 30);
  struct Case {
    const char* name;
    GaitSet set;
  };
  std::vector<Case> cases;
  cases.push_back({"walker", FitSet({walk, other})});
  cases.push_back({"CMU-like re-rig (Y up, 31 joints)", FitSet({testing::CmuLikeRig(walk), testing::CmuLikeRig(other)})});
  cases.push_back({"synthetic rig (channel angles, static positions)", testing::SyntheticGaitSet(3, 8u)});
  const std::vector<std::string> paths = testing::SharedClipPaths();
  ASSERT_GE(paths.size(), 2u) << "no clips in " << testing::SharedClipsDir();
  std::vector<motion::Motion> clips;
  for (const std::string& path : {paths.front(), paths.back()}) {
    Expected<motion::Motion> m = motion::ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    clips.push_back(std::move(m).value());
  }
  cases.push_back({"two shared clips", FitSet(clips)});
  for (const Case& c : cases) {
    const double worst = WorstError(c.set, 24, 17u);
    std::printf("[ joints   ] %s: max joint error %.3g m\n", c.name, worst);
    EXPECT_LT(worst, 1e-5) << c.name;
  }
}

}  // namespace
}  // namespace gaitspace::gait
