// Tier 2 of DESIGN §4: contact-consistent inverse dynamics of the reference alone.
//
// Per frame, with (q, v, a) = the reference's qpos, qvel, qacc:
//  1. tau = M(q) a + c(q, v): mj_inverse on a copy of the model without armature, damping or
//     constraints (DESIGN §4: controller damping and armature are not physics).
//  2. Contact candidates: sole points (humanoid.h) within contact_band_m of the floor. One whose
//     horizontal speed is at most max_slide_mps sticks: it gets a friction pyramid of
//     `pyramid_edges` unit edges n + mu t_j. A faster one slides: Coulomb friction lets it push
//     only along n - mu_k v_hat, against its slide (one column; Stewart & Trinkle 1996), so a
//     dragged foot can carry load while braking the drag, and a loaded foot skating the wrong
//     way cannot supply what the body needs. A point that, in one contact (consecutive frames
//     in the band), stays within slip_allowance_m of where it is slowest (its plant, if it
//     slows to a stick there) sticks whatever its speed: a heel settling after heel strike
//     slips 12.6 +- 10.7 mm forwards (McGorry et al. 2008, Appl. Ergon. 39(6)) and mocap
//     markers on a planted shoe move as much, while a skating foot leaves its plant.
//  3. The root's six rows of tau (force and moment the whole body needs) are explained by
//     non-negative edge coefficients x: min |A x - tau_root|^2, x >= 0, A = the root rows of
//     J_k^T e_j (nnls.h). What is left, r = tau_root - A x, is the root wrench no contact can
//     supply; its force part |r_force| is the residual. Non-negative forces at the sole corners
//     keep the centre of pressure inside the support polygon, so this checks balance (ZMP) and
//     friction too (Safonova & Hodgins 2007's physical-correctness conditions).
//  4. Joint torques: tau_joints - (J_c^T f)_joints with the contact forces f found.
// Metrics (m = total mass, g = gravity):
//   id_residual_mean_bw / id_residual_p95_bw = mean / 95th percentile over frames of |r_force| / (m g)
//   id_torque_rms_nm_per_kg  = rms over frames and joint dofs of the joint torque / m
//   id_torque_peak_nm_per_kg = max over frames and joint dofs of |joint torque| / m
//   id_loaded_slide_m_per_m  = sum over frames and candidates k of (f_z,k / m g) |v_xy,k| dt,
//                              per metre walked (as skate_m_per_m, kinematic_metrics.h): how far
//                              the body's weight slides. A stance foot carrying the body and
//                              skating 1 cm per metre gives 0.01; a swing foot skimming the
//                              floor unloaded, or a dragged foot braking lightly, gives ~0.
// A frame without candidates (airborne) leaves the whole root wrench as residual.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "gaitspace/base/expected.h"
#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/metrics.h"
#include "gaitspace/physics/reference.h"

namespace gaitspace::physics {

struct InverseDynamicsOptions {
  double contact_band_m = 0.02;  // a sole point this close to the floor may push, in (0, 0.2]
  double max_slide_mps = 0.25;   // sticks if its horizontal speed is at most this, in (0, 10]
  double friction = 1.0;         // pyramid half-angle tan, in (0, 10]
  double kinetic_friction = 0.6; // mu_k of a sliding point (shoe on floor 0.6-1.0), in [0, 10];
                                 // 0: a sliding point carries no load
  double slip_allowance_m = 0.02; // within this of its plant a point sticks at any speed, in [0, 0.2]; 0: off
  // Price of loading a moving point, in [0, 10]: a load f on a point sliding at s costs as much
  // as a residual force of slide_cost_s_per_m x s x f (the contact forces are not unique; this
  // picks, among the forces that explain the motion about as well, those that load the points
  // that slide least). 0: off.
  double slide_cost_s_per_m = 0.01;
  int pyramid_edges = 4;         // 4 or 8
  int frame_stride = 1;          // evaluate every k-th frame, >= 1
  bool IsValid(std::string* error) const;
};

// Per evaluated frame, for --trace.
struct InverseDynamicsFrame {
  double time_s = 0;
  int contacts = 0;                               // candidates used (sticking and sliding)
  int sliding = 0;                                // of which sliding
  Eigen::Vector3d residual_force = Eigen::Vector3d::Zero();   // N, world
  Eigen::Vector3d contact_force = Eigen::Vector3d::Zero();    // N, world, sum over contacts
  double max_joint_torque_nm = 0;
};

struct InverseDynamicsResult {
  MetricSet metrics;
  std::vector<InverseDynamicsFrame> frames;
};

// Errors: invalid options, a model that is not the humanoid's, an NNLS failure or a
// non-finite torque (named with its frame time).
Expected<InverseDynamicsResult> InverseDynamics(const Humanoid& humanoid, const mjModel* m, const Reference& reference,
                                                const InverseDynamicsOptions& options = {});

}  // namespace gaitspace::physics
