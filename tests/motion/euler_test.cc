#include "gaitspace/motion/euler.h"

#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace gaitspace::motion {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(EulerTest, AxisRotationMatchesEigenAngleAxis) {
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(0.7, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
    EXPECT_TRUE(AxisRotation(axis, 0.7).isApprox(expected, 1e-15)) << "axis " << axis;
  }
}

TEST(EulerTest, IntrinsicOrderIsLeftToRight) {
  // ZXY means R = Rz Rx Ry: rotating the vector X by Ry(90) first gives -Z, Rx(90) then maps it to Y.
  const Eigen::Matrix3d r = EulerToMatrix({2, 0, 1}, {0.0, kPi / 2, kPi / 2});
  EXPECT_TRUE((r * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(EulerTest, RoundTripAllOrders) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (const EulerOrder& order : kAllEulerOrders) {
    for (int trial = 0; trial < 500; ++trial) {
      const Eigen::Vector3d a(u(rng), u(rng) / 2, u(rng));
      const Eigen::Matrix3d r = EulerToMatrix(order, a);
      const Eigen::Vector3d b = MatrixToEuler(r, order);
      EXPECT_TRUE(EulerToMatrix(order, b).isApprox(r, 1e-9)) << EulerOrderName(order);
      EXPECT_NEAR((a - b).norm(), 0.0, 1e-7) << EulerOrderName(order) << " trial " << trial;
    }
  }
}

TEST(EulerTest, GimbalLockStillReproducesTheRotation) {
  for (const EulerOrder& order : kAllEulerOrders) {
    for (double mid : {kPi / 2, -kPi / 2}) {
      const Eigen::Matrix3d r = EulerToMatrix(order, {0.4, mid, -0.3});
      const Eigen::Vector3d b = MatrixToEuler(r, order);
      EXPECT_TRUE(EulerToMatrix(order, b).isApprox(r, 1e-9)) << EulerOrderName(order);
      EXPECT_EQ(b[2], 0.0);
    }
  }
}

TEST(EulerTest, OrderNames) {
  EXPECT_EQ(EulerOrderName({0, 1, 2}), "XYZ");
  EXPECT_EQ(EulerOrderName({2, 0, 1}), "ZXY");
  EXPECT_EQ(EulerOrderName({2, 1, 0}), "ZYX");
}

TEST(EulerTest, UnwrapRemovesJumps) {
  // A steadily increasing angle wrapped into (-pi, pi] comes back as the straight line.
  std::vector<double> v;
  for (int i = 0; i < 100; ++i) v.push_back(std::remainder(0.3 * i, 2 * kPi));
  UnwrapAngles(v.data(), static_cast<int>(v.size()), 1);
  for (int i = 0; i < 100; ++i) EXPECT_NEAR(v[static_cast<size_t>(i)], 0.3 * i, 1e-12);
}

TEST(EulerTest, UnwrapHonoursStride) {
  std::vector<double> v = {3.0, 100.0, -3.0, 200.0};
  UnwrapAngles(v.data(), 2, 2);
  EXPECT_NEAR(v[2], 2 * kPi - 3.0, 1e-12);
  EXPECT_EQ(v[1], 100.0);
  EXPECT_EQ(v[3], 200.0);
}

TEST(EulerTest, WrapNearPicksTheClosestTurn) {
  EXPECT_NEAR(WrapNear(0.1, 2 * kPi), 2 * kPi + 0.1, 1e-12);
  EXPECT_NEAR(WrapNear(-3.1, 3.1), 2 * kPi - 3.1, 1e-12);
  EXPECT_NEAR(WrapNear(1.0, 1.0), 1.0, 1e-15);
}

}  // namespace
}  // namespace gaitspace::motion
