// Forward-simulation cost (DESIGN §4 tier 3): bare mj_step on the humanoid generated from a
// shared clip (dataset-2_walk_normal_001, nv 66, h = 1 ms) against a full tracking rollout with
// each controller (reference sampling, controller, clamping, metrics and fall checks).
// items_per_second = simulation steps per second on one core; real-time factor = that / 1000.
//
//  BM_BareStep            mj_step with zero applied force from the reference's first state
//                         (reset every 500 steps, as the rollouts below run 0.5 s).
//  BM_Rollout/kind        Rollout over the whole reference (setup amortised) (kind: the
//                         controller registry's order: 0 whole_body, 1 pd, 2 stable_pd, 3 root_assist,
//                         4 root_torque_assist). A rollout that falls stops early; steps
//                         actually run are counted. Target: >= 0.9x BM_BareStep for the cheap
//                         controllers (1-4).
//  BM_RolloutHold         BM_Rollout/0 with --contact-law hold; BM_ReplayStep/2 its baseline.
//  BM_RolloutZero         Rollout with a controller that applies nothing (no fall stop): the
//                         rollout's own overhead on exactly BM_BareStep's physics.
//  BM_ReplayStep/kind     The fair baseline of BM_Rollout/kind: bare mj_step from each state the
//                         rollout of that controller passed through, with the forces it applied
//                         (recorded once, clamped as the rollout clamps): the same contacts and
//                         constraint work step for step, without controller, reference sampling
//                         or metrics. BM_Rollout / BM_ReplayStep is the tracking overhead
//                         (target >= 0.9: issue 4). BM_BareStep's collapsing body has other
//                         contacts, so it is not that baseline.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <vector>
#include <memory>
#include <string>

#include "controllers/forward_metrics.h"
#include "controllers/pd_controller.h"
#include "controllers/whole_body_controller.h"
#include "gaitspace/physics/check.h"

namespace {

using namespace gaitspace;

struct Scene {
  physics::Humanoid humanoid;
  physics::MjModelPtr model;
  physics::Reference reference;
};

const Scene* GetScene() {
  static const Scene* scene = [] () -> const Scene* {
    const std::string path = std::string(GAITSPACE_SHARED_CLIPS_DIR) + "/dataset-2_walk_normal_001.bvh";
    Expected<motion::Motion> clip = motion::ReadMotion(path);
    if (!clip) return nullptr;
    Expected<physics::Humanoid> h = physics::BuildClipHumanoid(*clip, {});
    if (!h) return nullptr;
    Expected<physics::MjModelPtr> m = physics::LoadModel(*h);
    if (!m) return nullptr;
    Expected<physics::Reference> r = physics::ReferenceFromClip(*h, m->get(), *clip, {});
    if (!r) return nullptr;
    auto* s = new Scene{std::move(h).value(), std::move(m).value(), std::move(r).value()};
    return s;
  }();
  return scene;
}

void BM_BareStep(benchmark::State& state) {
  const Scene* s = GetScene();
  if (s == nullptr) {
    state.SkipWithError("cannot load the shared clip");
    return;
  }
  const mjModel* m = s->model.get();
  physics::MjDataPtr d(mj_makeData(m));
  long steps = 0;
  for (auto _ : state) {
    mju_copy(d->qpos, s->reference.qpos.col(0).data(), m->nq);
    mju_copy(d->qvel, s->reference.qvel.col(0).data(), m->nv);
    for (int i = 0; i < 500; ++i) mj_step(m, d.get());
    benchmark::DoNotOptimize(d->qpos[2]);
    steps += 500;
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_BareStep)->Unit(benchmark::kMillisecond);

// Whole-reference rollouts with `o` (setup: model copy, two mj_makeData, amortised).
void RunRollouts(benchmark::State& state, const controllers::ForwardOptions& o, const std::string& label) {
  const Scene* s = GetScene();
  if (s == nullptr) {
    state.SkipWithError("cannot load the shared clip");
    return;
  }
  long steps = 0;
  for (auto _ : state) {
    Expected<controllers::ForwardResult> r = controllers::RunForward(s->humanoid, s->model.get(), s->reference, o);
    if (!r) {
      state.SkipWithError(r.error().c_str());
      return;
    }
    steps += r->steps;
  }
  state.SetItemsProcessed(steps);
  state.SetLabel(label);
}

void BM_Rollout(benchmark::State& state) {
  controllers::ForwardOptions o;
  o.controller = controllers::ControllerNames()[static_cast<size_t>(state.range(0))];
  o.rollout.max_frames = 0;  // the whole reference
  RunRollouts(state, o, o.controller);
}
BENCHMARK(BM_Rollout)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

// whole_body with --contact-law hold, the first version (docs/contact_law.md).
void BM_RolloutHold(benchmark::State& state) {
  controllers::ForwardOptions o;
  o.whole_body = controllers::WholeBodyOptions::Hold();
  RunRollouts(state, o, "whole_body, hold");
}
BENCHMARK(BM_RolloutHold)->Unit(benchmark::kMillisecond);

// A controller that applies nothing: the rollout's own overhead on the same physics as
// BM_BareStep (fall detection off: the unactuated body collapses).
class ZeroController : public controllers::Controller {
 public:
  std::string_view name() const override { return "zero"; }
  Status Reset(const physics::Humanoid&, mjModel*, const mjData*) override { return {}; }
  Status Compute(const mjModel*, const mjData*, const controllers::ReferenceSample&,
                 controllers::ControlOutput* out) override {
    out->joint_torque.setZero();
    return {};
  }
};

void BM_RolloutZero(benchmark::State& state) {
  const Scene* s = GetScene();
  if (s == nullptr) {
    state.SkipWithError("cannot load the shared clip");
    return;
  }
  controllers::RolloutOptions o;
  o.max_frames = 0;
  o.fall_height_fraction = 1e-9;
  o.fall_tilt_deg = 180;
  ZeroController c;
  long steps = 0;
  for (auto _ : state) {
    Expected<controllers::RolloutResult> r = controllers::Rollout(s->humanoid, s->model.get(), s->reference, c, o);
    if (!r) {
      state.SkipWithError(r.error().c_str());
      return;
    }
    steps += r->steps;
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_RolloutZero)->Unit(benchmark::kMillisecond);

// Wraps a controller and records, per control step, the state it saw and the forces the
// rollout then applied (joint torques clamped to their limits, the root wrench as is).
class RecordingController : public controllers::Controller {
 public:
  RecordingController(controllers::Controller* inner, const physics::Humanoid* h) : inner_(inner), h_(h) {}
  std::string_view name() const override { return inner_->name(); }
  Status Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) override {
    return inner_->Reset(humanoid, m, d);
  }
  Status Compute(const mjModel* m, const mjData* d, const controllers::ReferenceSample& r,
                 controllers::ControlOutput* out) override {
    if (Status st = inner_->Compute(m, d, r, out); !st) return st;
    qpos.emplace_back(Eigen::Map<const Eigen::VectorXd>(d->qpos, m->nq));
    qvel.emplace_back(Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv));
    Eigen::VectorXd f = out->joint_torque;
    for (int i = 0; i < m->nv; ++i) {
      const double L = h_->dofs[static_cast<size_t>(i)].torque_limit_nm;
      f[i] = i < 6 ? out->root_wrench[i] : std::clamp(f[i], -L, L);
    }
    force.push_back(std::move(f));
    return {};
  }
  std::vector<Eigen::VectorXd> qpos, qvel, force;

 private:
  controllers::Controller* inner_;
  const physics::Humanoid* h_;
};

void BM_ReplayStep(benchmark::State& state) {
  const Scene* s = GetScene();
  if (s == nullptr) {
    state.SkipWithError("cannot load the shared clip");
    return;
  }
  // 0 whole_body, 1 pd (the registry's order), 2 whole_body with the first version's hold.
  const int which = static_cast<int>(state.range(0));
  controllers::WholeBodyController whole_body(which == 2 ? controllers::WholeBodyOptions::Hold()
                                                         : controllers::WholeBodyOptions{});
  controllers::PdController pd;
  controllers::Controller* inner = which == 1 ? static_cast<controllers::Controller*>(&pd)
                                              : static_cast<controllers::Controller*>(&whole_body);
  RecordingController rec(inner, &s->humanoid);
  Expected<controllers::RolloutResult> r = controllers::Rollout(s->humanoid, s->model.get(), s->reference, rec, {});
  if (!r) {
    state.SkipWithError(r.error().c_str());
    return;
  }
  const mjModel* m = s->model.get();
  physics::MjDataPtr d(mj_makeData(m));
  long steps = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < rec.qpos.size(); ++i) {
      mju_copy(d->qpos, rec.qpos[i].data(), m->nq);
      mju_copy(d->qvel, rec.qvel[i].data(), m->nv);
      mju_copy(d->qfrc_applied, rec.force[i].data(), m->nv);
      mj_step(m, d.get());
    }
    benchmark::DoNotOptimize(d->qpos[2]);
    steps += static_cast<long>(rec.qpos.size());
  }
  state.SetItemsProcessed(steps);
  state.SetLabel(std::string(inner->name()));
}
// The baselines of BM_Rollout/0 (whole_body), BM_Rollout/1 (pd) and BM_RolloutHold.
BENCHMARK(BM_ReplayStep)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
