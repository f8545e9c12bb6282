#include "gaitspace/motion/body_measures.h"

#include <gtest/gtest.h>

namespace gaitspace::motion {
namespace {

// A stick figure standing on z = 0: pelvis at 0.9, two legs to the floor, a head chain up.
BvhDocument StickFigure(double scale) {
  std::vector<Joint> joints = {
      {"pelvis", -1, scale * Eigen::Vector3d(0, 0, 0.9), {Channel::kXposition, Channel::kYposition, Channel::kZposition}},
      {"lleg", 0, scale * Eigen::Vector3d(0.1, 0, -0.45), {Channel::kXrotation}},
      {"lfoot", 1, scale * Eigen::Vector3d(0, 0, -0.45), {Channel::kXrotation}},
      {"lfoot_End", 2, scale * Eigen::Vector3d(0, 0.1, 0.02), {}, 0, true},
      {"lheel_End", 2, scale * Eigen::Vector3d(0, -0.05, 0), {}, 0, true},
      {"rleg", 0, scale * Eigen::Vector3d(-0.1, 0, -0.45), {Channel::kXrotation}},
      {"rfoot", 5, scale * Eigen::Vector3d(0, 0, -0.45), {Channel::kXrotation}},
      {"rfoot_End", 6, scale * Eigen::Vector3d(0, 0.1, 0), {}, 0, true},
      {"head", 0, scale * Eigen::Vector3d(0, 0, 0.7), {Channel::kXrotation}},
      {"head_End", 8, scale * Eigen::Vector3d(0, 0, 0.1), {}, 0, true},
  };
  BvhDocument doc;
  doc.skeleton = *Skeleton::Create(joints);
  doc.clip.frame_time = 0.1;
  doc.clip.num_frames = 3;
  doc.clip.num_channels = doc.skeleton.num_channels();
  doc.clip.values.assign(static_cast<size_t>(3 * doc.clip.num_channels), 0.0);
  for (int f = 0; f < 3; ++f) {
    doc.clip.at(f, 1) = scale * 0.3 * f;  // walks along y
    doc.clip.at(f, 2) = scale * 0.9;
  }
  return doc;
}

TEST(BodyMeasuresTest, FindsPelvisAndFeetAndScalesWithUnits) {
  for (double scale : {1.0, 100.0}) {
    const BodyMeasures m = MeasureBody(StickFigure(scale), Eigen::Isometry3d::Identity());
    ASSERT_EQ(m.pelvis, 0);
    ASSERT_EQ(m.feet.size(), 2u);
    // The heel and toe of the left foot meet at the ankle, so the second foot is the right one.
    EXPECT_TRUE((m.feet[0] == 4 && m.feet[1] == 7) || (m.feet[0] == 7 && m.feet[1] == 4))
        << m.feet[0] << " " << m.feet[1];
    EXPECT_NEAR(m.floor_height, 0.0, 1e-12);
    EXPECT_NEAR(m.pelvis_height, 0.9 * scale, 1e-9);
    EXPECT_NEAR(m.standing_height, 0.9 * scale / 0.530, 1e-9);
    EXPECT_NEAR(m.vertical_spread, 1.7 * scale, 1e-9);
    EXPECT_EQ(m.frames_used, 3);
  }
}

TEST(BodyMeasuresTest, RestPoseWhenThereAreNoFrames) {
  BvhDocument doc = StickFigure(1.0);
  doc.clip.num_frames = 0;
  doc.clip.values.clear();
  const BodyMeasures m = MeasureBody(doc, Eigen::Isometry3d::Identity());
  EXPECT_EQ(m.frames_used, 1);
  EXPECT_NEAR(m.pelvis_height, 0.9, 1e-9);
}

}  // namespace
}  // namespace gaitspace::motion
