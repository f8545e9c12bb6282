// Forward kinematics: world pose of every joint and end site for one frame.
//
// x_parent = t + R x_child with t = OFFSET (components replaced by position channels where the
// joint has them) and R = the product of the rotation channels in CHANNELS order (DESIGN §2).
// Roots are placed by X_WS, the source-to-world transform (see motion.h).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "gaitspace/motion/skeleton.h"

namespace gaitspace::motion {

// Pose of joint J in its parent P for one frame: X_PJ. frame: (num_channels) values,
// rotations in radians.
Eigen::Isometry3d LocalTransform(const Joint& joint, std::span<const double> frame);

// X_WJ: (num_joints) world poses. frame: (num_channels) values, rotations in radians.
void ComputeWorldTransforms(const Skeleton& skeleton, std::span<const double> frame,
                            const Eigen::Isometry3d& X_WS, std::vector<Eigen::Isometry3d>* X_WJ);

// p_WJ: (3 x num_joints) world positions; cheaper entry point for positions only.
void ComputeWorldPositions(const Skeleton& skeleton, std::span<const double> frame,
                           const Eigen::Isometry3d& X_WS, Eigen::Matrix3Xd* p_WJ);

}  // namespace gaitspace::motion
