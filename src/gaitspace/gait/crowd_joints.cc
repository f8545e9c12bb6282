#include "gaitspace/gait/crowd_joints.h"

#include <string>

#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::gait {

Expected<CrowdJoints> CrowdJoints::Create(const PostureSpace& space, const CrowdPoseEvaluator& crowd) {
  const motion::Skeleton& skeleton = space.skeleton();
  const int body_root = space.body_root();
  // The crowd's layout is the space's: the same rotations (joints) and angles (channels), in order.
  std::vector<int> rotation_joints, angle_channels;
  for (const PostureBlock& b : space.blocks()) {
    if (b.kind == PostureBlock::Kind::kRootOrientation || b.kind == PostureBlock::Kind::kJointRotation) {
      rotation_joints.push_back(b.joint);
    } else if (b.kind == PostureBlock::Kind::kChannelAngle) {
      angle_channels.push_back(b.channel);
    }
  }
  if (crowd.dimension() != space.dimension() || rotation_joints != crowd.rotation_joints() ||
      angle_channels != crowd.angle_channels() || rotation_joints.empty() || rotation_joints.front() != body_root) {
    return Error{"crowd joints: the posture space is not the crowd's (" + std::to_string(space.dimension()) +
                 " coordinates, " + std::to_string(rotation_joints.size()) + " rotations vs " +
                 std::to_string(crowd.dimension()) + ", " + std::to_string(crowd.num_rotations()) + ")"};
  }
  CrowdJoints out;
  out.num_rotations_ = crowd.num_rotations();
  out.num_angles_ = crowd.num_angles();
  const std::vector<double>& statics = space.static_values();
  std::vector<int> index_of(static_cast<size_t>(skeleton.num_joints()), -1);
  for (int j = body_root; j < skeleton.num_joints(); ++j) {
    const motion::Joint& joint = skeleton.joint(j);
    const int parent = j == body_root ? -1 : index_of[static_cast<size_t>(std::max(joint.parent, 0))];
    if (j != body_root && (joint.parent < 0 || parent < 0)) continue;  // not below the body root
    Link link;
    // Offset and static position channels, and the static rotation, from the static values.
    const Eigen::Isometry3d X_PJ = motion::LocalTransform(joint, statics);
    link.offset = X_PJ.translation().cast<float>();
    link.rotation = Eigen::Quaternionf(X_PJ.linear().cast<float>()).normalized();
    for (int r = 0; r < crowd.num_rotations(); ++r) {
      if (crowd.rotation_joints()[static_cast<size_t>(r)] == j) link.quaternion = r;
    }
    if (link.quaternion < 0) {
      for (size_t k = 0; k < joint.channels.size(); ++k) {
        if (!motion::IsRotation(joint.channels[k])) continue;
        const int column = joint.first_channel + static_cast<int>(k);
        AxisAngle a;
        a.axis = motion::ChannelAxis(joint.channels[k]);
        a.value = static_cast<float>(statics[static_cast<size_t>(column)]);
        for (int i = 0; i < crowd.num_angles(); ++i) {
          if (crowd.angle_channels()[static_cast<size_t>(i)] == column) a.angle = i;
        }
        link.axes.push_back(a);
      }
      bool moving = false;
      for (const AxisAngle& a : link.axes) moving = moving || a.angle >= 0;
      if (!moving) link.axes.clear();  // all static: link.rotation has it
    }
    index_of[static_cast<size_t>(j)] = out.num_joints();
    out.joints_.push_back(j);
    out.parents_.push_back(parent);
    out.links_.push_back(std::move(link));
  }
  return out;
}

Status CrowdJoints::Positions(std::span<const float> rotations, std::span<const float> root_positions,
                              std::span<const float> angles, int num_characters, std::span<float> positions) const {
  const size_t n = static_cast<size_t>(std::max(num_characters, 0));
  const size_t per_rotations = static_cast<size_t>(num_rotations_) * 4, per_angles = static_cast<size_t>(num_angles_);
  const size_t per_positions = static_cast<size_t>(num_joints()) * 3;
  if (num_characters < 1 || rotations.size() != n * per_rotations || root_positions.size() != n * 3 ||
      angles.size() != n * per_angles || positions.size() != n * per_positions) {
    return Error{"crowd joints: arrays of " + std::to_string(rotations.size()) + " / " +
                 std::to_string(root_positions.size()) + " / " + std::to_string(angles.size()) + " / " +
                 std::to_string(positions.size()) + " floats are not those of " + std::to_string(num_characters) +
                 " characters (x " + std::to_string(per_rotations) + " / 3 / " + std::to_string(per_angles) + " / " +
                 std::to_string(per_positions) + ")"};
  }
  std::vector<Eigen::Quaternionf> q_CJ(links_.size());
  for (size_t c = 0; c < n; ++c) {
    const float* q = rotations.data() + c * per_rotations;
    const float* a = angles.data() + c * per_angles;
    Eigen::Map<Eigen::Matrix3Xf> p_CJ(positions.data() + c * per_positions, 3, num_joints());
    q_CJ[0] = Eigen::Quaternionf(q[0], q[1], q[2], q[3]);
    p_CJ.col(0) = Eigen::Map<const Eigen::Vector3f>(root_positions.data() + 3 * c);
    for (size_t k = 1; k < links_.size(); ++k) {
      const Link& link = links_[k];
      const size_t parent = static_cast<size_t>(parents_[k]);
      Eigen::Quaternionf local = link.rotation;
      if (link.quaternion >= 0) {
        const float* r = q + 4 * static_cast<size_t>(link.quaternion);
        local = Eigen::Quaternionf(r[0], r[1], r[2], r[3]);
      } else if (!link.axes.empty()) {
        local = Eigen::Quaternionf::Identity();
        for (const AxisAngle& axis : link.axes) {
          const float angle = axis.angle >= 0 ? a[axis.angle] : axis.value;
          local = local * Eigen::Quaternionf(Eigen::AngleAxisf(angle, Eigen::Vector3f::Unit(axis.axis)));
        }
      }
      p_CJ.col(static_cast<Eigen::Index>(k)) = p_CJ.col(static_cast<Eigen::Index>(parent)) + q_CJ[parent] * link.offset;
      q_CJ[k] = q_CJ[parent] * local;
    }
  }
  return Status::Ok();
}

}  // namespace gaitspace::gait
