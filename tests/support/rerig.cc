#include "rerig.h"

#include <cassert>
#include <cmath>
#include <vector>

#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/root_motion.h"

namespace gaitspace::testing {

namespace {

using motion::Channel;
using motion::Joint;
using motion::Motion;

struct NewJoint {
  Joint joint;     // parent refers to the new list
  int source = -1;  // old joint whose local transform it carries; -1: offset, no rotation
};

Channel Rot(int axis) { return static_cast<Channel>(static_cast<int>(Channel::kXrotation) + axis); }

std::vector<Channel> RotationChannels(const motion::EulerOrder& order) {
  return {Rot(order[0]), Rot(order[1]), Rot(order[2])};
}

// Builds the new skeleton and fills each new joint's channels from its source's local transform.
Motion Rebuild(const Motion& in, std::vector<NewJoint> spec) {
  std::vector<Joint> joints;
  for (const NewJoint& n : spec) joints.push_back(n.joint);
  Expected<motion::Skeleton> sk = motion::Skeleton::Create(std::move(joints));
  assert(sk.ok());
  Motion out;
  out.source = in.source;
  out.skeleton = std::move(sk).value();
  out.clip.frame_time = in.clip.frame_time;
  out.clip.num_frames = in.clip.num_frames;
  out.clip.num_channels = out.skeleton.num_channels();
  out.clip.values.assign(static_cast<size_t>(out.clip.num_frames) * static_cast<size_t>(out.clip.num_channels), 0.0);
  for (int i = 0; i < out.skeleton.num_joints(); ++i) {
    const Joint& j = out.skeleton.joint(i);
    const int src = spec[static_cast<size_t>(i)].source;
    motion::EulerOrder order{};
    int nrot = 0;
    for (Channel c : j.channels) {
      if (motion::IsRotation(c)) order[static_cast<size_t>(nrot++)] = motion::ChannelAxis(c);
    }
    assert(nrot == 0 || nrot == 3);
    for (int f = 0; f < out.clip.num_frames; ++f) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = j.offset;
      if (src >= 0) X = motion::LocalTransform(in.skeleton.joint(src), in.clip.frame(f));
      const Eigen::Vector3d angles = nrot == 3 ? motion::MatrixToEuler(X.linear(), order) : Eigen::Vector3d::Zero();
      int r = 0;
      for (size_t k = 0; k < j.channels.size(); ++k) {
        const int col = j.first_channel + static_cast<int>(k);
        out.clip.at(f, col) = motion::IsRotation(j.channels[k]) ? angles[r++] : X.translation()[motion::ChannelAxis(j.channels[k])];
      }
    }
    for (size_t k = 0; k < j.channels.size(); ++k) {
      if (motion::IsRotation(j.channels[k])) {
        motion::UnwrapAngles(&out.clip.at(0, j.first_channel + static_cast<int>(k)), out.clip.num_frames,
                             out.clip.num_channels);
      }
    }
  }
  return out;
}

std::vector<NewJoint> Identity(const Motion& in) {
  std::vector<NewJoint> spec;
  for (int i = 0; i < in.skeleton.num_joints(); ++i) spec.push_back({in.skeleton.joint(i), i});
  return spec;
}

// Inserts `n` at position `at`, shifting parent indices.
void InsertAt(std::vector<NewJoint>* spec, int at, NewJoint n) {
  for (NewJoint& s : *spec) {
    if (s.joint.parent >= at) ++s.joint.parent;
  }
  spec->insert(spec->begin() + at, std::move(n));
}

void EraseAt(std::vector<NewJoint>* spec, int at) {
  spec->erase(spec->begin() + at);
  for (NewJoint& s : *spec) {
    assert(s.joint.parent != at);
    if (s.joint.parent > at) --s.joint.parent;
  }
}

int Find(const std::vector<NewJoint>& spec, const std::string& name) {
  for (size_t i = 0; i < spec.size(); ++i) {
    if (!spec[i].joint.end_site && spec[i].joint.name == name) return static_cast<int>(i);
  }
  assert(false && "joint not found");
  return -1;
}

}  // namespace

Motion SplitBone(const Motion& in, const std::string& child, const std::string& name, const motion::EulerOrder& order) {
  std::vector<NewJoint> spec = Identity(in);
  const int c = Find(spec, child);
  NewJoint n;
  n.joint.name = name;
  n.joint.parent = spec[static_cast<size_t>(c)].joint.parent;
  n.joint.offset = 0.5 * spec[static_cast<size_t>(c)].joint.offset;
  n.joint.channels = RotationChannels(order);
  spec[static_cast<size_t>(c)].joint.offset *= 0.5;
  InsertAt(&spec, c, n);
  spec[static_cast<size_t>(c + 1)].joint.parent = c;
  return Rebuild(in, spec);
}

Motion AddLeaf(const Motion& in, const std::string& parent, const std::string& name, const Eigen::Vector3d& offset,
               const motion::EulerOrder& order) {
  std::vector<NewJoint> spec = Identity(in);
  const int p = Find(spec, parent);
  for (size_t i = 0; i < spec.size(); ++i) {
    if (spec[i].joint.end_site && spec[i].joint.parent == p) {
      EraseAt(&spec, static_cast<int>(i));
      break;
    }
  }
  // Insert after the parent's subtree.
  int at = p + 1;
  while (at < static_cast<int>(spec.size())) {
    int a = spec[static_cast<size_t>(at)].joint.parent;
    while (a > p) a = spec[static_cast<size_t>(a)].joint.parent;
    if (a != p) break;
    ++at;
  }
  NewJoint leaf;
  leaf.joint.name = name;
  leaf.joint.parent = p;
  leaf.joint.offset = offset;
  leaf.joint.channels = RotationChannels(order);
  InsertAt(&spec, at, leaf);
  NewJoint site;
  site.joint.name = name + "_End";
  site.joint.parent = at;
  site.joint.end_site = true;
  site.joint.offset = 0.5 * offset;
  InsertAt(&spec, at + 1, site);
  return Rebuild(in, spec);
}

Motion PruneToEndSite(const Motion& in, const std::string& name, double offset_scale) {
  std::vector<NewJoint> spec = Identity(in);
  const int j = Find(spec, name);
  // Remove descendants (contiguous after j), then turn j into an End Site.
  while (j + 1 < static_cast<int>(spec.size())) {
    int a = spec[static_cast<size_t>(j + 1)].joint.parent;
    while (a > j) a = spec[static_cast<size_t>(a)].joint.parent;
    if (a != j) break;
    spec.erase(spec.begin() + j + 1);
    for (NewJoint& s : spec) {
      if (s.joint.parent > j + 1) --s.joint.parent;
    }
  }
  NewJoint& n = spec[static_cast<size_t>(j)];
  n.joint.end_site = true;
  n.joint.channels.clear();
  n.joint.offset *= offset_scale;
  n.joint.name = spec[static_cast<size_t>(n.joint.parent)].joint.name + "_End";
  n.source = -1;
  return Rebuild(in, spec);
}

Motion SetRotationOrder(const Motion& in, const motion::EulerOrder& order) {
  std::vector<NewJoint> spec = Identity(in);
  for (NewJoint& n : spec) {
    std::vector<Channel> channels;
    int nrot = 0;
    for (Channel c : n.joint.channels) {
      if (motion::IsRotation(c)) {
        ++nrot;
      } else {
        channels.push_back(c);
      }
    }
    if (nrot != 3) continue;
    for (Channel c : RotationChannels(order)) channels.push_back(c);
    n.joint.channels = channels;
  }
  return Rebuild(in, spec);
}

Motion AddTurn(const Motion& in, double start_s, double yaw_rate_rad_s) {
  Motion m = in;
  const motion::Joint& root = m.skeleton.joint(0);
  int pos[3] = {-1, -1, -1}, rot[3] = {-1, -1, -1};
  motion::EulerOrder order{};
  int nrot = 0;
  for (size_t k = 0; k < root.channels.size(); ++k) {
    const Channel c = root.channels[k];
    const int column = root.first_channel + static_cast<int>(k);
    if (motion::IsRotation(c)) {
      order[static_cast<size_t>(nrot)] = motion::ChannelAxis(c);
      rot[nrot++] = column;
    } else {
      pos[motion::ChannelAxis(c)] = column;
    }
  }
  assert(nrot == 3 && pos[0] >= 0 && pos[1] >= 0 && pos[2] >= 0);
  const Eigen::Isometry3d X_WS = m.X_WS();
  const int start = static_cast<int>(std::ceil(start_s / m.clip.frame_time));
  if (start >= m.clip.num_frames) return m;
  auto root_pose = [&](int f) {  // X_WR of the root joint in frame f
    const std::span<const double> v = m.clip.frame(f);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(v[static_cast<size_t>(pos[0])], v[static_cast<size_t>(pos[1])], v[static_cast<size_t>(pos[2])]);
    X.linear() = motion::EulerToMatrix(order, Eigen::Vector3d(v[static_cast<size_t>(rot[0])], v[static_cast<size_t>(rot[1])],
                                                             v[static_cast<size_t>(rot[2])]));
    return Eigen::Isometry3d(X_WS * X);
  };
  Eigen::Vector3d pivot = root_pose(start).translation();
  pivot.z() = 0;
  for (int f = start; f < m.clip.num_frames; ++f) {
    const double yaw = yaw_rate_rad_s * (f - start) * m.clip.frame_time;
    const Eigen::Isometry3d turn =
        Eigen::Translation3d(pivot) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(-pivot);
    const Eigen::Isometry3d X_SR = X_WS.inverse() * turn * root_pose(f);
    double* v = m.clip.values.data() + static_cast<std::ptrdiff_t>(f) * m.clip.num_channels;
    for (int a = 0; a < 3; ++a) v[pos[a]] = X_SR.translation()[a];
    const Eigen::Vector3d angles = motion::MatrixToEuler(X_SR.linear(), order);
    for (int a = 0; a < 3; ++a) v[rot[a]] = angles[a];
  }
  // Keep the rotation channels continuous (MatrixToEuler wraps to (-pi, pi]).
  for (int a = 0; a < 3; ++a) motion::UnwrapAngles(m.clip.values.data() + rot[a], m.clip.num_frames, m.clip.num_channels);
  return m;
}

Motion Bent(const Motion& in, double heading_yaw, const std::function<double(double)>& yaw) {
  const int root = motion::MeasureBody({in.skeleton, in.clip}, in.X_WS()).body_root;
  const int n = in.clip.num_frames;
  std::vector<Eigen::Isometry3d> X_WJ;
  auto root_xy = [&](int f) {
    motion::ComputeWorldTransforms(in.skeleton, in.clip.frame(f), in.X_WS(), &X_WJ);
    return Eigen::Vector2d(X_WJ[static_cast<size_t>(root)].translation().head<2>());
  };
  const Eigen::Vector2d p0 = root_xy(0);
  const Eigen::Vector2d h(std::cos(heading_yaw), std::sin(heading_yaw));
  std::vector<Eigen::Isometry3d> T(static_cast<size_t>(n));
  Eigen::Vector2d on_path = p0;  // the path point at the distance walked, integrated
  double s_prev = 0;
  for (int f = 0; f < n; ++f) {
    const double t = f * in.clip.frame_time;
    const double s = (root_xy(f) - p0).dot(h);  // distance walked
    const double a = yaw(t), a_mid = yaw(t - 0.5 * in.clip.frame_time);
    if (f > 0) on_path += (s - s_prev) * (Eigen::Rotation2Dd(a_mid) * h);
    s_prev = s;
    const Eigen::Vector2d on_line = p0 + s * h;
    T[static_cast<size_t>(f)] = Eigen::Translation3d(on_path.x(), on_path.y(), 0.0) *
                                Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                                Eigen::Translation3d(-on_line.x(), -on_line.y(), 0.0);
  }
  Expected<Motion> out = motion::TransformBodyRoot(in, root, T);
  assert(out.ok());
  return std::move(out).value();
}

Motion Curved(const Motion& in, double heading_yaw, double yaw_rate_rad_s) {
  return Bent(in, heading_yaw, [yaw_rate_rad_s](double t) { return yaw_rate_rad_s * t; });
}

Motion CmuLikeRig(const Motion& walk) {
  const motion::EulerOrder zyx = {2, 1, 0};
  Motion m = SetRotationOrder(walk, zyx);
  m = SplitBone(m, "LeftUpLeg", "LHipJoint", zyx);
  m = SplitBone(m, "RightUpLeg", "RHipJoint", zyx);
  m = SplitBone(m, "Spine", "LowerBack", zyx);
  m = SplitBone(m, "Head", "Neck1", zyx);
  for (const std::string side : {"Left", "Right"}) {
    const double s = side == "Left" ? 1.0 : -1.0;
    m = AddLeaf(m, side + "Hand", side + "FingerBase", {s * 0.04, 0, 0}, zyx);
    m = AddLeaf(m, side + "FingerBase", side + "HandIndex1", {s * 0.03, 0, 0}, zyx);
    m = AddLeaf(m, side + "Hand", std::string(1, side[0]) + "Thumb", {s * 0.02, 0, 0.02}, zyx);
  }
  Expected<Motion> out = motion::ConvertConventions(m, {motion::LengthUnit::kCmu, motion::UpAxis::kY});
  assert(out.ok());
  return std::move(out).value();
}

Motion NineteenJointRig(const Motion& walk) {
  Motion m = PruneToEndSite(walk, "LeftToeBase");
  m = PruneToEndSite(m, "RightToeBase");
  Expected<Motion> out = motion::ConvertConventions(m, {motion::LengthUnit::kMetre, motion::UpAxis::kZ});
  assert(out.ok());
  return std::move(out).value();
}

std::vector<motion::Motion> OtherRigs(const motion::Motion& walk) { return {CmuLikeRig(walk), NineteenJointRig(walk)}; }

}  // namespace gaitspace::testing
