#include "gaitspace/render/tracked_motion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "controllers/controller_registry.h"
#include "controllers/forward_metrics.h"
#include "controllers/rollout.h"

namespace gaitspace::render {

namespace {

// Forwards to the tracker and records what the rollout is about to apply (rollout.h: joint
// torques clamped to the limits, the root wrench as is).
class RecordingController : public controllers::Controller {
 public:
  RecordingController(controllers::Controller& inner, const physics::Humanoid& humanoid, double every_s,
                      const SimFrameSink& sink, const std::atomic<bool>* stop)
      : inner_(inner), humanoid_(humanoid), every_s_(every_s), sink_(sink), stop_(stop) {}

  std::string_view name() const override { return inner_.name(); }
  Status Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) override {
    next_s_ = 0;
    return inner_.Reset(humanoid, m, d);
  }
  Status Compute(const mjModel* m, const mjData* d, const controllers::ReferenceSample& reference,
                 controllers::ControlOutput* out) override {
    if (stop_ && stop_->load(std::memory_order_relaxed)) return Error{"stopped"};
    Status st = inner_.Compute(m, d, reference, out);
    if (!st || reference.time_s + 1e-9 < next_s_) return st;
    next_s_ += every_s_;
    SimFrame f;
    f.time_s = reference.time_s;
    f.qpos = Eigen::Map<const Eigen::VectorXd>(d->qpos, m->nq);
    f.qvel = Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv);
    f.qfrc_applied = Eigen::VectorXd::Zero(m->nv);
    for (int i = 6; i < m->nv; ++i) {
      const double limit = humanoid_.dofs[static_cast<size_t>(i)].torque_limit_nm;
      f.qfrc_applied[i] = std::clamp(out->joint_torque[i], -limit, limit);
    }
    f.qfrc_applied.head<6>() = out->root_wrench;
    sink_(std::move(f));
    return st;
  }

 private:
  controllers::Controller& inner_;
  const physics::Humanoid& humanoid_;
  double every_s_;
  const SimFrameSink& sink_;
  const std::atomic<bool>* stop_;
  double next_s_ = 0;
};

double MetricOrZero(const physics::MetricSet& metrics, std::string_view name) {
  return metrics.Get(name).value_or(0.0);
}

}  // namespace

bool TrackOptions::IsValid(std::string* error) const {
  if (!(record_every_s > 0) || !std::isfinite(record_every_s)) {
    *error = "track: record_every_s must be positive";
    return false;
  }
  if (controllers::FindController(controller) == nullptr) {
    *error = "track: unknown controller '" + controller + "'";
    return false;
  }
  return true;
}

std::string TrackSummary::BriefReport() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s after %.2f s, assist %.2f bw, tracking %.1f deg",
                stopped ? "stopped" : (fell ? "fell" : "walked"), simulated_s, assist_force_mean_bw,
                tracking_error_deg);
  std::string s = buf;
  if (!stopped && !instabilities.empty()) s += "; " + instabilities.front();
  return s;
}

Expected<TrackSummary> TrackReference(const physics::Humanoid& humanoid, const mjModel* m,
                                      const physics::Reference& reference, const TrackOptions& options,
                                      const SimFrameSink& sink, const std::atomic<bool>* stop) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  controllers::ForwardOptions fo;
  fo.controller = options.controller;
  fo.assist = options.assist;
  const std::unique_ptr<controllers::Controller> tracker = controllers::FindController(fo.controller)->make(fo);
  RecordingController recorder(*tracker, humanoid, options.record_every_s, sink, stop);
  controllers::RolloutOptions ro;
  if (options.max_seconds > 0) {
    ro.max_frames = std::max(2, static_cast<int>(std::ceil(options.max_seconds / reference.dt_s)) + 2);
  }
  Expected<controllers::RolloutResult> r = controllers::Rollout(humanoid, m, reference, recorder, ro);
  if (!r) return std::move(r).take_error();
  TrackSummary s;
  s.fell = r->fell;
  s.stopped = stop && stop->load();
  s.simulated_s = r->simulated_s;
  s.instabilities = r->instabilities;
  s.assist_force_mean_bw = MetricOrZero(r->metrics, "assist_force_mean_bw");
  s.tracking_error_deg = MetricOrZero(r->metrics, "tracking_error_deg");
  return s;
}

void ApplySimFrame(const mjModel* m, const SimFrame& frame, mjData* d) {
  mju_copy(d->qpos, frame.qpos.data(), m->nq);
  mju_copy(d->qvel, frame.qvel.data(), m->nv);
  mju_copy(d->qfrc_applied, frame.qfrc_applied.data(), m->nv);
  d->time = frame.time_s;
  mj_forward(m, d);
}

}  // namespace gaitspace::render
