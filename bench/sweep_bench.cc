// Sweep throughput (issue 5): rollouts per minute of `gaitspace sweep` with 1 and 2 jobs on a
// gait set fitted to shared clips (normal, exhausted and active, one take each), 8 blends on
// the normal:exhausted line from -0.5 to 1.25, 10 strides each (the CLI default), results CSV
// written and fsynced per row as the CLI does. The 2-job run also reports the parallel
// efficiency rate(2) / (2 rate(1)) against the 1-job run before it. On a shared machine the
// wall-clock rate also measures the other processes, so each run reports the CPU seconds of
// the whole process (every thread) per rollout too: equal at 1 and 2 jobs means the engine adds
// no work when it runs in parallel. Each is measured with the default verdict (the forward
// tier's rollout after the inverse dynamics) and without it (`--controller none`).
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/sweep.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/gait_set.h"

namespace {

using namespace gaitspace;

const std::string kClips = GAITSPACE_SHARED_CLIPS_DIR;

// The default verdict (forward tier on) or the kinematic and inverse-dynamics tiers only.
const experiments::BlendEvaluator& Evaluator(bool forward) {
  static const auto make = [](bool with_forward) {
    gait::GaitSet set;
    for (const char* style : {"normal", "exhausted", "active"}) {
      const motion::Motion clip = *motion::ReadMotion(kClips + "/dataset-2_walk_" + style + "_001.bvh");
      gait::GaitFitOptions o;
      o.name = style;
      o.space = set.space;
      (void)set.Add(*gait::FitGait(clip, o));
    }
    controllers::JudgeOptions judge;
    judge.check.reference.cycles = 10;
    if (!with_forward) judge.forward.reset();
    return std::move(experiments::BlendEvaluator::Create(std::move(set), judge).value());
  };
  static const experiments::BlendEvaluator with = make(true), without = make(false);
  return forward ? with : without;
}

std::vector<std::vector<double>> Points() {
  std::vector<std::vector<double>> w;
  for (int i = 0; i < 8; ++i) {
    const double t = -0.5 + 0.25 * i;
    w.push_back({1 - t, t, 0});
  }
  return w;
}

double g_rate_one_job[2] = {0, 0};  // rollouts per second of the 1-job run, without / with the forward tier

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void BM_SweepRolloutsPerMinute(benchmark::State& state) {
  const bool forward = state.range(1) != 0;
  const experiments::BlendEvaluator& ev = Evaluator(forward);
  const std::vector<std::vector<double>> points = Points();
  const std::string path = (std::filesystem::temp_directory_path() / "gaitspace_sweep_bench.csv").string();
  const int jobs = static_cast<int>(state.range(0));
  double seconds = 0;
  const double cpu_start = ProcessCpuSeconds();
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove(path);
    state.ResumeTiming();
    experiments::SweepOptions o;
    o.csv_path = path;
    o.jobs = jobs;
    Expected<experiments::Sweep> s =
        experiments::Sweep::Open(ev.gait_names(), [&](const experiments::WeightPoint& p) { return ev.Evaluate(p); }, o);
    Expected<experiments::Sweep::Outcome> out = s->Run(points);
    benchmark::DoNotOptimize(out->results.data());
    seconds += s->elapsed_s();
  }
  const double cpu = ProcessCpuSeconds() - cpu_start;
  std::filesystem::remove(path);
  const double rollouts = static_cast<double>(state.iterations()) * static_cast<double>(points.size());
  const double rate = rollouts / seconds;
  state.counters["rollouts_per_min"] = rate * 60.0;
  state.counters["cpu_s_per_rollout"] = cpu / rollouts;
  if (jobs == 1) g_rate_one_job[forward] = rate;
  if (jobs == 2 && g_rate_one_job[forward] > 0) state.counters["efficiency"] = rate / (2.0 * g_rate_one_job[forward]);
}
// Args: jobs, forward tier (1: the default verdict, 0: `--controller none`).
BENCHMARK(BM_SweepRolloutsPerMinute)
    ->ArgNames({"jobs", "forward"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Iterations(2)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
