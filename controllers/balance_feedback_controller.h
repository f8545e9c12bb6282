// SIMBICON-style balance feedback (Yin, Loken & van de Panne 2007) as reference modulation
// around the default tracker (as Lee, Kim & Lee 2010 did around theirs): the inner whole-body
// controller (whole_body_controller.h) tracks a reference whose swing hip is turned so the swing
// foot lands where balance needs it.
//
// Per control step:
//  1. Stance: the foot whose sole boxes MuJoCo has in contact with the floor; both or neither
//     keep the last stance (the first is the foot lower in the reference). The other foot swings;
//     s_t, the time since its swing began, ramps the feedback in: h = smoothstep(s_t / ramp_s).
//  2. Errors of the root (the free joint) relative to the stance foot, horizontal, simulated
//     minus reference: dp = (p_root - p_stance) - (p_root,ref - p_stance,ref), dv = v_root -
//     v_root,ref; split into sagittal (along the reference root's horizontal velocity, the
//     walking direction) and coronal parts.
//  3. SIMBICON's theta = theta_0 + c_d d + c_v v on the swing hip: w = c_d dp + c_v dv per part
//     (gains below), and the swing thigh's reference world rotation is turned by the rotation
//     vector h (w x up), clamped to max_angle_rad: a body ahead of (or faster than) the
//     reference swings the foot further ahead, to catch it. The hip's reference velocity and
//     acceleration are kept (the turn changes slowly).
//  4. The inner controller tracks the modulated reference; its torques and root wrench are the
//     output (assist as ForwardOptions says; the balance test is assist off).
// Gains (defaults): Lee et al. 2010's per-style ranges are c_d 0.2-1.2 sagittal, 0.2-0.3
// coronal, c_v 0-0.1 sagittal, 0.2-0.3 coronal (rad/m, rad s/m); the defaults take the middle
// of the coronal ranges and c_d 0.5, c_v 0.1 sagittal (SIMBICON's walk: c_v 0.2, c_d 0-2.2).
// Measured survival: docs/controllers.md.
#pragma once

#include <array>
#include <memory>

#include "controllers/controller.h"
#include "controllers/whole_body_controller.h"

namespace gaitspace::controllers {

struct BalanceFeedbackOptions {
  double sagittal_position_gain = 0.5;   // c_d, rad/m, >= 0
  double sagittal_velocity_gain = 0.1;   // c_v, rad s/m, >= 0
  double coronal_position_gain = 0.25;   // rad/m, >= 0
  double coronal_velocity_gain = 0.25;   // rad s/m, >= 0
  double ramp_s = 0.1;                   // feedback ramp at the start of a swing, > 0
  double max_angle_rad = 0.5;            // clamp of the swing-hip turn, in (0, pi/2]
  // SIMBICON's torso control: a root-orientation PD torque T = k_p e + k_d (w_ref - w) (root
  // frame) applied to the root through the stance hip (the thigh gets -T), on top of the
  // tracker's torques. Off by default: with Yin et al.'s 1000 N m/rad and 100 N m s/rad the
  // unassisted walks fell sooner (normal_001 / elderly_001 / active_001: 1.26 / 1.38 / 0.76 s
  // against 1.43 / 2.41 / 0.78 s with foot placement alone): the tracker already steers the
  // root through its contact forces, and the extra hip torque fights that plan.
  double torso_kp = 0.0;                 // N m/rad, >= 0
  double torso_kd = 0.0;                 // N m s/rad, >= 0
  WholeBodyOptions tracker;              // the inner controller
  bool IsValid(std::string* error) const;
};

class BalanceFeedbackController : public Controller {
 public:
  explicit BalanceFeedbackController(const BalanceFeedbackOptions& options = {});
  std::string_view name() const override {
    return options_.tracker.assist ? "balance_feedback" : "balance_feedback_unassisted";
  }
  Status Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) override;
  Status Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference, ControlOutput* out) override;
  int stance() const { return stance_; }                               // 0 left, 1 right
  const Eigen::Vector3d& last_turn() const { return turn_; }          // world rotation vector, rad

 private:
  BalanceFeedbackOptions options_;
  WholeBodyController inner_;
  std::vector<char> side_of_body_;     // (nbody) 0, or 1 + side of a sole box's body
  std::array<int, 2> foot_body_{};     // MuJoCo bodies of the feet (ankle joints)
  std::array<int, 2> hip_body_{};      // MuJoCo bodies of the thighs (hip joints)
  std::array<int, 2> hip_qpos_{};      // qpos address of each hip's ball joint
  std::array<int, 2> hip_dof_{};       // dof address of each hip's ball joint
  int root_body_ = -1;
  int stance_ = -1;
  double swing_start_s_ = 0;
  Eigen::Vector3d turn_ = Eigen::Vector3d::Zero();
  physics::MjDataPtr d_ref_;           // the reference's kinematics
  ReferenceSample modulated_;
};

}  // namespace gaitspace::controllers
