// Crowd pose evaluation (CrowdPoseEvaluator, crowd_pose.h): N characters, each with its own
// gait weights and phase, all posed every iteration; items_per_second = character-poses per
// second on one core. Target: >= 10 M/s on the 22-joint shared skeleton, the same for 2 or 20
// gaits. For scale, ozz-animation on this machine: ~1.5 M poses/s sampling and blending 2
// clips, ~0.29 M for 8 (0.55 M / 0.12 M with random access).
//
// Gaits: fitted (paper form) from the real shared clips in one posture space; G of the 28 taken
// evenly over the list (every style). Weights uniform in [-0.5, 1.5] per gait and character
// (extrapolation included), phases uniform in [0, 1), fixed seeds; each iteration advances every
// phase by dt f_c (dt = 1/60 s) and evaluates all N.
//
//  BM_CrowdCollapsed/G/N/kernel  the evaluator: one float Fourier series per character (SIMD
//                         blocks); kernel 0 = the best this CPU has, 1 baseline x86-64 (SSE2),
//                         2 AVX2 + FMA, 3 AVX-512 (label: the kernel that ran).
//  BM_CrowdShared/G/N/B/shared  N characters over B blends (character c has blend c mod B):
//                         shared = 1 puts them on B shared series (AddSharedWeights +
//                         UseShared: a pose table each), shared = 0 gives every character its
//                         own copy of its blend's series, as BM_CrowdCollapsed does (the rate
//                         before series could be shared). Counter bytes_per_character =
//                         state_bytes() / N, tables included.
//  BM_CrowdNaive/G/N      the baseline (gait/crowd_baseline.h, as `gaitspace crowd` reports it):
//                         per character, every gait's GaitModel evaluated in double, blended,
//                         exp map with Eigen::AngleAxisd.
//  BM_CrowdSetWeights/G   the one-off cost of collapsing one character's weights.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "gaitspace/gait/crowd_baseline.h"
#include "gaitspace/gait/crowd_pose.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/motion/motion.h"

namespace {

using gaitspace::gait::CrowdPoseEvaluator;
using gaitspace::gait::CrowdPoseOutput;
using gaitspace::gait::GaitSet;

constexpr double kDt = 1.0 / 60.0;

// All shared clips fitted into one set (once per process); nullptr and a message on failure.
const GaitSet* AllGaits(std::string* error) {
  static std::string message;
  static const std::unique_ptr<GaitSet> set = [] {
    std::vector<std::string> paths;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(GAITSPACE_SHARED_CLIPS_DIR, ec)) {
      if (entry.path().extension() == ".bvh") paths.push_back(entry.path().string());
    }
    std::sort(paths.begin(), paths.end());
    if (paths.empty()) {
      message = std::string("no clips in ") + GAITSPACE_SHARED_CLIPS_DIR;
      return std::unique_ptr<GaitSet>();
    }
    auto s = std::make_unique<GaitSet>();
    for (const std::string& path : paths) {
      auto m = gaitspace::motion::ReadMotion(path);
      if (!m) {
        message = m.error();
        return std::unique_ptr<GaitSet>();
      }
      gaitspace::gait::GaitFitOptions options;
      options.name = std::filesystem::path(path).stem().string();
      options.space = s->space;
      auto g = gaitspace::gait::FitGait(*m, options);
      if (!g) {
        message = path + ": " + g.error();
        return std::unique_ptr<GaitSet>();
      }
      if (auto st = s->Add(std::move(g).value()); !st) {
        message = st.error();
        return std::unique_ptr<GaitSet>();
      }
    }
    return s;
  }();
  if (!set) *error = message;
  return set.get();
}

// G gaits spread evenly over the 28 (sorted by style), sharing the full set's space.
bool Subset(int num_gaits, GaitSet* out, std::string* error) {
  const GaitSet* all = AllGaits(error);
  if (!all) return false;
  const int n = static_cast<int>(all->gaits.size());
  if (num_gaits > n) {
    *error = "only " + std::to_string(n) + " gaits";
    return false;
  }
  *out = GaitSet();
  for (int i = 0; i < num_gaits; ++i) {
    if (auto st = out->Add(all->gaits[static_cast<size_t>(i * n / num_gaits)]); !st) {
      *error = st.error();
      return false;
    }
  }
  return true;
}

std::vector<double> RandomWeights(int num_characters, int num_gaits) {
  std::mt19937 engine(20240607u);
  std::uniform_real_distribution<double> w(-0.5, 1.5);
  std::vector<double> out(static_cast<size_t>(num_characters) * num_gaits);
  for (double& x : out) x = w(engine);
  return out;
}

std::vector<double> RandomPhases(int num_characters) {
  std::mt19937 engine(7u);
  std::uniform_real_distribution<double> p(0.0, 1.0);
  std::vector<double> out(static_cast<size_t>(num_characters));
  for (double& x : out) x = p(engine);
  return out;
}

// The G-gait subset in *set and an evaluator of n characters on it; nullopt (the benchmark
// skipped with the reason) on failure.
std::optional<CrowdPoseEvaluator> MakeEvaluator(benchmark::State& state, int num_gaits, int n, GaitSet* set) {
  std::string error;
  if (!Subset(num_gaits, set, &error)) {
    state.SkipWithError(error.c_str());
    return std::nullopt;
  }
  auto evaluator = CrowdPoseEvaluator::Create(*set, n);
  if (!evaluator) {
    state.SkipWithError(evaluator.error().c_str());
    return std::nullopt;
  }
  return std::move(evaluator).value();
}

// The timed loop: every iteration advances each phase by dt f_c and poses every character from
// random start phases. The last poses' rotations are left in *rotations.
void TimeEvaluate(benchmark::State& state, const CrowdPoseEvaluator& e, std::vector<float>* rotations) {
  const int n = e.num_characters();
  std::vector<double> phases = RandomPhases(n);
  rotations->assign(static_cast<size_t>(n) * e.num_rotations() * 4, 0.0f);
  std::vector<float> positions(static_cast<size_t>(n) * 3);
  std::vector<float> angles(static_cast<size_t>(n) * e.num_angles());
  const CrowdPoseOutput out{*rotations, positions, angles};
  for (auto _ : state) {
    e.AdvancePhases(kDt, phases);
    if (!e.Evaluate(phases, out)) state.SkipWithError("Evaluate failed");
    benchmark::DoNotOptimize(rotations->data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * n);
}

// Arguments: G, N and the kernel (CrowdPoseKernel as int; 0 = auto).
void BM_CrowdCollapsed(benchmark::State& state) {
  const int num_gaits = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const auto kernel = static_cast<gaitspace::gait::CrowdPoseKernel>(state.range(2));
  GaitSet set;
  std::optional<CrowdPoseEvaluator> evaluator = MakeEvaluator(state, num_gaits, n, &set);
  if (!evaluator) return;
  if (auto st = evaluator->SetKernel(kernel); !st) {
    state.SkipWithError(st.error().c_str());
    return;
  }
  state.SetLabel(CrowdPoseEvaluator::KernelName(evaluator->kernel()));
  const std::vector<double> weights = RandomWeights(n, num_gaits);
  for (int c = 0; c < n; ++c) {
    auto st = evaluator->SetWeights(c, std::span(weights).subspan(static_cast<size_t>(c) * num_gaits, num_gaits));
    if (!st) {
      state.SkipWithError(st.error().c_str());
      return;
    }
  }
  std::vector<float> rotations;
  TimeEvaluate(state, *evaluator, &rotations);
  state.counters["rotations"] = evaluator->num_rotations();
  state.counters["harmonics"] = evaluator->harmonics();
  // Share of joint rotations with |v| > pi (the slower exp-map lanes): exp(v) = ref^-1 q has
  // w = cos(|v| / 2) < 0 there.
  std::vector<Eigen::Quaterniond> references;
  for (int j : evaluator->rotation_joints()) {
    Eigen::Quaterniond r(set.space->reference(j));
    if (r.w() < 0) r.coeffs() = -r.coeffs();  // the evaluator's sign convention
    references.push_back(r);
  }
  size_t beyond = 0;
  for (size_t k = 0; k < rotations.size(); k += 4) {
    const Eigen::Quaterniond q(rotations[k], rotations[k + 1], rotations[k + 2], rotations[k + 3]);
    beyond += (references[(k / 4) % references.size()].conjugate() * q).w() < 0;
  }
  state.counters["beyond_pi"] = static_cast<double>(beyond) / static_cast<double>(rotations.size() / 4);
}

// Arguments: G, N, B, shared (0/1).
void BM_CrowdShared(benchmark::State& state) {
  const int num_gaits = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const int num_blends = static_cast<int>(state.range(2));
  const bool shared = state.range(3) != 0;
  GaitSet set;
  std::optional<CrowdPoseEvaluator> evaluator = MakeEvaluator(state, num_gaits, n, &set);
  if (!evaluator) return;
  state.SetLabel(CrowdPoseEvaluator::KernelName(evaluator->kernel()));
  const std::vector<double> weights = RandomWeights(num_blends, num_gaits);
  auto blend = [&](int b) { return std::span(weights).subspan(static_cast<size_t>(b) * num_gaits, num_gaits); };
  std::vector<int> tables;
  for (int b = 0; shared && b < num_blends; ++b) {
    auto t = evaluator->AddSharedWeights(blend(b));
    if (!t) {
      state.SkipWithError(t.error().c_str());
      return;
    }
    tables.push_back(*t);
  }
  for (int c = 0; c < n; ++c) {
    auto st = shared ? evaluator->UseShared(c, tables[static_cast<size_t>(c % num_blends)])
                     : evaluator->SetWeights(c, blend(c % num_blends));
    if (!st) {
      state.SkipWithError(st.error().c_str());
      return;
    }
  }
  std::vector<float> rotations;
  TimeEvaluate(state, *evaluator, &rotations);
  state.counters["bytes_per_character"] = static_cast<double>(evaluator->state_bytes()) / n;
}

void BM_CrowdNaive(benchmark::State& state) {
  const int num_gaits = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  GaitSet set;
  std::string error;
  if (!Subset(num_gaits, &set, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  const std::vector<double> weights = RandomWeights(n, num_gaits);
  auto crowd = gaitspace::gait::NaiveCrowdPose::Create(set, weights, n);
  if (!crowd) {
    state.SkipWithError(crowd.error().c_str());
    return;
  }
  std::vector<double> phases = RandomPhases(n);
  std::vector<float> rotations(static_cast<size_t>(n) * crowd->num_rotations() * 4);
  std::vector<float> positions(static_cast<size_t>(n) * 3);
  std::vector<float> angles(static_cast<size_t>(n) * crowd->num_angles());
  {
    // Both compute the same poses: the largest angle between their quaternions (rad).
    auto evaluator = CrowdPoseEvaluator::Create(set, n);
    if (!evaluator) {
      state.SkipWithError(evaluator.error().c_str());
      return;
    }
    for (int c = 0; c < n; ++c) {
      auto st = evaluator->SetWeights(c, std::span(weights).subspan(static_cast<size_t>(c) * num_gaits, num_gaits));
      if (!st) {
        state.SkipWithError(st.error().c_str());
        return;
      }
    }
    std::vector<float> collapsed(rotations.size()), collapsed_positions(positions.size()), collapsed_angles(angles.size());
    if (!evaluator->Evaluate(phases, {collapsed, collapsed_positions, collapsed_angles})) {
      state.SkipWithError("Evaluate failed");
      return;
    }
    crowd->Evaluate(phases, {rotations, positions, angles});
    double worst = 0;
    for (size_t k = 0; k < rotations.size(); k += 4) {
      const Eigen::Quaterniond a(rotations[k], rotations[k + 1], rotations[k + 2], rotations[k + 3]);
      const Eigen::Quaterniond b(collapsed[k], collapsed[k + 1], collapsed[k + 2], collapsed[k + 3]);
      const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
      worst = std::max(worst, 2 * std::atan2(d.vec().norm(), std::abs(d.w())));
    }
    state.counters["vs_collapsed_rad"] = worst;
  }
  for (auto _ : state) {
    crowd->AdvancePhases(kDt, phases);
    crowd->Evaluate(phases, {rotations, positions, angles});
    benchmark::DoNotOptimize(rotations.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * n);
}

void BM_CrowdSetWeights(benchmark::State& state) {
  const int num_gaits = static_cast<int>(state.range(0));
  constexpr int kN = 1000;
  GaitSet set;
  std::string error;
  if (!Subset(num_gaits, &set, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  auto evaluator = CrowdPoseEvaluator::Create(set, kN);
  if (!evaluator) {
    state.SkipWithError(evaluator.error().c_str());
    return;
  }
  const std::vector<double> weights = RandomWeights(kN, num_gaits);
  int c = 0;
  for (auto _ : state) {
    auto st = evaluator->SetWeights(c, std::span(weights).subspan(static_cast<size_t>(c) * num_gaits, num_gaits));
    benchmark::DoNotOptimize(st);
    c = c + 1 == kN ? 0 : c + 1;
  }
  state.SetItemsProcessed(state.iterations());
}

void CrowdArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"G", "N"});
  for (int g : {2, 7, 20}) {
    for (int n : {1000, 10000}) b->Args({g, n});
  }
}

// The table: G = 2, 7, 20 x N = 1k, 10k, best kernel; then G = 7 with every kernel and crowd
// sizes from L2-resident (250: 0.33 MB of series) to memory (100k: 132 MB).
void CollapsedArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"G", "N", "kernel"});
  for (int g : {2, 7, 20, 28}) {
    for (int n : {1000, 10000}) b->Args({g, n, 0});
  }
  for (int kernel : {1, 2, 3}) {
    for (int n : {1000, 10000}) b->Args({7, n, kernel});
  }
  for (int n : {250, 500, 2000, 4000, 100000}) b->Args({7, n, 0});
}

BENCHMARK(BM_CrowdCollapsed)->Apply(CollapsedArgs)->Unit(benchmark::kMicrosecond);
// Shared against own series: G = 7, N = 1k / 10k, one blend or 16.
void SharedArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"G", "N", "B", "shared"});
  for (int n : {1000, 10000}) {
    for (int blends : {1, 16}) {
      for (int shared : {0, 1}) b->Args({7, n, blends, shared});
    }
  }
}

BENCHMARK(BM_CrowdShared)->Apply(SharedArgs)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CrowdNaive)->Apply(CrowdArgs)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CrowdSetWeights)->ArgName("G")->Arg(2)->Arg(7)->Arg(20)->Arg(28);

}  // namespace

BENCHMARK_MAIN();
