// TrackedMotion: the humanoid driven by a tracking controller (the default tracker unless
// asked: controllers/controller_registry.h) through a reference (DESIGN §4 tier 3), recorded for
// display.
//
// The simulation is controllers::Rollout itself (fixed 1 ms timestep of the model, fall and
// instability detection, torque clamping); a decorator around the controller records the state every `record_every_s` of simulated time: qpos and qvel after mj_step1
// and the generalised forces the rollout applies (joint torques clamped to the humanoid's
// limits, the root assist wrench). A display replays a frame with mj_forward on those, which
// recomputes MuJoCo's contacts and contact forces for that state. Frames go to a sink as they
// are simulated, so a viewer can show them live while the rollout runs on another thread; a
// stop flag ends it early (reported as stopped, not as an error).
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "gaitspace/base/expected.h"
#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/reference.h"

namespace gaitspace::render {

struct SimFrame {
  double time_s = 0;
  Eigen::VectorXd qpos;          // (nq)
  Eigen::VectorXd qvel;          // (nv)
  Eigen::VectorXd qfrc_applied;  // (nv) as applied: clamped joint torques, root wrench
};

struct TrackOptions {
  double record_every_s = 1.0 / 60.0;  // > 0
  std::string controller = "whole_body";  // a name of controllers/controller_registry.h
  bool assist = true;                  // whole_body, balance_feedback: the root residual
  double max_seconds = 0;              // simulate at most this long (0: the whole reference)
  bool IsValid(std::string* error) const;
};

struct TrackSummary {
  bool fell = false;
  bool stopped = false;                     // the stop flag ended it
  double simulated_s = 0;
  std::vector<std::string> instabilities;   // from the rollout
  double assist_force_mean_bw = 0;
  double tracking_error_deg = 0;
  std::string BriefReport() const;
};

using SimFrameSink = std::function<void(SimFrame&&)>;

// Runs the rollout (blocking) and hands each recorded frame to `sink`. `stop` may be null.
Expected<TrackSummary> TrackReference(const physics::Humanoid& humanoid, const mjModel* m,
                                      const physics::Reference& reference, const TrackOptions& options,
                                      const SimFrameSink& sink, const std::atomic<bool>* stop = nullptr);

// Sets d's state to the frame and runs mj_forward (contacts and their forces current).
void ApplySimFrame(const mjModel* m, const SimFrame& frame, mjData* d);

}  // namespace gaitspace::render
