// The controller interface of the forward-simulation tier (DESIGN §4 tier 3): joint torques and
// an optional root assist wrench from the simulated state and the reference at the same time.
//
// A rollout (rollout.h) calls, per control step, after mj_step1 (so positions, velocities, the
// mass matrix qM, bias forces qfrc_bias, passive forces and the contact list of `d` are
// current), Controller::Compute; it then clamps the joint torques to the humanoid's limits,
// writes torques and the root wrench to qfrc_applied and calls mj_step2. Controllers never
// clamp themselves and never touch the model or data: the rollout owns both.
//
// Conventions (MuJoCo's free joint): root dofs 0-2 are the world-frame translation of the root
// body, 3-5 its rotation in its own frame, so a root wrench [F; T] (the free joint's rows of
// qfrc_applied) is a world force F (N) at the root body origin and a torque T (N m) in the root
// body frame. The assist force of the metrics is |F|, the assist torque |T|.
#pragma once

#include <string_view>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "gaitspace/base/expected.h"
#include "gaitspace/physics/humanoid.h"

namespace gaitspace::controllers {

// The reference at the current control time (interpolated between reference frames when the
// control and reference rates differ: rollout.h).
struct ReferenceSample {
  double time_s = 0;
  Eigen::VectorXd qpos;  // (nq)
  Eigen::VectorXd qvel;  // (nv)
  Eigen::VectorXd qacc;  // (nv)
};

struct ControlOutput {
  Eigen::VectorXd joint_torque;                                        // (nv) N m; root rows 0
  Eigen::Matrix<double, 6, 1> root_wrench = Eigen::Matrix<double, 6, 1>::Zero();  // [F_W; T_B], see top
  // Diagnostics, for the trace: contact points the controller planned with (0 if it does not
  // model contact) and the sum of their planned forces (N, world).
  int planned_contacts = 0;
  Eigen::Vector3d planned_contact_force = Eigen::Vector3d::Zero();
  // The accelerations the controller planned for this step (nv), or empty if it plans none:
  // the rollout compares them with what MuJoCo then simulates (RolloutResult::plan_gap_rms).
  Eigen::VectorXd planned_qacc;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  // Once per rollout, at the initial state (after mj_forward), e.g. to set per-dof gains from
  // the mass matrix. `m` is the rollout's private copy of the model: a controller may edit its
  // dof_damping (stable PD puts its damping gains there); the rollout counts dof_damping above
  // the original model's as controller torque and reruns mj_forward afterwards.
  virtual Status Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) = 0;
  // One control step (see top). `out->joint_torque` arrives sized nv; write every entry.
  virtual Status Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference, ControlOutput* out) = 0;
};

// Joint-space PD gains as a natural frequency and damping ratio per unit of each dof's own
// inertia: K_p,i = omega^2 I_i, K_d,i = 2 zeta omega I_i, I_i = max(M_ii(q_0), inertia_floor)
// (M_ii: the dof's diagonal of the joint-space inertia at the first reference state, armature
// included). Scaling by I_i gives every dof the same response time; the floor stops light distal
// dofs (head twist, wrists) from getting gains that do nothing against contact.
struct PdGains {
  double omega = 15.0;         // rad/s, > 0; see the controller's header for the default's reason
  double zeta = 1.0;           // damping ratio, >= 0
  double inertia_floor = 0.05;  // kg m^2, >= 0
  bool IsValid(std::string* error) const;
};

// e = q_ref (-) q in velocity coordinates (mj_differentiatePos: world translation and local
// rotation vectors for the free joint, rotation vectors for balls, differences for hinges).
// err: (nv).
void PositionError(const mjModel* m, const double* qpos, const double* qpos_ref, double* err);

// diag(M) at the state `d` (qM current): (nv).
Eigen::VectorXd InertiaDiagonal(const mjModel* m, const mjData* d);

// K_p and K_d of `gains` for inertias `inertia` (nv): each (nv).
void GainsFromInertia(const PdGains& gains, const Eigen::VectorXd& inertia, Eigen::VectorXd* kp, Eigen::VectorXd* kd);

}  // namespace gaitspace::controllers
