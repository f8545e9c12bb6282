// WalkSimulation: the viewer's clock and what it shows at each time: the kinematic reference
// of the current blend and the physics rollout tracking it.
//
// The physics (render::TrackReference: MuJoCo at the model's fixed 1 ms timestep, the
// whole-body tracker with its root assist) runs on a worker thread and hands recorded frames
// over as it goes; it never looks at the display clock. The display clock advances by an
// accumulator in fixed steps of kStepS (the model timestep), wall time x speed per frame, so
// the frame rate changes neither the physics nor what is shown at a given time. In physics
// modes the clock waits for the simulation when it runs ahead; when the rollout has ended (the
// reference is done, or the walker fell) the clock holds a second on the last frame and
// restarts both from t = 0. A weight change rebuilds the reference and restarts the rollout.
#pragma once

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "gaitspace/base/expected.h"
#include "gaitspace/render/tracked_motion.h"
#include "controllers/subject.h"

namespace gaitspace::viewer {

class WalkSimulation {
 public:
  // `controller`: the physics mode's tracker, a name of controllers/controller_registry.h.
  WalkSimulation(const controllers::Subject& input, std::string controller)
      : input_(input), controller_(std::move(controller)) {}
  ~WalkSimulation() { StopPhysics(); }
  WalkSimulation(const WalkSimulation&) = delete;
  WalkSimulation& operator=(const WalkSimulation&) = delete;

  // Rebuilds the reference of `weights` (one per gait; ignored for a clip) and, with physics,
  // starts a new rollout; the clock returns to 0. Errors: the reference cannot be built.
  Status Restart(const std::vector<double>& weights, bool physics);

  // Advances the clock by wall_dt_s x speed (see top).
  void Advance(double wall_dt_s, double speed);
  // One frame's worth (1/60 s) forward, for stepping while paused.
  void Step();

  double time_s() const { return time_s_; }
  const physics::Reference& reference() const { return reference_.reference; }
  const std::string& note() const { return reference_.note; }
  // The physics frame at the clock (a copy: the worker appends concurrently); none before the
  // first frame or without physics.
  std::optional<render::SimFrame> PhysicsFrame() const;
  // One line: "simulated 3.2 s", "fell at 1.4 s", the tracker's summary when done.
  std::string PhysicsStatus() const;

  static constexpr double kStepS = 0.001;  // = the humanoid's timestep (HumanoidOptions)

 private:
  void StartPhysics();  // a new rollout of reference_ on the worker
  void StopPhysics();
  double SimulatedUntil() const;  // time of the last recorded frame, -1 if none

  const controllers::Subject& input_;
  const std::string controller_;
  controllers::ShownReference reference_;
  double time_s_ = 0;
  double accumulator_s_ = 0;
  double hold_s_ = 0;  // time spent at the end of a finished rollout
  bool physics_ = false;

  std::thread worker_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> done_{false};
  mutable std::mutex mutex_;              // guards frames_ and summary_
  std::vector<render::SimFrame> frames_;  // recorded by the worker, time order
  std::string summary_;
};

}  // namespace gaitspace::viewer
