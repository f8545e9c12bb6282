// Skeleton: the joint hierarchy of a BVH file (names, parents, offsets, channel layout).
//
// Joints are stored in file order (depth first), so a parent always precedes its children and
// forward kinematics is one pass. End Sites are nodes with no channels and no name of their
// own (they are written back as "End Site").
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "gaitspace/base/expected.h"

namespace gaitspace::motion {

enum class Channel : unsigned char { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

// "Xposition", ... as written in BVH.
std::string_view ChannelName(Channel channel);
// Parses a BVH channel name (case-sensitive as in the format); false if unknown.
bool ParseChannelName(std::string_view name, Channel* channel);
inline bool IsRotation(Channel c) { return c >= Channel::kXrotation; }
// Axis of a channel: 0 = X, 1 = Y, 2 = Z.
inline int ChannelAxis(Channel c) { return static_cast<int>(c) % 3; }

struct Joint {
  std::string name;        // unique among joints; "<parent>_End" for end sites
  int parent = -1;         // index into Skeleton::joints(), -1 for a root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // in the parent's frame
  std::vector<Channel> channels;  // CHANNELS in file order; empty for end sites
  int first_channel = 0;   // column of channels[0] in a frame row
  bool end_site = false;
};

class Skeleton {
 public:
  Skeleton() = default;

  // Builds a skeleton from joints in depth-first order; computes first_channel. Fails (with
  // `what` naming the joint) on: no joints, a parent index not before its child, duplicate
  // joint names, empty names, an end site with channels or children, a joint with more than
  // one channel of a kind.
  static Expected<Skeleton> Create(std::vector<Joint> joints);

  int num_joints() const { return static_cast<int>(joints_.size()); }
  int num_channels() const { return num_channels_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const Joint& joint(int i) const { return joints_[static_cast<size_t>(i)]; }

  // Index of the joint (not end site) with this name, or -1.
  int FindJoint(std::string_view name) const;
  // Children of joint i, in order.
  std::vector<int> Children(int i) const;

  // Scales every offset; position channels must be scaled in the clip alongside.
  void ScaleLengths(double factor);

  // Same hierarchy, names, channel layout and offsets within `tolerance`; offsets that a
  // position channel overrides are ignored (DESIGN §3: the shared clips' Hips OFFSET differs
  // between clips while the bones are identical). On mismatch `why` says what differs.
  bool SameAs(const Skeleton& other, double tolerance, std::string* why = nullptr) const;

 private:
  std::vector<Joint> joints_;
  int num_channels_ = 0;
};

}  // namespace gaitspace::motion
