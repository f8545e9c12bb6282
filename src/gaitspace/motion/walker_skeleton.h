// The procedural walker's built-in reference skeleton.
//
// 21 joints with common (Mixamo-like) rig names, in the BVH source frame of a typical cm/Y-up
// file: Y up, the character faces +Z, so +X is the character's left. The rest pose is a T-pose
// standing on the floor y = 0 (soles flat), with identity joint frames (every joint's axes are
// the source axes in rest). Offsets are in metres, the Motion convention (motion.h).
//
//   Hips  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
//   every other joint  CHANNELS 3 Zrotation Xrotation Yrotation
//   Hips - Spine - Spine1 - Neck - Head - [End Site]
//               Spine1 - {Left,Right}Shoulder - Arm - ForeArm - Hand - [End Site]
//   Hips - {Left,Right}UpLeg - Leg - Foot - ToeBase - [End Site at the toe tip, on the sole]
//   (ToeBase, the toe joint, lies on the sole line under the ball of the foot)
//
// Hips sits at hip-joint height, midway between the hip joints. Segment lengths are fractions
// of stature H from Drillis & Contini's segment-length table (Drillis, Contini & Bluestein 1964,
// "Body segment parameters", as reproduced in Winter, "Biomechanics and Motor Control of Human
// Movement", 4th ed. 2009, Fig. 4.1): hip joint 0.530 H above the floor, knee 0.285 H, ankle
// 0.039 H (so thigh 0.245 H, shank 0.246 H), shoulder 0.818 H, chin 0.870 H, shoulder width
// 0.259 H, upper arm 0.186 H, forearm 0.146 H, hand 0.108 H, foot length 0.152 H, foot width
// 0.055 H. Ratios the table lacks are stated in walker_skeleton.cc.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "gaitspace/motion/skeleton.h"

namespace gaitspace::motion {

struct WalkerDimensions {
  double stature_m = 1.75;  // standing height, metres, in [0.5, 2.5]; every length scales with it

  // False (with a message naming the field) when a field is out of range.
  bool IsValid(std::string* error) const;
};

// Foot geometry in the Foot (ankle) joint's frame. The foot has two segments: Foot (ankle to
// the toe joint) and ToeBase (the toes, hinged at the metatarsophalangeal joint). With the toes
// straight (ToeBase at rest) the sole is the plane y = -ankle_height_m of the Foot frame.
struct WalkerFoot {
  double ankle_height_m = 0.0;       // ankle joint above the sole
  double heel_back_m = 0.0;          // heel behind the ankle, along the foot
  double toe_joint_forward_m = 0.0;  // toe (metatarsophalangeal) joint ahead of the ankle
  double toe_joint_height_m = 0.0;   // toe joint above the sole (0: on the sole line)
  double toe_tip_forward_m = 0.0;    // toe tip (the ToeBase end site) ahead of the ankle
  double half_width_m = 0.0;         // half the foot's width at the ball
};

WalkerFoot MakeWalkerFoot(const WalkerDimensions& body = {});

// Which segment a sole point is fixed to.
enum class FootSegment { kFoot, kToeBase };

// A sole contact point, in the frame of the joint of its segment (Foot or ToeBase).
struct WalkerSolePoint {
  const char* name;  // "heel", "ball+X", "ball-X", "toe tip"
  FootSegment segment;
  Eigen::Vector3d position;  // m
};

// The sole contact points: the heel (on Foot), the ball under the toe joint on either side and
// the toe tip (the ToeBase end site), both on ToeBase, so a foot that rolls over its toe joint
// keeps them on the floor. With the foot flat and the toes straight they all lie on the floor
// plane together.
std::array<WalkerSolePoint, 4> WalkerSolePoints(const WalkerDimensions& body = {});

// The skeleton for `body` (which must be valid); offsets in metres.
Skeleton MakeWalkerSkeleton(const WalkerDimensions& body = {});

}  // namespace gaitspace::motion
