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
//  2. Correction per phase: the foot's contact point must not slide. The contact velocity
//     v_c(t) is the horizontal velocity of the foot's sole points weighted by exp(-(z_k -
//     z_low) / 5 mm) (the lowest points: heel at strike, the flat foot, the toes at push-off,
//     switching smoothly). The horizontal offset c(t) = -integral of v_c from the phase's
//     middle frame (trapezoidal), held at its edge values beyond the phase. The foot's goal is
//     its input pose moved horizontally by w(t) c(t): orientation, height and the toe joint
//     stay as the input has them (the roll over heel and toes is the motion's own).
//  3. Blend weight w(t): 1 inside the phase, falling to 0 over blend_s before its first and
//     after its last frame by the quintic smoothstep 6s^5 - 15s^4 + 10s^3 (continuous velocity
//     and acceleration, which inverse dynamics differentiates). Where ramps of two phases of
//     one foot overlap, the phase with the larger weight wins.
//  4. IK per frame and foot with w > 0, starting from the input pose: damped least squares
//     on the 6-D foot body error (world position; world rotation vector scaled by
//     kRotationScale_m = 0.1 m/rad, so 1 rad weighs like 10 cm) with MuJoCo's body Jacobian
//     (mj_jacBody) restricted to the leg chain's dofs (every joint from the ankle up to, not
//     including, the pelvis: hip, knee, ankle; body_topology.h). The step is a qvel masked to
//     those dofs applied with mj_integratePos (ball joints stay unit quaternions), errors
//     clamped per iteration (2 cm, 0.1 rad) and iterated to 1e-9 (IK noise would be amplified
//     by the 1 ms second differences). Nothing else moves: the root,
//     trunk, arms and the other leg are bit-identical.
//  5. qvel and qacc of the changed leg dofs are recomputed from the cleaned qpos on the
//     configuration manifold (mj_differentiatePos) over neighbouring frames (the reference is
//     sampled every dt): v_t = (d(q_{t-1}, q_t) + d(q_t, q_{t+1})) / 2dt, a_t = (d(q_t, q_{t+1}) -
//     d(q_{t-1}, q_t)) / dt^2, second-order one-sided stencils at the two ends. Frames whose
//     stencil touches no changed frame keep their input qvel and qacc.
// IK that ends farther than the tolerances from its goal (e.g. the goal is beyond the leg's
// reach with the root held) is reported in the summary (ik_converged = false, the frame count
// and the worst error), never hidden. Deterministic: no threads, no randomness.
#pragma once

#include <string>

#include <mujoco/mujoco.h>

#include "gaitspace/expected.h"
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
  double blend_s = 0.1;        // ramp of the correction at each phase edge, in [0, 1]
  int ik_iterations = 200;     // DLS iterations per frame and foot, in [1, 1000]
  double ik_damping = 0.02;    // DLS damping lambda (m), in (0, 1]
  double ik_position_tolerance_m = 0.002;      // converged within this, in (0, 0.1]
  double ik_orientation_tolerance_deg = 1.0;   // and this, in (0, 45]
  bool IsValid(std::string* error) const;
};

struct ContactCleanupSummary {
  int stance_phases[2] = {0, 0};   // [0] left, [1] right
  int corrected_frames = 0;        // frames where either foot's weight w > 0
  double max_correction_m = 0;     // max over frames and feet of |p_out - p_in| of the foot body
  double mean_correction_m = 0;    // its mean over frames and feet with w > 0
  double max_joint_change_deg = 0; // max over frames and leg joints of the rotation out vs in
  bool ik_converged = true;        // every IK within the tolerances
  int ik_unconverged_frames = 0;   // (frame, foot) pairs beyond a tolerance
  double max_ik_position_error_m = 0;
  double max_ik_orientation_error_deg = 0;
  std::string BriefReport() const;
};

// The cleaned reference (same size, dt, speed and frequency). `m` must come from
// LoadModel(humanoid). Errors: invalid options; a model or reference that does not belong to
// the humanoid (sizes), fewer than 3 frames, a non-finite qpos; a foot without sole points or
// leg dofs; a non-finite result. `summary` may be null.
Expected<Reference> CleanFootContacts(const Humanoid& humanoid, const mjModel* m, const Reference& in,
                                      const ContactCleanupOptions& options, ContactCleanupSummary* summary = nullptr);

}  // namespace gaitspace::physics
