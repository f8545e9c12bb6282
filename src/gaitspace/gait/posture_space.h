// PostureSpace: the vector space a gait model lives in (DESIGN §2), for one skeleton.
//
// A posture vector holds, in this order:
//   [0] root height z (m), [1] forward residual x - v t (m), [2] lateral position y (m),
//   [3..5] root orientation relative to the walking heading, as a rotation vector relative to
//          the reference rotation (rad),
// then, for every joint below the body root with exactly three rotation channels, its local
// rotation as a rotation vector relative to that joint's reference rotation (3 values, rad), and
// for any other rotation channel its unwrapped angle (1 value, rad).
//
// Positions are in the canonical frame C: the walk's mean heading along +X, Z up (see
// CanonicalFrame). Reference rotations make every coordinate small and smooth: the shared clips'
// legs sit near 180 deg from their rest rotation and their Spine X channel at 80-88 deg, where
// Euler angles and a rotation vector about the rest pose both misbehave. Channels the posture
// does not hold (position channels below the body root, joints above it) keep constant values.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::gait {

// Maps world to the canonical walking frame: p_C = Rz(-yaw) (p_W - origin), origin on the floor.
struct CanonicalFrame {
  double yaw = 0.0;                                 // heading angle of the walk in world, rad
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // world point that becomes C's origin
  Eigen::Isometry3d X_CW() const;
};

// One block of the posture vector.
struct PostureBlock {
  enum class Kind { kRootPosition, kRootOrientation, kJointRotation, kChannelAngle } kind;
  int joint = -1;   // skeleton joint index
  int column = 0;   // first coordinate in the posture vector
  int channel = -1;  // for kChannelAngle: the clip column
};

class PostureSpace {
 public:
  // Builds the space for `motion`'s skeleton with `body_root` carrying the root motion; the
  // reference rotations are the mean rotation of each joint over `frames` (start, count) of
  // `motion` seen in `frame`. Static channels take their mean over the same frames.
  static Expected<PostureSpace> Create(const motion::Motion& motion, int body_root, const CanonicalFrame& frame,
                                       int first_frame, int num_frames);

  // Rebuilds a space from its stored parts (gait-set files): the layout follows from the
  // skeleton and body root. references: (num_joints) rotations; static_values: (num_channels).
  static Expected<PostureSpace> FromParts(const motion::Skeleton& skeleton, const motion::Conventions& source,
                                          int body_root, std::vector<Eigen::Matrix3d> references,
                                          std::vector<double> static_values);

  int dimension() const { return dimension_; }
  const std::vector<double>& static_values() const { return static_values_; }
  int body_root() const { return body_root_; }
  const std::vector<PostureBlock>& blocks() const { return blocks_; }
  const motion::Skeleton& skeleton() const { return skeleton_; }
  const motion::Conventions& source() const { return source_; }
  // Reference rotation of joint j ((num_joints) entries; identity where unused).
  const Eigen::Matrix3d& reference(int j) const { return reference_[static_cast<size_t>(j)]; }
  // Whether `other` has the same skeleton and reference rotations (so postures can be mixed).
  bool CompatibleWith(const PostureSpace& other, std::string* why) const;

  // Posture of one frame of `motion` (same skeleton) seen in `frame`; `forward_offset` is
  // subtracted from x (callers pass v t). posture: (dimension()).
  void FromFrame(const motion::Motion& motion, int f, const CanonicalFrame& frame, double forward_offset,
                 Eigen::Ref<Eigen::VectorXd> posture) const;

  // Postures of `count` frames from `first`, forward offset v (f - first) dt; channel angles
  // are unwrapped over the frames. Result: (count x dimension()).
  Eigen::MatrixXd FromFrames(const motion::Motion& motion, int first, int count, const CanonicalFrame& frame,
                             double speed) const;

  // Channel values (source convention: metres and radians in the source frame) of a posture;
  // the canonical frame is the output's world frame, forward_offset is added back to x.
  // `previous` (or empty) is the previous output frame: angles are kept on its turn so
  // channels stay continuous. channels: (skeleton().num_channels()).
  void ToChannels(const Eigen::Ref<const Eigen::VectorXd>& posture, double forward_offset,
                  std::span<const double> previous, std::span<double> channels) const;

 private:
  motion::Skeleton skeleton_;
  motion::Conventions source_;
  int body_root_ = 0;
  int dimension_ = 0;
  std::vector<PostureBlock> blocks_;
  std::vector<Eigen::Matrix3d> reference_;  // (num_joints)
  std::vector<double> static_values_;       // (num_channels): values of channels not in the posture
  std::vector<bool> in_posture_;            // (num_channels)
  Eigen::Isometry3d X_SP_ = Eigen::Isometry3d::Identity();  // body root's parent in the source frame
};

// Rotation vector of a rotation (angle <= pi) and back.
Eigen::Vector3d RotationLog(const Eigen::Matrix3d& R);
Eigen::Matrix3d RotationExp(const Eigen::Vector3d& v);
// Chordal mean of rotations (projection of their sum onto SO(3)).
Eigen::Matrix3d MeanRotation(const std::vector<Eigen::Matrix3d>& rotations);

}  // namespace gaitspace::gait
