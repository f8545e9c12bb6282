// Euler angles in BVH's convention, for all six Tait-Bryan orders, and angle unwrapping.
//
// BVH rotations are intrinsic: for CHANNELS "Zrotation Xrotation Yrotation" the joint's local
// rotation is R = Rz(a1) Rx(a2) Ry(a3) (DESIGN §2). Angles here are radians.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gaitspace::motion {

// Axis indices: 0 = X, 1 = Y, 2 = Z.
using Axis = int;

// Three distinct axes in application order, e.g. {2, 0, 1} for ZXY.
using EulerOrder = std::array<Axis, 3>;

// All six Tait-Bryan orders, for tests and tools.
inline constexpr std::array<EulerOrder, 6> kAllEulerOrders = {{
    {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};

// "XYZ", "ZXY", ... for messages.
std::string_view EulerOrderName(const EulerOrder& order);

// Rotation by `angle` about one coordinate axis.
Eigen::Matrix3d AxisRotation(Axis axis, double angle);

// R = R_order[0](angles[0]) R_order[1](angles[1]) R_order[2](angles[2]).
Eigen::Matrix3d EulerToMatrix(const EulerOrder& order, const Eigen::Vector3d& angles);

// Inverse of EulerToMatrix: angles with the middle angle in [-pi/2, pi/2] and the others in
// (-pi, pi]. At gimbal lock (|middle| = pi/2) the third angle is set to 0. `order` must have
// three distinct axes.
Eigen::Vector3d MatrixToEuler(const Eigen::Matrix3d& rotation, const EulerOrder& order);

// Adds multiples of 2 pi to values[i * stride] so that no step between consecutive samples
// exceeds pi in magnitude. values has (count * stride) entries at least.
void UnwrapAngles(double* values, int count, int stride);

// The angle in [reference - pi, reference + pi) equal to `angle` modulo 2 pi.
double WrapNear(double angle, double reference);

}  // namespace gaitspace::motion
