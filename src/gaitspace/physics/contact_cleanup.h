// Foot-contact clean-up of a Reference: the footskate clean-up that animation pipelines apply
// after blending (Kovar, Schreiner & Gleicher 2002, "Footskate cleanup for motion capture
// editing", SCA), so that a blend's feet are judged after the step any engine would do. The
// method follows the paper's outline (find footplants, fix each plant's position, blend the
// correction in and out, solve the legs by IK); the implementation is our own on MuJoCo.
//
// Method, per foot (left, right; humanoid.h sole points of that foot, i.e. foot and toe boxes):
//  1. Stance phases from the reference itself. Per frame: z_low = height of the foot's lowest
//     sole point above the floor, v = horizontal speed of the centroid of its sole points
//     (central difference over neighbouring frames). A frame is a plant candidate when
//     z_low <= contact_height_m and v <= contact_speed_mps; with hysteresis, a phase that has
//     started continues while z_low <= kHysteresis * contact_height_m and
//     v <= kHysteresis * contact_speed_mps (kHysteresis = 1.5). Gaps shorter than min_gap_s
//     are closed, then phases shorter than min_stance_s dropped.
//  2. Hold weight h(t) per foot: 1 in the core of each phase, falling to 0 at its first and last
//     frames over blend_s (at most half the phase) by the quintic smoothstep 6s^5 - 15s^4 +
//     10s^3 (continuous velocity and acceleration, which inverse dynamics differentiates).
//  3. Correction per foot: a rigid horizontal motion of the foot, a yaw psi(t) about the vertical
//     through the foot body's origin and a translation tau(t), integrated step by step so that
//     where h = 1 the foot's yaw and its contact point stand still:
//       psi_{t+1} = psi_t - h yaw_t   (yaw_t: vertical component of the rotation vector of
//                                      R_{t+1} R_t^T, the foot's turn about the vertical),
//       tau_{t+1} = tau_t - h (c_{t+1} - c_t),
//     h the mean of the two frames' weights, c the horizontal position of the yaw-corrected
//     foot's contact point: its sole points weighted by exp(-(z_k - z_low) / 5 mm) (the lowest
//     points: heel at strike, the flat foot, the toes at push-off, switching smoothly). So a
//     planted foot neither slides nor twists, while its pitch (the roll from heel to toe), its
//     roll and the toe joint stay as the input has them. Height: the contact point is moved
//     vertically by -h z_c (z_c its height above the floor), so a planted foot neither hovers
//     nor sinks (0 at the phase edges and in the swing). Integrated from 0 at each phase's
//     middle frame; between two phases (the swing) the correction moves from the one phase's
//     end value to the next one's start value by the same quintic; before the first and after
//     the last phase it is held. The correction is C2 in time everywhere: no velocity jump at
//     the phase edges.
//  4. Reach limit: the goal may lengthen the leg (hip to ankle) only up to 1 cm short of
//     straight, softly (tanh of the lengthening over the room left, the room itself a softplus
//     over 3 mm so that it never switches on in one frame), so the IK never passes the
//     stretched knee's singularity (a folding knee was the source of the residual spikes at
//     heel strike; a room clipped at 0 where the input's own leg passed the margin gave hip
//     spikes of ~1000 rad/s^2, 24 N m/kg torque peaks on dataset-1 not-confident, now 5). How far a goal was
//     moved is reported (reach_limited_frames, max_reach_shortfall_m); beyond max_unheld_m the
//     clean-up fails (below).
//  5. IK per frame and foot with a nonzero correction: Gauss-Newton on |e|^2 + mu |q - q_in|^2,
//     e the 6-D foot body error (world position; world rotation vector scaled by
//     kRotationScale_m = 0.1 m/rad, so 1 rad weighs like 10 cm), mu = ik_damping^2, with
//     MuJoCo's body Jacobian (mj_jacBody) restricted to the leg chain's dofs (every joint from
//     the ankle up to, not including, the pelvis: hip, knee, ankle; body_topology.h). The
//     regularised problem has a unique solution that is a smooth function of the goal and the
//     input pose (the redundant knee and hip twist do not wander; a ball-joint knee is held
//     100 times harder off its flexion axis, the principal axis of the input's knee angular
//     velocity, else it twisted and splayed to reach a plant and then snapped back, 200 bw of
//     residual on two dataset-1 styles), reached from a warm start:
//     the previous frame's solution moved by the input's own change of the leg. Errors are
//     clamped per iteration (2 cm, 0.1 rad), steps applied with mj_integratePos (ball joints
//     stay unit quaternions), iterated until the step is below 1e-8 rad (IK noise is amplified
//     by the 1 ms second differences: 1e-8 rad / (1 ms)^2 = 0.01 rad/s^2, against leg
//     accelerations of 10-50; 1e-11 gave the same residuals to 7 digits with 2.8x the
//     iterations). Nothing else moves but the root's height (step 3b): the trunk, arms, toes
//     and the root's other coordinates are bit-identical.
//  6. qvel and qacc of the leg dofs of a corrected foot are recomputed from the cleaned qpos on
//     the configuration manifold (mj_differentiatePos) over neighbouring frames (the reference
//     is sampled every dt): v_t = (d(q_{t-1}, q_t) + d(q_t, q_{t+1})) / 2dt, a_t = (d(q_t,
//     q_{t+1}) - d(q_{t-1}, q_t)) / dt^2, second-order one-sided stencils at the two ends.
// A plant the leg cannot reach with the root held (the reach limit gives up more than
// max_unheld_m, or IK ends beyond the tolerances; e.g. the root travels faster than the planted
// feet allow) is a reported failure: an error naming the count, the first frame and the worst
// shortfall (the summary, if given, is filled too), never a reference with jumping legs.
// Deterministic: no threads, no randomness.
#pragma once

#include <string>

#include <mujoco/mujoco.h>

#include "gaitspace/base/expected.h"
#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/reference.h"

namespace gaitspace::physics {

struct ContactCleanupOptions {
  // A plant candidate's lowest sole point is at most this high, m, in (0, 0.2]. The fitted
  // models' stance soles hover or sink by a few cm (docs/calibration.md: float_m to 0.02 m).
  double contact_height_m = 0.03;
  // ... and its sole centroid moves horizontally at most this fast, m/s, in (0, 5]. Real
  // stance feet move < 0.1 m/s; swing feet 2-5 m/s; the fitted models' sliding stance feet
  // measured up to ~0.5 m/s.
  double contact_speed_mps = 0.6;
  double min_stance_s = 0.08;  // shorter phases are dropped, in [0, 2]
  double min_gap_s = 0.04;     // shorter gaps inside a phase are closed, in [0, 1]
  double blend_s = 0.05;       // ramp of the hold weight inside each phase edge, in [0, 1]
  int ik_iterations = 200;     // Gauss-Newton iterations per frame and foot, in [1, 1000]
  double ik_damping = 0.005;   // IK regularisation sqrt(mu) (m/rad) towards the input pose, in (0, 1]
  double ik_position_tolerance_m = 0.002;      // converged within this, in (0, 0.1]
  double ik_orientation_tolerance_deg = 1.0;   // and this, in (0, 45]
  // The reach limit may leave a planted foot's goal this far unheld before the clean-up fails
  // (reported as unreachable), m, in [0, 0.5].
  double max_unheld_m = 0.02;
  // The root may be lowered this much, m, where a planted foot is beyond the leg's reach
  // (Kovar et al. 2002 adjust the root too), in [0, 0.2]; 0 holds the root.
  double max_root_drop_m = 0.05;
  bool IsValid(std::string* error) const;
};

struct ContactCleanupSummary {
  int stance_phases[2] = {0, 0};   // [0] left, [1] right
  int corrected_frames = 0;        // frames where either foot's correction is nonzero
  double max_correction_m = 0;     // max over frames and feet of |p_out - p_in| of the foot body
  double mean_correction_m = 0;    // its mean over corrected (frame, foot) pairs
  double max_joint_change_deg = 0; // max over frames and leg joints of the rotation out vs in
  bool ik_converged = true;        // every IK within the tolerances
  int ik_unconverged_frames = 0;   // (frame, foot) pairs beyond a tolerance
  double max_ik_position_error_m = 0;
  double max_ik_orientation_error_deg = 0;
  int reach_limited_frames = 0;    // (frame, foot) pairs whose goal the reach limit moved > tolerance
  double max_reach_shortfall_m = 0;  // the most the reach limit moved a goal
  double max_root_drop_m = 0;        // the most the root was lowered
  std::string BriefReport() const;
};

// The cleaned reference (same size, dt, speed and frequency). `m` must come from
// LoadModel(humanoid). Errors: invalid options; a model or reference that does not belong to
// the humanoid (sizes), fewer than 4 frames, a non-finite qpos; a foot without sole points or
// leg dofs; an unreachable goal (above); a non-finite result. `summary` may be null.
Expected<Reference> CleanFootContacts(const Humanoid& humanoid, const mjModel* m, const Reference& in,
                                      const ContactCleanupOptions& options, ContactCleanupSummary* summary = nullptr);

}  // namespace gaitspace::physics
