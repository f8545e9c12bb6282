// Sole boxes: each foot's collision boxes fitted to the frame where it stands flat.
//
// The data pivots about the toe joint a few cm above the floor (shared clips: 4.2-4.9 cm), so
// the boxes are built down to the floor, not around the bones. Rule, per foot:
//  - Stance frame (FlatStanceFrame): of the frames where the foot stands flat (ankle and toe
//    joint, or the leaf for a one-segment foot, both within kFlatBand of stature of their own
//    low levels and both slower than kFlatSpeed statures per second), the one whose foot is
//    oriented most like their mean (the floor's normal in the ankle's frame): one frame that
//    is typical of all the stance, not the lowest one (a long take's lowest frame can be a
//    foot rolled onto its heel). Without flat frames: the frame minimising the ankle's height
//    plus the toe joint's.
//  - In that frame, the sole is horizontal at z_sole, its long axis the
//    horizontal direction from the ankle to the toe joint (leaf). Footprint: from the heel,
//    kHeelBack foot lengths behind the ankle, to the toe tip, the farther of the foot's leaf
//    and kToeTipForward foot lengths ahead of the ankle; the foot box ends at the toe joint and
//    the toe box covers the rest. A foot whose toe joint bends by less than kRigidToeDeg over
//    the samples (ToeBendRangeDeg: a toe joint the data does not animate) is taken as one
//    without, its toe joint as its leaf (it sits at the ball). So is a foot whose toes bend
//    but not with the floor: fitted both ways, the toe boxes' sole depth (the kDepthPercentile
//    over the samples of the deepest corner below floor_z) exceeds the rigid sole's by more
//    than kToeDepthMargin of stature, on the mean over both feet (FitFeet; the CMU take's toes turn down through the floor at push-off:
//    5.4 / 4.1 cm against 1.1 / 1.5 cm rigid, margin 2.2 cm; the toe boxes of the 28 + 14
//    Bandai takes at most 1.3 cm deeper than rigid, margin ~2.0 cm). A foot
//    without a toe joint is rigid: its one box ends at the farther of the leaf and the ball of
//    the foot (kBallForward ahead of the ankle), where a real foot bends as the heel rises.
//    Foot length = kFootLength x standing height; width = kFootWidth / kFootLength of the
//    footprint length. Drillis, Contini & Bluestein (1964) foot
//    length 0.152 H and width 0.055 H (as in Winter 2009, Fig. 4.1); ankle 22% and toe tip
//    78% of the foot length from the heel as in the procedural walker (walker_skeleton.cc).
//  - z_sole = floor_z, kept between kMinSoleDepth and kMaxSoleDepth x stature below the lower of
//    the ankle and toe joints: a rig pivots its foot a few cm above the sole (shared clips:
//    4.2-4.9 cm, 0.03 of stature), never decimetres; so a walk that floats or sinks keeps a
//    plausible foot and shows its error at the soles instead of growing or losing a platform.
//  - Heights: the foot box reaches from z_sole up to the ankle, the toe box up to the toe
//    joint (at least 1 cm each).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/physics/body_topology.h"

namespace gaitspace::physics {

inline constexpr double kFootLength = 0.152;    // of stature (Drillis et al. 1964)
inline constexpr double kFootWidth = 0.055;     // of stature (Drillis et al. 1964)
inline constexpr double kHeelBack = 0.22;       // of foot length, heel behind the ankle
inline constexpr double kToeTipForward = 0.78;  // of foot length, toe tip ahead of the ankle
// Ball of the foot (metatarsal heads) ahead of the ankle: ~0.73 of foot length from the heel
// (a round anatomical figure, not from one source) minus kHeelBack.
inline constexpr double kBallForward = 0.51;
inline constexpr double kMinBoxHeight = 0.01;   // m
inline constexpr double kMinSoleDepth = 0.005;  // m below the lowest foot joint
inline constexpr double kMaxSoleDepth = 0.045;  // of stature below the lowest foot joint
inline constexpr double kFlatBand = 0.015;      // of stature above a joint's low level: flat
inline constexpr double kRigidToeDeg = 10.0;    // toes bending less than this are a rigid foot
inline constexpr double kFlatSpeed = 0.1;       // statures per second: still
inline constexpr double kDepthPercentile = 0.95;  // of frames, for a fit's sole depth
inline constexpr double kToeDepthMargin = 0.012;  // of stature: toes digging deeper are rigid

struct SoleBox {
  int joint = -1;                                         // skeleton joint whose body holds it
  Eigen::Isometry3d X_BG = Eigen::Isometry3d::Identity();  // box centre and axes in that body
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();    // m; x along the foot, z up
  // The 4 bottom corners in the body frame: (3 x 4).
  Eigen::Matrix<double, 3, 4> BottomCorners() const;
};

struct FootFit {
  int stance_frame = 0;        // frame of the samples the boxes were fitted in
  std::vector<SoleBox> boxes;  // foot box, then toe box if the foot has a toe joint
  double footprint_m = 0.0;    // heel to toe tip
};

// How far the toes bend over `samples` (range of the toe's rotation in the foot's frame about
// its hinge, deg); 0 for a foot without a toe joint.
double ToeBendRangeDeg(const motion::Motion& samples, const FootChain& foot);

// The frame of `samples` the foot's soles are fitted in (the stance frame of the rule above).
int FlatStanceFrame(const motion::Motion& samples, const FootChain& foot, double stature_m);

// Fits the sole boxes of one foot (see the rule above). samples: SI units; floor_z: world Z of
// the floor; stature_m > 0.
FootFit FitFoot(const motion::Motion& samples, const FootChain& foot, const Eigen::Vector3d& forward_W,
                double floor_z, double stature_m);

// Both feet of one rig (left, right), of one kind: where toes bend on both, both get toe boxes
// or both are rigid, by the mean of their toe boxes' excess depth (one foot's own excess can
// sit at the margin and flip with how the clip is sampled: a raw blend's right foot read
// 2.11 cm at 4 strides and 1.90 at 10, margin 2.01, its left 1.85 / 1.80).
std::array<FootFit, 2> FitFeet(const motion::Motion& samples, const std::array<FootChain, 2>& feet,
                               const Eigen::Vector3d& forward_W, double floor_z, double stature_m);

}  // namespace gaitspace::physics
