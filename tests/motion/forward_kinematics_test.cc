#include "gaitspace/motion/forward_kinematics.h"

#include <numbers>

#include <gtest/gtest.h>

#include "gaitspace/motion/conventions.h"

namespace gaitspace::motion {
namespace {

constexpr double kPi = std::numbers::pi;

// root (6 channels) -> a (ZXY) -> end site.
Skeleton Chain() {
  Joint root{"root", -1, {5, 5, 5},
             {Channel::kXposition, Channel::kYposition, Channel::kZposition, Channel::kZrotation, Channel::kXrotation,
              Channel::kYrotation}};
  Joint a{"a", 0, {1, 0, 0}, {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation}};
  Joint end{"a_End", 1, {0, 2, 0}, {}, 0, true};
  return *Skeleton::Create({root, a, end});
}

TEST(ForwardKinematicsTest, PositionChannelsReplaceTheOffset) {
  const Skeleton sk = Chain();
  const std::vector<double> frame = {1, 2, 3, 0, 0, 0, 0, 0, 0};
  Eigen::Matrix3Xd p;
  ComputeWorldPositions(sk, frame, Eigen::Isometry3d::Identity(), &p);
  EXPECT_TRUE(p.col(0).isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(p.col(1).isApprox(Eigen::Vector3d(2, 2, 3)));
  EXPECT_TRUE(p.col(2).isApprox(Eigen::Vector3d(2, 4, 3)));
}

TEST(ForwardKinematicsTest, RotationsComposeDownTheChain) {
  const Skeleton sk = Chain();
  // Root turns 90 deg about Z: the child offset (1,0,0) points along +Y.
  // Joint a turns -90 deg about Z: its end site (0,2,0) points along +Y in the root frame... then X in a's.
  const std::vector<double> frame = {0, 0, 0, kPi / 2, 0, 0, -kPi / 2, 0, 0};
  Eigen::Matrix3Xd p;
  ComputeWorldPositions(sk, frame, Eigen::Isometry3d::Identity(), &p);
  EXPECT_TRUE(p.col(1).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  // Net rotation of a is identity, so the end site is 2 along world +Y from a.
  EXPECT_TRUE(p.col(2).isApprox(Eigen::Vector3d(0, 3, 0), 1e-12));
}

TEST(ForwardKinematicsTest, WorldFromSourceStandsYUpAlongZ) {
  const Skeleton sk = Chain();
  const std::vector<double> frame(9, 0.0);
  Eigen::Matrix3Xd p;
  ComputeWorldPositions(sk, frame, WorldFromSource(UpAxis::kY), &p);
  // The end site is 2 above joint a in the source's +Y: in the world it is 2 above along +Z.
  EXPECT_TRUE((p.col(2) - p.col(1)).isApprox(Eigen::Vector3d(0, 0, 2), 1e-12));
  EXPECT_NEAR(WorldFromSource(UpAxis::kY).linear().determinant(), 1.0, 1e-15);
}

TEST(ForwardKinematicsTest, TransformsAgreeWithPositions) {
  const Skeleton sk = Chain();
  const std::vector<double> frame = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  std::vector<Eigen::Isometry3d> X;
  Eigen::Matrix3Xd p;
  ComputeWorldTransforms(sk, frame, Eigen::Isometry3d::Identity(), &X);
  ComputeWorldPositions(sk, frame, Eigen::Isometry3d::Identity(), &p);
  for (int i = 0; i < sk.num_joints(); ++i) {
    EXPECT_TRUE(X[static_cast<size_t>(i)].translation().isApprox(p.col(i)));
    EXPECT_NEAR(X[static_cast<size_t>(i)].linear().determinant(), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace gaitspace::motion
