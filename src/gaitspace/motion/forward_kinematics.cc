#include "gaitspace/motion/forward_kinematics.h"

#include "gaitspace/motion/euler.h"

namespace gaitspace::motion {

Eigen::Isometry3d LocalTransform(const Joint& joint, std::span<const double> frame) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = joint.offset;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (size_t k = 0; k < joint.channels.size(); ++k) {
    const Channel c = joint.channels[k];
    const double v = frame[static_cast<size_t>(joint.first_channel) + k];
    if (IsRotation(c)) {
      R = R * AxisRotation(ChannelAxis(c), v);
    } else {
      X.translation()[ChannelAxis(c)] = v;
    }
  }
  X.linear() = R;
  return X;
}

void ComputeWorldTransforms(const Skeleton& skeleton, std::span<const double> frame,
                            const Eigen::Isometry3d& X_WS, std::vector<Eigen::Isometry3d>* X_WJ) {
  X_WJ->resize(static_cast<size_t>(skeleton.num_joints()));
  for (int i = 0; i < skeleton.num_joints(); ++i) {
    const Joint& j = skeleton.joint(i);
    const Eigen::Isometry3d X_PJ = LocalTransform(j, frame);
    (*X_WJ)[static_cast<size_t>(i)] = (j.parent < 0 ? X_WS : (*X_WJ)[static_cast<size_t>(j.parent)]) * X_PJ;
  }
}

void ComputeWorldPositions(const Skeleton& skeleton, std::span<const double> frame,
                           const Eigen::Isometry3d& X_WS, Eigen::Matrix3Xd* p_WJ) {
  std::vector<Eigen::Isometry3d> X_WJ;
  ComputeWorldTransforms(skeleton, frame, X_WS, &X_WJ);
  p_WJ->resize(3, skeleton.num_joints());
  for (int i = 0; i < skeleton.num_joints(); ++i) p_WJ->col(i) = X_WJ[static_cast<size_t>(i)].translation();
}

}  // namespace gaitspace::motion
