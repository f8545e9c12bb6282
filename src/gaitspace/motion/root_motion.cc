#include "gaitspace/motion/root_motion.h"

#include <vector>

#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::motion {

Expected<Motion> TransformBodyRoot(const Motion& motion, int body_root, std::span<const Eigen::Isometry3d> T_W) {
  const Skeleton& sk = motion.skeleton;
  if (body_root < 0 || body_root >= sk.num_joints()) return Error{"no body root joint"};
  if (static_cast<int>(T_W.size()) != motion.clip.num_frames) return Error{"one transform per frame is needed"};
  const Joint& root = sk.joint(body_root);
  int pos[3] = {-1, -1, -1}, rot[3] = {-1, -1, -1};
  EulerOrder order{};
  int nrot = 0;
  for (size_t k = 0; k < root.channels.size(); ++k) {
    const Channel c = root.channels[k];
    const int column = root.first_channel + static_cast<int>(k);
    if (IsRotation(c)) {
      if (nrot == 3) return Error{"joint '" + root.name + "' has more than three rotation channels"};
      order[static_cast<size_t>(nrot)] = ChannelAxis(c);
      rot[nrot++] = column;
    } else {
      pos[ChannelAxis(c)] = column;
    }
  }
  if (nrot != 3 || pos[0] < 0 || pos[1] < 0 || pos[2] < 0) {
    return Error{"joint '" + root.name + "' needs three position and three rotation channels to move the root"};
  }
  Motion out = motion;
  std::vector<Eigen::Isometry3d> X_WJ;
  for (int f = 0; f < motion.clip.num_frames; ++f) {
    const std::span<const double> row = motion.clip.frame(f);
    ComputeWorldTransforms(sk, row, motion.X_WS(), &X_WJ);
    // World pose of the root's parent frame (X_WS for a root joint); the root's local pose in it.
    const Eigen::Isometry3d X_WP = root.parent >= 0 ? X_WJ[static_cast<size_t>(root.parent)] : motion.X_WS();
    const Eigen::Isometry3d X_PB = X_WP.inverse() * T_W[static_cast<size_t>(f)] * X_WJ[static_cast<size_t>(body_root)];
    // The joint's own OFFSET is replaced by its position channels (forward_kinematics.h).
    std::span<double> dst = out.clip.frame(f);
    for (int a = 0; a < 3; ++a) dst[static_cast<size_t>(pos[a])] = X_PB.translation()[a];
    const Eigen::Vector3d angles = MatrixToEuler(X_PB.linear(), order);
    for (int a = 0; a < 3; ++a) dst[static_cast<size_t>(rot[a])] = angles[a];
  }
  for (int a = 0; a < 3; ++a) UnwrapAngles(out.clip.values.data() + rot[a], out.clip.num_frames, out.clip.num_channels);
  return out;
}

}  // namespace gaitspace::motion
