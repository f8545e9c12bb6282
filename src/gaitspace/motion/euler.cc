#include "gaitspace/motion/euler.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace gaitspace::motion {

std::string_view EulerOrderName(const EulerOrder& order) {
  static constexpr std::string_view kNames[3][3] = {
      {"", "XYZ", "XZY"}, {"YXZ", "", "YZX"}, {"ZXY", "ZYX", ""}};
  assert(order[0] != order[1]);
  return kNames[order[0]][order[1]];
}

Eigen::Matrix3d AxisRotation(Axis axis, double angle) {
  assert(axis >= 0 && axis < 3);
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  r(i, i) = c;
  r(i, j) = -s;
  r(j, i) = s;
  r(j, j) = c;
  return r;
}

Eigen::Matrix3d EulerToMatrix(const EulerOrder& order, const Eigen::Vector3d& angles) {
  return AxisRotation(order[0], angles[0]) * AxisRotation(order[1], angles[1]) *
         AxisRotation(order[2], angles[2]);
}

Eigen::Vector3d MatrixToEuler(const Eigen::Matrix3d& r, const EulerOrder& order) {
  const int i = order[0], j = order[1], k = order[2];
  assert(i != j && j != k && i != k);
  // Even permutations of XYZ (XYZ, YZX, ZXY) have sign +1, odd ones -1. With that sign the
  // entries below follow from multiplying out R_i(a) R_j(b) R_k(c).
  const double sign = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double sin_b = std::clamp(sign * r(i, k), -1.0, 1.0);
  const double b = std::asin(sin_b);
  double a, c;
  if (std::abs(sin_b) < 1.0 - 1e-12) {
    a = std::atan2(-sign * r(j, k), r(k, k));
    c = std::atan2(-sign * r(i, j), r(i, i));
  } else {
    // Gimbal lock: only a +/- c is defined; take c = 0 and read a from R_i(a) R_j(b).
    c = 0.0;
    a = std::atan2(sign * r(k, j), r(j, j));
  }
  return {a, b, c};
}

double WrapNear(double angle, double reference) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  return angle - kTwoPi * std::floor((angle - reference + std::numbers::pi) / kTwoPi);
}

void UnwrapAngles(double* values, int count, int stride) {
  for (int n = 1; n < count; ++n) {
    double& v = values[static_cast<std::ptrdiff_t>(n) * stride];
    v = WrapNear(v, values[static_cast<std::ptrdiff_t>(n - 1) * stride]);
  }
}

}  // namespace gaitspace::motion
