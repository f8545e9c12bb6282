#include "gaitspace/motion/walker_skeleton.h"

#include <cassert>
#include <cstdio>
#include <utility>
#include <vector>

namespace gaitspace::motion {

namespace {

// Fractions of stature. From Drillis & Contini (see the header) unless noted.
constexpr double kHipHeight = 0.530;
constexpr double kThigh = 0.245;  // 0.530 - 0.285
constexpr double kShank = 0.246;  // 0.285 - 0.039
constexpr double kAnkleHeight = 0.039;
constexpr double kShoulderHeight = 0.818;
constexpr double kChinHeight = 0.870;
constexpr double kShoulderHalfWidth = 0.259 / 2;
constexpr double kUpperArm = 0.186;
constexpr double kForearm = 0.146;
constexpr double kHand = 0.108;
constexpr double kFootLength = 0.152;
constexpr double kFootWidth = 0.055;
// Not in the table: the hip joint centres sit medial to the trochanters, about half the
// bitrochanteric width (0.191 H) apart (~17 cm for a 1.75 m adult).
constexpr double kHipHalfSpacing = 0.5 * 0.191 / 2;
// Not in the table: the ankle lies 22% of the foot length in front of the heel and the toe
// joint 72%. The toe joint sits on the sole line, under the ball: the forefoot rocker rolls
// the foot about it, and an axis above the floor would drag the rising heel backward along the
// floor (by the axis height times the pitch) instead of lifting it cleanly.
constexpr double kHeelBack = 0.22 * kFootLength;
constexpr double kToeJointForward = (0.72 - 0.22) * kFootLength;
constexpr double kToeTipForward = (1.0 - 0.22) * kFootLength;
constexpr double kToeJointHeight = 0.0;  // fraction of stature
// Our choice for the trunk chain (no joint of it is in the table): lumbar joint 0.05 H above
// the hips, chest 0.10 H above that, neck at shoulder height, head at chin height, top of the
// head at H; the clavicle starts 0.02 H below and 0.02 H beside the neck base.
constexpr double kSpine = 0.05;
constexpr double kChest = 0.10;
constexpr double kClavicleDrop = 0.02;
constexpr double kClavicleSide = 0.02;

Joint MakeJoint(std::string name, int parent, Eigen::Vector3d offset, bool root = false) {
  Joint j;
  j.name = std::move(name);
  j.parent = parent;
  j.offset = offset;
  if (root) {
    j.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                  Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  } else {
    j.channels = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  }
  return j;
}

Joint MakeEndSite(const std::vector<Joint>& joints, int parent, Eigen::Vector3d offset) {
  Joint j;
  j.name = joints[static_cast<size_t>(parent)].name + "_End";
  j.parent = parent;
  j.offset = offset;
  j.end_site = true;
  return j;
}

}  // namespace

bool WalkerDimensions::IsValid(std::string* error) const {
  if (!(stature_m >= 0.5 && stature_m <= 2.5)) {
    if (error) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "stature_m = %g is outside [0.5, 2.5] m", stature_m);
      *error = buf;
    }
    return false;
  }
  return true;
}

WalkerFoot MakeWalkerFoot(const WalkerDimensions& body) {
  const double h = body.stature_m;
  WalkerFoot f;
  f.ankle_height_m = kAnkleHeight * h;
  f.heel_back_m = kHeelBack * h;
  f.toe_joint_forward_m = kToeJointForward * h;
  f.toe_joint_height_m = kToeJointHeight * h;
  f.toe_tip_forward_m = kToeTipForward * h;
  f.half_width_m = kFootWidth * h / 2;
  return f;
}

std::array<WalkerSolePoint, 4> WalkerSolePoints(const WalkerDimensions& body) {
  const WalkerFoot f = MakeWalkerFoot(body);
  const double toe_length = f.toe_tip_forward_m - f.toe_joint_forward_m;
  return {WalkerSolePoint{"heel", FootSegment::kFoot, {0, -f.ankle_height_m, -f.heel_back_m}},
          WalkerSolePoint{"ball+X", FootSegment::kToeBase, {f.half_width_m, -f.toe_joint_height_m, 0}},
          WalkerSolePoint{"ball-X", FootSegment::kToeBase, {-f.half_width_m, -f.toe_joint_height_m, 0}},
          WalkerSolePoint{"toe tip", FootSegment::kToeBase, {0, -f.toe_joint_height_m, toe_length}}};
}

Skeleton MakeWalkerSkeleton(const WalkerDimensions& body) {
  assert(body.IsValid(nullptr));
  const double h = body.stature_m;
  const WalkerFoot foot = MakeWalkerFoot(body);
  std::vector<Joint> j;
  auto add = [&j](Joint joint) {
    j.push_back(std::move(joint));
    return static_cast<int>(j.size()) - 1;
  };
  const int hips = add(MakeJoint("Hips", -1, {0, kHipHeight * h, 0}, /*root=*/true));
  const int spine = add(MakeJoint("Spine", hips, {0, kSpine * h, 0}));
  const int chest = add(MakeJoint("Spine1", spine, {0, kChest * h, 0}));
  const double neck_rise = kShoulderHeight - kHipHeight - kSpine - kChest;
  const int neck = add(MakeJoint("Neck", chest, {0, neck_rise * h, 0}));
  const int head = add(MakeJoint("Head", neck, {0, (kChinHeight - kShoulderHeight) * h, 0}));
  add(MakeEndSite(j, head, {0, (1.0 - kChinHeight) * h, 0}));
  for (const double side : {1.0, -1.0}) {  // +X is the character's left
    const std::string s = side > 0 ? "Left" : "Right";
    const int clavicle =
        add(MakeJoint(s + "Shoulder", chest, {side * kClavicleSide * h, (neck_rise - kClavicleDrop) * h, 0}));
    const int arm =
        add(MakeJoint(s + "Arm", clavicle, {side * (kShoulderHalfWidth - kClavicleSide) * h, kClavicleDrop * h, 0}));
    const int forearm = add(MakeJoint(s + "ForeArm", arm, {side * kUpperArm * h, 0, 0}));
    const int hand = add(MakeJoint(s + "Hand", forearm, {side * kForearm * h, 0, 0}));
    add(MakeEndSite(j, hand, {side * kHand * h, 0, 0}));
  }
  for (const double side : {1.0, -1.0}) {
    const std::string s = side > 0 ? "Left" : "Right";
    const int thigh = add(MakeJoint(s + "UpLeg", hips, {side * kHipHalfSpacing * h, 0, 0}));
    const int shank = add(MakeJoint(s + "Leg", thigh, {0, -kThigh * h, 0}));
    const int ankle = add(MakeJoint(s + "Foot", shank, {0, -kShank * h, 0}));
    const int toe = add(
        MakeJoint(s + "ToeBase", ankle, {0, foot.toe_joint_height_m - foot.ankle_height_m, foot.toe_joint_forward_m}));
    add(MakeEndSite(j, toe, {0, -foot.toe_joint_height_m, foot.toe_tip_forward_m - foot.toe_joint_forward_m}));
  }
  Expected<Skeleton> skeleton = Skeleton::Create(std::move(j));
  assert(skeleton.ok());
  return std::move(skeleton).value();
}

}  // namespace gaitspace::motion
