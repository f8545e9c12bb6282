// Rollout: the humanoid driven by a controller through the reference (DESIGN §4 tier 3).
//
// The simulation starts at the reference's first state (qpos, qvel of frame 0) on a private
// copy of the model and advances with the model's own timestep h (never wall time) for the
// reference's duration (or its first max_frames frames). Each step: mj_step1; the reference at
// t = s h (frames interpolated linearly when h differs from the reference's dt: qpos on the
// configuration manifold by mj_differentiatePos / mj_integratePos, qvel and qacc per entry);
// Controller::Compute; joint torques clamped to Humanoid::dofs[i].torque_limit_nm (a requested
// torque beyond its limit is one saturated sample); torques and the root wrench to qfrc_applied;
// mj_step2. Same inputs, same machine: bit-identical results (no threads, no clocks).
//
// Stops early, in this order of checks per step:
//  - a non-finite reference sample or controller output, a controller error, or after the
//    step a MuJoCo warning (d->warning, e.g. bad qacc: MuJoCo then resets the state) or a
//    non-finite qacc: an instability string naming the time; the metrics cover the steps run.
//  - a fall: the root's height above the floor below fall_height_fraction of the reference's
//    at the same time, or the root tilted by more than fall_tilt_deg from the reference's
//    (the angle between the simulated and reference images of the world up axis in the root
//    frame). Only the soles collide (humanoid.h), so a fallen body sinks through the floor and
//    the height test always fires; 0.6 leaves room for deep knee bends (the pelvis of a walk
//    moves ~5 cm), the tilt test catches a body that topples on its feet.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "controllers/controller.h"
#include "gaitspace/base/expected.h"
#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/metrics.h"
#include "gaitspace/physics/reference.h"

namespace gaitspace::controllers {

struct RolloutOptions {
  int max_frames = 0;                 // reference frames to run, 0: all; else >= 2
  double fall_height_fraction = 0.6;  // in (0, 1)
  double fall_tilt_deg = 60.0;        // in (0, 180]
  int tracking_stride = 10;           // steps between tracking-error samples (mj_kinematics of the reference), >= 1
  double contact_band_m = 0.01;       // foot slip: a sole point this close to the floor is in contact, > 0
  bool trace = false;                 // record TraceRows
  int trace_stride = 1;               // every k-th step, >= 1
  bool IsValid(std::string* error) const;
};

// One simulation step, after it (for --trace).
struct TraceRow {
  double time_s = 0;                                         // time at the step's start
  Eigen::Vector3d p_WRoot = Eigen::Vector3d::Zero();         // root body origin, m
  Eigen::Vector3d p_WCom = Eigen::Vector3d::Zero();          // whole-body centre of mass, m
  int contacts = 0;                                          // MuJoCo contacts (d->ncon)
  double contact_normal_force_n = 0;                         // sum of their normal forces, N
  Eigen::Vector3d assist_force = Eigen::Vector3d::Zero();    // N, world
  Eigen::Vector3d assist_torque = Eigen::Vector3d::Zero();   // N m, root frame
  double max_abs_torque_nm = 0;                              // over joint dofs, as applied
  int saturated = 0;                                         // joint dofs clamped this step
  std::array<double, 2> lowest_sole_m = {0, 0};              // left, right: lowest sole point above the floor, m
};

struct RolloutResult {
  std::string controller;                 // Controller::name()
  physics::MetricSet metrics;             // the forward tier (forward_metrics.h)
  std::vector<std::string> instabilities; // empty unless numerical trouble (see top)
  std::vector<TraceRow> trace;            // with options.trace
  int steps = 0;                          // simulation steps run
  double simulated_s = 0;                 // steps x h
  double duration_s = 0;                  // what was asked for
  bool fell = false;
  // Root mean square over steps and dofs of MuJoCo's qacc minus the controller's planned one
  // (rad/s^2 or m/s^2), for controllers that plan accelerations; NaN otherwise. A plan consistent
  // with MuJoCo's dynamics, contacts and the torque clamp gives ~0.
  double plan_gap_rms = std::numeric_limits<double>::quiet_NaN();
};

// Errors (no simulation run): invalid options, a model or reference that is not the humanoid's,
// a reference of fewer than 2 frames, a controller whose Reset fails.
Expected<RolloutResult> Rollout(const physics::Humanoid& humanoid, const mjModel* m, const physics::Reference& reference,
                                Controller& controller, const RolloutOptions& options = {});

// The reference at time t (s): frame t / dt, linear between frames as above, clamped to the
// last frame. `sample` is resized as needed.
void SampleReference(const mjModel* m, const physics::Reference& reference, double t, ReferenceSample* sample);

}  // namespace gaitspace::controllers
