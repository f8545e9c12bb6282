#include "synthetic_gaits.h"

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gaitspace/gait/posture_space.h"
#include "gaitspace/motion/skeleton.h"

namespace gaitspace::testing {

gait::GaitSet SyntheticGaitSet(int num_harmonics, unsigned seed) {
  using motion::Channel;
  std::vector<motion::Joint> joints(6);
  const std::vector<Channel> six = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                    Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  joints[0] = {"Root", -1, Eigen::Vector3d::Zero(), six, 0, false};
  joints[1] = {"Spine", 0, Eigen::Vector3d(0, 0.2, 0), {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation}, 0,
               false};
  joints[2] = {"Knee", 1, Eigen::Vector3d(0, -0.4, 0), {Channel::kXrotation}, 0, false};
  joints[3] = {"Elbow", 1, Eigen::Vector3d(0.3, 0, 0), {Channel::kZrotation, Channel::kYrotation}, 0, false};
  joints[4] = {"Wrist", 3, Eigen::Vector3d(0.25, 0, 0), six, 0, false};
  joints[5] = {"Wrist_End", 4, Eigen::Vector3d(0.1, 0, 0), {}, 0, true};
  Expected<motion::Skeleton> sk = motion::Skeleton::Create(joints);
  EXPECT_TRUE(sk.ok()) << sk.error();
  std::mt19937 engine(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Matrix3d> references;
  for (int j = 0; j < sk->num_joints(); ++j) {
    references.push_back(Eigen::Quaterniond(u(engine), u(engine), u(engine), u(engine)).normalized().toRotationMatrix());
  }
  Expected<gait::PostureSpace> space = gait::PostureSpace::FromParts(*sk, motion::Conventions{}, 0, references,
                                                         std::vector<double>(static_cast<size_t>(sk->num_channels()), 0.0));
  EXPECT_TRUE(space.ok()) << space.error();
  gait::GaitSet set;
  auto shared = std::make_shared<const gait::PostureSpace>(std::move(space).value());
  const int m = shared->dimension();
  for (int g = 0; g < 3; ++g) {
    gait::GaitModel model;
    model.name = "gait" + std::to_string(g);
    model.space = shared;
    model.frequency_hz = 0.9 + 0.1 * g;
    model.speed_mps = 1.1 + 0.2 * g;
    model.mean = Eigen::VectorXd::NullaryExpr(m, [&] { return 1.2 * u(engine); });
    model.mean[0] = 0.9;  // root height
    for (int k = 0; k < 3; ++k) {
      gait::GaitComponent c;
      c.direction = Eigen::VectorXd::NullaryExpr(m, [&] { return u(engine); }).normalized();
      for (int h = 1; h <= num_harmonics; ++h) {
        c.harmonics.push_back(h);
        c.amplitude.push_back(4.0 / h * (0.5 + 0.5 * std::abs(u(engine))));
        c.phase.push_back(std::numbers::pi * u(engine));
      }
      model.components.push_back(std::move(c));
    }
    EXPECT_TRUE(set.Add(std::move(model)).ok());
  }
  return set;
}

}  // namespace gaitspace::testing
