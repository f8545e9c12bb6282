// CrowdJoints: where a crowd's joints are. Forward kinematics of CrowdPoseEvaluator's outputs
// (crowd_pose.h) over the set's skeleton, in the canonical frame C (metres, Z up, the walk along
// +X): for drawing crowds as bones (the viewer) and for engines that place bones rather than
// skin a mesh. A job in the ozz style: plain arrays in and out, sizes checked.
//
// Joints: the body root and every joint below it (end sites included), in skeleton order, so a
// parent comes before its children. Joints above the body root are not part of the walk
// (static, PostureSpace) and are left out. The body root's pose is the crowd's (its orientation
// in C and its position with the forward travel); every other joint is its parent's pose times
// its local transform: offset and static position channels from the skeleton, rotation from the
// crowd's quaternion (three-rotation joints), from its angles and the static values (other
// rotation channels, composed in CHANNELS order), or static (no rotation in the posture).
// Float throughout; matches the double FK of the same posture (PostureSpace::ToChannels +
// motion::ComputeWorldTransforms) to ~1e-6 m (tests/gait/crowd_joints_test.cc).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/crowd_pose.h"
#include "gaitspace/gait/posture_space.h"

namespace gaitspace::gait {

class CrowdJoints {
 public:
  // Errors: a space whose layout is not the crowd's (another skeleton or body root).
  static Expected<CrowdJoints> Create(const PostureSpace& space, const CrowdPoseEvaluator& crowd);

  int num_joints() const { return static_cast<int>(joints_.size()); }
  // Skeleton joint of each position ((num_joints())).
  const std::vector<int>& joints() const { return joints_; }
  // Index in joints() of each joint's parent, -1 for the body root ((num_joints())).
  const std::vector<int>& parents() const { return parents_; }

  // Positions (num_characters x num_joints() x 3: x, y, z in C, m) of every character posed in
  // `poses` (CrowdPoseEvaluator::Evaluate's arrays, num_characters of them). Errors (nothing
  // written): arrays whose sizes are not those of one crowd of num_characters.
  Status Positions(std::span<const float> rotations, std::span<const float> root_positions,
                   std::span<const float> angles, int num_characters, std::span<float> positions) const;

 private:
  // An angle of a rotation channel: from the crowd's angles (angle >= 0) or static.
  struct AxisAngle {
    int axis = 0;          // 0 X, 1 Y, 2 Z
    int angle = -1;        // index into a character's angles, -1: `value`
    float value = 0.0f;    // rad
  };
  struct Link {
    Eigen::Vector3f offset = Eigen::Vector3f::Zero();  // in the parent's frame, m
    Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();  // static part
    int quaternion = -1;                // index of the crowd's rotation, -1: none
    std::vector<AxisAngle> axes;        // if not empty, the rotation composed of these
  };
  std::vector<int> joints_, parents_;
  std::vector<Link> links_;  // (num_joints()); [0] is the body root (its link unused)
  int num_rotations_ = 0;
  int num_angles_ = 0;
};

}  // namespace gaitspace::gait
