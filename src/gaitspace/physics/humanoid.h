// Humanoid: the MuJoCo model generated from a BVH skeleton (DESIGN §4), and the map between
// BVH frames and MuJoCo qpos.
//
// Bodies are the BVH joint frames exactly, so MuJoCo's forward kinematics equals ours
// (motion/forward_kinematics.h): body pos = the joint's offset in its parent, body quat = the
// joint's reference rotation R_ref for ball joints, identity otherwise. Position channels of
// non-root joints are not simulated: the body pos holds them at their mean over the samples
// (the shared clips' are constant, so FK still matches).
//  - The moving root (motion::MeasureBody's body_root) gets a free joint, qpos = its world pose.
//    Joints above it (e.g. the shared rig's static joint_Root) and outside its subtree get no
//    body: their motion is folded into the free joint's world pose.
//  - A joint with 3 rotation channels gets one ball joint, qpos = quat(R_ref^T R_local): no
//    gimbal lock and no 360 deg wraps (DESIGN §4 pitfalls).
//  - A joint with 1 or 2 rotation channels gets hinges about the channel axes in channel order
//    (MuJoCo composes a body's hinges intrinsically, as BVH does), qpos = the channel angle,
//    wrapped to within pi of the hinge's reference angle (the circular mean over the samples).
//    The `references` rotation of such a joint is not used: two non-commuting hinges cannot
//    carry a fixed rotation between them.
//  - A joint without rotation channels is welded (no joint element). End sites are sites.
// Masses: de Leva (1996) fractions (segment_table.h) of total_mass_kg, segments found by
// topology (body_topology.h); a segment's mass is split over its bodies in proportion to the
// bone length each carries (sole box length for feet). A segment with no body of its own gives
// its mass to the segment it attaches to (middle trunk: half to lower, half to upper trunk;
// hand: forearm; head: upper trunk). Inertias: each bone a solid cylinder of the geom radius,
// feet solid sole boxes, a body with no bone a sphere of water density.
// Geoms: capsules from each joint to its children (visual only), sole boxes on the feet
// (foot_fit.h). Only sole boxes and the floor collide (contype/conaffinity 2/1 against 1/2).
// No actuators: controllers write qfrc_applied within Humanoid::dofs[i].torque_limit_nm.
// Floor: a plane at z = floor_height_m: the option if given, else the file's own floor z = 0
// (mocap is recorded on it), unless the clip's lowest joints (MeasureBody's floor) lie more than
// a quarter of the standing height away from it (a rig placed elsewhere: then that measured
// floor). A walk raised 15 cm or sunk 10 cm therefore keeps its floor and shows as floating or
// penetrating (foot_fit.h bounds the sole depth below the foot joints).
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/physics/body_topology.h"
#include "gaitspace/physics/foot_fit.h"
#include "gaitspace/physics/segment_table.h"

namespace gaitspace::physics {

struct HumanoidOptions {
  double total_mass_kg = 70.0;  // in (0, 1000]
  double timestep_s = 0.001;    // in (0, 0.01]
  double friction = 1.0;        // sliding friction coefficient, in (0, 10]
  double armature = 0.02;       // kg m^2 on every dof, in [0, 10]
  double damping = 0.0;         // N m s/rad on every joint dof (not the root), in [0, 1000]
  double gravity = 9.81;        // m/s^2 along -Z, in [0, 100]
  // World Z of the floor; NaN: by the rule below (z = 0 unless the clip is far from it).
  double floor_height_m = std::numeric_limits<double>::quiet_NaN();
  bool IsValid(std::string* error) const;
};

enum class JointKind : unsigned char {
  kNone,     // not simulated: above the body root or outside its subtree
  kFree,     // the body root: 7 qpos, 6 dofs
  kBall,     // 3 rotation channels: 4 qpos, 3 dofs
  kHinge,    // 1-2 rotation channels: one hinge per channel
  kFixed,    // no rotation channels: welded to its parent
  kEndSite,  // a site in its parent's body
};

// One skeleton joint in the model.
struct HumanoidJoint {
  JointKind kind = JointKind::kNone;
  std::string body_name;  // MuJoCo body (for end sites: the site) name; empty for kNone
  int body_id = -1;       // MuJoCo body id (for end sites: the parent's body); -1 for kNone
  int site_id = -1;       // MuJoCo site id of an end site, else -1
  int qpos_address = -1;  // first qpos of its joint(s), -1 if none
  int dof_address = -1;   // first dof, -1 if none
  int num_dofs = 0;
  Eigen::Matrix3d reference = Eigen::Matrix3d::Identity();  // R_ref (ball joints; free: unused)
  std::vector<int> hinge_columns;       // (num_dofs) clip columns of a kHinge's channels
  std::vector<double> hinge_reference;  // (num_dofs) reference angles, rad
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // body pos in the parent, m
};

struct HumanoidBody {
  std::string name;
  int joint = -1;  // skeleton joint
  SegmentClass segment = SegmentClass::kLowerTrunk;
  Side side = Side::kNone;
  double mass_kg = 0.0;
};

struct HumanoidDof {
  int joint = -1;  // skeleton joint
  JointClass joint_class = JointClass::kRoot;
  double torque_limit_nm = 0.0;  // 0 for the (unactuated) root dofs
};

// A sole contact point: a bottom corner of a sole box.
struct SolePoint {
  int body_id = -1;                               // MuJoCo body
  Eigen::Vector3d p_BP = Eigen::Vector3d::Zero();  // in the body frame, m
};

// p_WP of a sole point from a state whose kinematics are current (xpos, xmat).
inline Eigen::Vector3d SolePointInWorld(const mjData* d, const SolePoint& s) {
  const Eigen::Map<const Eigen::Vector3d> p_WB(d->xpos + 3 * s.body_id);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WB(d->xmat + 9 * s.body_id);
  return p_WB + R_WB * s.p_BP;
}

struct Humanoid {
  std::string mjcf;                  // the generated MJCF document
  motion::Skeleton skeleton;         // the skeleton it was built from (SI)
  BodyTopology topology;
  std::vector<HumanoidJoint> joints;  // (skeleton.num_joints())
  std::vector<HumanoidBody> bodies;   // (nbody): index = MuJoCo body id; [0] is the world
  std::vector<HumanoidDof> dofs;      // (nv)
  std::array<std::vector<SolePoint>, 2> soles;  // [0] left, [1] right: 4 corners per sole box,
                                                // foot box first (8 points with toes, else 4)
  std::array<int, 2> stance_frames = {0, 0};    // samples frame each sole was fitted in
  std::array<FootFit, 2> feet;                  // [0] left, [1] right: the fitted sole boxes
  double floor_height_m = 0.0;                  // world Z of the floor plane
  double total_mass_kg = 0.0;
  int nq = 0, nv = 0, nbody = 0;                // sizes LoadModel checks
  int num_channels = 0;                         // frame size PoseToQpos expects
};

// Builds the humanoid for `samples`' skeleton (SI units; X_WS maps the source axes to world Z
// up) from its frames (a clip or a gait sampled with gait::SampleGait: at least one frame).
// references: (num_joints) fixed rest rotations, e.g. PostureSpace::reference(j); identity
// allowed. Errors: invalid options, a wrong number of references or one that is not a
// rotation, non-finite samples, a rig whose topology is not humanoid (body_topology.h).
Expected<Humanoid> BuildHumanoid(const motion::Motion& samples, const std::vector<Eigen::Matrix3d>& references,
                                 const HumanoidOptions& options);

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Compiles humanoid.mjcf with MuJoCo (from memory) and checks the model's sizes and addresses
// against the humanoid's (nq, nv, nbody, every joint's qpos and dof address).
Expected<MjModelPtr> LoadModel(const Humanoid& humanoid);

// qpos (m->nq) of one BVH frame: channels (num_channels), SI, the same source frame X_WS as
// the samples. The model must come from LoadModel(humanoid).
void PoseToQpos(const Humanoid& humanoid, const mjModel* m, std::span<const double> channels,
                const Eigen::Isometry3d& X_WS, double* qpos);

// The inverse: overwrites the rotation channels of simulated joints and the body root's
// channels in `channels` (num_channels; other values, e.g. fixed position channels and joints
// above the root, are kept as given: pass a frame of the samples). Needs the body root to have
// either no channels of a kind or all three, and static joints above it (as passed in).
// Euler angles are chosen nearest to the values passed in, so a sequence stays continuous.
// False if the root's channel layout cannot express the pose.
bool QposToPose(const Humanoid& humanoid, const mjModel* m, const double* qpos, const Eigen::Isometry3d& X_WS,
                std::span<double> channels);

}  // namespace gaitspace::physics
