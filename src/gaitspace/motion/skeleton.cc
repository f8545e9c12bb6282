#include "gaitspace/motion/skeleton.h"

#include <unordered_set>

namespace gaitspace::motion {

namespace {
constexpr std::array<std::string_view, 6> kChannelNames = {
    "Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
}  // namespace

std::string_view ChannelName(Channel channel) {
  return kChannelNames[static_cast<size_t>(channel)];
}

bool ParseChannelName(std::string_view name, Channel* channel) {
  for (size_t i = 0; i < kChannelNames.size(); ++i) {
    if (name == kChannelNames[i]) {
      *channel = static_cast<Channel>(i);
      return true;
    }
  }
  return false;
}

Expected<Skeleton> Skeleton::Create(std::vector<Joint> joints) {
  if (joints.empty()) return Error{"skeleton has no joints"};
  std::unordered_set<std::string_view> names;
  Skeleton s;
  int column = 0;
  for (size_t i = 0; i < joints.size(); ++i) {
    Joint& j = joints[i];
    const std::string label = j.name.empty() ? "joint " + std::to_string(i) : "joint '" + j.name + "'";
    if (j.parent < -1 || j.parent >= static_cast<int>(i)) {
      return Error{label + ": parent index " + std::to_string(j.parent) + " is not an earlier joint"};
    }
    if (j.parent >= 0 && joints[static_cast<size_t>(j.parent)].end_site) {
      return Error{label + ": an End Site cannot have children"};
    }
    if (j.end_site) {
      if (!j.channels.empty()) return Error{label + ": an End Site has no channels"};
      if (j.parent < 0) return Error{label + ": an End Site needs a parent"};
    } else {
      if (j.name.empty()) return Error{label + ": empty joint name"};
      if (!names.insert(j.name).second) return Error{"duplicate joint name '" + j.name + "'"};
    }
    bool seen[6] = {};
    for (Channel c : j.channels) {
      if (seen[static_cast<int>(c)]) {
        return Error{label + ": channel " + std::string(ChannelName(c)) + " appears twice"};
      }
      seen[static_cast<int>(c)] = true;
    }
    j.first_channel = column;
    column += static_cast<int>(j.channels.size());
  }
  s.joints_ = std::move(joints);
  s.num_channels_ = column;
  return s;
}

int Skeleton::FindJoint(std::string_view name) const {
  for (int i = 0; i < num_joints(); ++i) {
    if (!joints_[static_cast<size_t>(i)].end_site && joints_[static_cast<size_t>(i)].name == name) return i;
  }
  return -1;
}

std::vector<int> Skeleton::Children(int i) const {
  std::vector<int> out;
  for (int c = i + 1; c < num_joints(); ++c) {
    if (joints_[static_cast<size_t>(c)].parent == i) out.push_back(c);
  }
  return out;
}

void Skeleton::ScaleLengths(double factor) {
  for (Joint& j : joints_) j.offset *= factor;
}

bool Skeleton::SameAs(const Skeleton& other, double tolerance, std::string* why) const {
  auto fail = [&](std::string message) {
    if (why) *why = std::move(message);
    return false;
  };
  if (num_joints() != other.num_joints()) {
    return fail("joint count " + std::to_string(num_joints()) + " vs " + std::to_string(other.num_joints()));
  }
  for (int i = 0; i < num_joints(); ++i) {
    const Joint& a = joint(i);
    const Joint& b = other.joint(i);
    if (a.name != b.name || a.parent != b.parent || a.end_site != b.end_site) {
      return fail("joint " + std::to_string(i) + " is '" + a.name + "' vs '" + b.name + "'");
    }
    if (a.channels != b.channels) return fail("joint '" + a.name + "' has different channels");
    bool overridden[3] = {};
    for (Channel c : a.channels) {
      if (!IsRotation(c)) overridden[ChannelAxis(c)] = true;
    }
    for (int k = 0; k < 3; ++k) {
      if (!overridden[k] && std::abs(a.offset[k] - b.offset[k]) > tolerance) {
        return fail("joint '" + a.name + "' has a different OFFSET");
      }
    }
  }
  return true;
}

}  // namespace gaitspace::motion
