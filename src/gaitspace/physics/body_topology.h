// Body topology: which body segment each joint of a humanoid rig belongs to, found from the
// shape of the joint tree and the clip's motion, so that any reasonable humanoid rig works
// (joint names are not used).
//
// Rules (samples = the frames of a clip or a sampled gait, world Z up):
//  - The body is the subtree of motion::MeasureBody's body_root; its two feet are MeasureBody's
//    two lowest leaves and the pelvis their nearest common ancestor.
//  - Leg: the chain from the pelvis to a foot. Its thigh and shank are the two consecutive
//    bones (after the first, which belongs to the pelvis) with the largest total length; the
//    joint ending the shank is the ankle (foot segment), a joint after it the toe joint (still
//    the foot segment, toe joint class). Bodies between the pelvis and the thigh (e.g. a CMU
//    LHipJoint) belong to the lower trunk and move with the hip.
//  - Trunk and head: the path from the body root to the highest leaf (mean height over the
//    samples) outside the legs. Arms: the two branches off that path whose chains reach
//    farthest (bone length to their deepest leaf); the upper trunk U is the path node where the
//    higher arm branches. Along each arm chain the upper arm and forearm are the two
//    consecutive bones with the largest total length; bodies before them (clavicles) are upper
//    trunk with the shoulder's joint class; the rest is the hand.
//  - Path nodes up to the pelvis: lower trunk; between the pelvis and U: middle trunk; U: upper
//    trunk; after U: head (neck joint class). Any other body takes its parent's segment.
//  - Sides: left is +Z x forward, forward the mean horizontal direction from ankle to toe.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/physics/segment_table.h"

namespace gaitspace::physics {

enum class Side : signed char { kNone = -1, kLeft = 0, kRight = 1 };

// A foot's joints (skeleton indices).
struct FootChain {
  int ankle = -1;  // the foot segment's first joint (end of the shank)
  int toe = -1;    // the toe joint after the ankle, -1 for a one-segment foot
  int leaf = -1;   // the foot's lowest leaf (end site or childless joint)
};

struct BodyTopology {
  int body_root = -1;
  int pelvis = -1;
  int upper_trunk = -1;                // U, where the arms branch
  std::vector<bool> in_body;           // (num_joints): in the body root's subtree
  std::vector<SegmentClass> segment;   // (num_joints); end sites take their parent's
  std::vector<Side> side;              // (num_joints)
  std::vector<JointClass> joint_class;  // (num_joints): what the joint's rotation moves
  std::array<FootChain, 2> feet;       // [0] left, [1] right
  Eigen::Vector3d forward_W = Eigen::Vector3d::UnitX();  // unit, horizontal
  double floor_height_m = 0.0;         // MeasureBody's floor (world Z)
  double standing_height_m = 0.0;      // MeasureBody's estimate
};

// Classifies the body of `samples` (SI units, at least one frame). Errors: no two feet, a leg
// or arm chain too short to hold thigh, shank and foot (upper arm and forearm), fewer than two
// arms.
Expected<BodyTopology> ClassifyBody(const motion::Motion& samples);

}  // namespace gaitspace::physics
