#include "simulation.h"

#include <cmath>
#include <cstdio>

#include "gaitspace/render/playback.h"

namespace gaitspace::viewer {

namespace {

constexpr double kReferenceS = 12.0;    // strides of the physics run (and the kinematic loop)
constexpr double kRecordEveryS = 1.0 / 120.0;
constexpr double kHoldAtEndS = 1.0;

}  // namespace

Status WalkSimulation::Restart(const std::vector<double>& weights, bool physics) {
  StopPhysics();
  Expected<controllers::ShownReference> ref = input_.Reference(weights, kReferenceS);
  if (!ref) return Error{ref.error()};
  reference_ = std::move(ref).value();
  time_s_ = accumulator_s_ = hold_s_ = 0;
  physics_ = physics;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frames_.clear();
    summary_.clear();
  }
  if (physics) StartPhysics();
  return Status::Ok();
}

void WalkSimulation::StartPhysics() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frames_.clear();
  }
  stop_ = false;
  done_ = false;
  worker_ = std::thread([this] {
    render::TrackOptions to;
    to.record_every_s = kRecordEveryS;
    to.controller = controller_;
    Expected<render::TrackSummary> r = render::TrackReference(
        input_.humanoid(), input_.model(), reference_.reference, to,
        [this](render::SimFrame&& f) {
          std::lock_guard<std::mutex> lock(mutex_);
          frames_.push_back(std::move(f));
        },
        &stop_);
    std::lock_guard<std::mutex> lock(mutex_);
    summary_ = r ? r->BriefReport() : "physics: " + r.error();
    done_ = true;
  });
}

void WalkSimulation::StopPhysics() {
  stop_ = true;
  if (worker_.joinable()) worker_.join();
}

double WalkSimulation::SimulatedUntil() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_.empty() ? -1.0 : frames_.back().time_s;
}

void WalkSimulation::Advance(double wall_dt_s, double speed) {
  accumulator_s_ += std::max(0.0, wall_dt_s * speed);
  const double limit = physics_ ? SimulatedUntil() : 1e300;
  while (accumulator_s_ >= kStepS) {
    if (physics_ && time_s_ + kStepS > limit) {
      if (!done_) {  // the simulation is behind: wait for it, do not skip
        accumulator_s_ = std::min(accumulator_s_, kStepS);
        return;
      }
      hold_s_ += kStepS;
      accumulator_s_ -= kStepS;
      if (hold_s_ >= kHoldAtEndS) {  // loop: run the rollout again from the start
        StopPhysics();
        time_s_ = accumulator_s_ = hold_s_ = 0;
        StartPhysics();
        return;
      }
      continue;
    }
    time_s_ += kStepS;
    accumulator_s_ -= kStepS;
  }
}

void WalkSimulation::Step() { Advance(1.0 / 60.0, 1.0); }

std::optional<render::SimFrame> WalkSimulation::PhysicsFrame() const {
  if (!physics_) return std::nullopt;
  std::lock_guard<std::mutex> lock(mutex_);
  const render::SimFrame* f = render::FrameAt(frames_, time_s_);
  if (!f) return std::nullopt;
  return *f;
}

std::string WalkSimulation::PhysicsStatus() const {
  if (!physics_) return "off";
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_) return summary_;
  char buf[64];
  std::snprintf(buf, sizeof buf, "simulating: %.2f s", frames_.empty() ? 0.0 : frames_.back().time_s);
  return buf;
}

}  // namespace gaitspace::viewer
