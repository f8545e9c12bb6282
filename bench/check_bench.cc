// Speed of the physics check's reference-only tiers on a shared clip (normal_001, 7.7 s of
// steady walk at 1 kHz): building the humanoid, sampling the reference, the kinematic tier
// and the inverse-dynamics tier per frame; and the wall time to a verdict for 10 strides of
// a gait fitted to the four normal takes.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/physics/check.h"

namespace {

using namespace gaitspace;

const std::string kClips = GAITSPACE_SHARED_CLIPS_DIR;

const motion::Motion& Clip() {
  static const motion::Motion m = *motion::ReadMotion(kClips + "/dataset-2_walk_normal_001.bvh");
  return m;
}

struct Setup {
  physics::Humanoid humanoid;
  physics::MjModelPtr model;
  physics::Reference reference;
};
const Setup& Shared() {
  static const Setup s = [] {
    Setup out;
    out.humanoid = *physics::BuildClipHumanoid(Clip(), {});
    out.model = std::move(physics::LoadModel(out.humanoid).value());
    out.reference = *physics::ReferenceFromClip(out.humanoid, out.model.get(), Clip(), {});
    return out;
  }();
  return s;
}

void BM_BuildHumanoidAndModel(benchmark::State& state) {
  for (auto _ : state) {
    Expected<physics::Humanoid> h = physics::BuildClipHumanoid(Clip(), {});
    Expected<physics::MjModelPtr> m = physics::LoadModel(*h);
    benchmark::DoNotOptimize(m->get());
  }
}
BENCHMARK(BM_BuildHumanoidAndModel)->Unit(benchmark::kMillisecond);

void BM_ReferenceFromClip(benchmark::State& state) {
  const Setup& s = Shared();
  for (auto _ : state) {
    Expected<physics::Reference> r = physics::ReferenceFromClip(s.humanoid, s.model.get(), Clip(), {});
    benchmark::DoNotOptimize(r->qpos.data());
  }
  state.counters["frames"] = s.reference.num_frames;
  state.counters["us_per_frame"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * s.reference.num_frames,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ReferenceFromClip)->Unit(benchmark::kMillisecond);

void BM_KinematicTier(benchmark::State& state) {
  const Setup& s = Shared();
  physics::MjDataPtr d(mj_makeData(s.model.get()));
  for (auto _ : state) {
    physics::MetricSet m = physics::KinematicMetrics(s.humanoid, s.model.get(), d.get(), s.reference);
    benchmark::DoNotOptimize(m);
  }
  state.counters["us_per_frame"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * s.reference.num_frames,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_KinematicTier)->Unit(benchmark::kMillisecond);

void BM_InverseDynamicsTier(benchmark::State& state) {
  const Setup& s = Shared();
  for (auto _ : state) {
    Expected<physics::InverseDynamicsResult> r = physics::InverseDynamics(s.humanoid, s.model.get(), s.reference);
    benchmark::DoNotOptimize(r->frames.data());
  }
  state.counters["us_per_frame"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * s.reference.num_frames,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_InverseDynamicsTier)->Unit(benchmark::kMillisecond);

// Everything from a fitted gait set (normal's four takes, `fit`'s form: 8 PCs, harmonics 1..3)
// to a verdict: humanoid, model, 10 strides at 1 kHz, foot clean-up, tiers.
const gait::GaitSet& NormalSet() {
  static const gait::GaitSet set = [] {
    std::vector<motion::Motion> takes;
    for (int i = 1; i <= 4; ++i) takes.push_back(*motion::ReadMotion(kClips + "/dataset-2_walk_normal_00" + std::to_string(i) + ".bvh"));
    std::vector<const motion::Motion*> ptrs;
    for (const motion::Motion& t : takes) ptrs.push_back(&t);
    gait::GaitFitOptions o;
    o.name = "normal";
    o.num_components = 8;
    o.harmonics = 3;
    gait::GaitSet s;
    (void)s.Add(*gait::FitGait(ptrs, o));
    return s;
  }();
  return set;
}

void BM_VerdictFor10Strides(benchmark::State& state) {
  const gait::GaitSet& set = NormalSet();
  const gait::PostureSeries series = set.gaits[0].Series();
  physics::CheckOptions options;
  options.reference.cycles = 10;
  for (auto _ : state) {
    Expected<physics::Humanoid> h = physics::BuildSetHumanoid(set, options.humanoid);
    Expected<physics::MjModelPtr> m = physics::LoadModel(*h);
    Expected<physics::CheckResult> r = physics::CheckGait(*h, m->get(), series, *set.space, options);
    benchmark::DoNotOptimize(r->verdict.kind);
  }
}
BENCHMARK(BM_VerdictFor10Strides)->Unit(benchmark::kMillisecond);

// The foot clean-up alone on the same 10 strides (reference sampled once).
void BM_ContactCleanup10Strides(benchmark::State& state) {
  const gait::GaitSet& set = NormalSet();
  Expected<physics::Humanoid> h = physics::BuildSetHumanoid(set, {});
  Expected<physics::MjModelPtr> m = physics::LoadModel(*h);
  physics::ReferenceOptions ro;
  ro.cycles = 10;
  Expected<physics::Reference> r = physics::ReferenceFromGait(*h, m->get(), set.gaits[0].Series(), *set.space, ro);
  for (auto _ : state) {
    Expected<physics::Reference> c = physics::CleanFootContacts(*h, m->get(), *r, {});
    benchmark::DoNotOptimize(c.ok());
  }
  state.counters["us_per_frame"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * r->num_frames,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ContactCleanup10Strides)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
