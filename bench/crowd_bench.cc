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
//  BM_CrowdNaive/G/N      the baseline: per character, every gait's GaitModel evaluated in
//                         double (mean + sum_k e_k a sin(2 pi h phase + f)), blended with
//                         P = (1 - sum w) p_avg + sum w_i p_i, exp map with Eigen::AngleAxisd.
//  BM_CrowdSetWeights/G   the one-off cost of collapsing one character's weights.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "gaitspace/gait/crowd_pose.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/motion/motion.h"

namespace {

using gaitspace::gait::CrowdPoseEvaluator;
using gaitspace::gait::CrowdPoseOutput;
using gaitspace::gait::GaitModel;
using gaitspace::gait::GaitSet;
using gaitspace::gait::PostureBlock;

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

// Arguments: G, N and the kernel (CrowdPoseKernel as int; 0 = auto).
void BM_CrowdCollapsed(benchmark::State& state) {
  const int num_gaits = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const auto kernel = static_cast<gaitspace::gait::CrowdPoseKernel>(state.range(2));
  GaitSet set;
  std::string error;
  if (!Subset(num_gaits, &set, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  auto evaluator = CrowdPoseEvaluator::Create(set, n);
  if (!evaluator) {
    state.SkipWithError(evaluator.error().c_str());
    return;
  }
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
  std::vector<double> phases = RandomPhases(n);
  std::vector<float> rotations(static_cast<size_t>(n) * evaluator->num_rotations() * 4);
  std::vector<float> positions(static_cast<size_t>(n) * 3);
  std::vector<float> angles(static_cast<size_t>(n) * evaluator->num_angles());
  const CrowdPoseOutput out{rotations, positions, angles};
  for (auto _ : state) {
    evaluator->AdvancePhases(kDt, phases);
    if (!evaluator->Evaluate(phases, out)) state.SkipWithError("Evaluate failed");
    benchmark::DoNotOptimize(rotations.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * n);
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

// The baseline: every gait evaluated per character, in double.
struct NaiveCrowd {
  struct Gait {
    Eigen::VectorXd mean;        // (m)
    Eigen::MatrixXd directions;  // (m x terms): e_k, one column per (component, harmonic)
    std::vector<int> harmonic;   // (terms)
    std::vector<double> amplitude, phase;  // (terms)
  };
  std::vector<Gait> gaits;
  std::vector<PostureBlock> blocks;
  std::vector<Eigen::Quaterniond> references;  // per rotation block
  std::vector<double> weights;                 // (N x G)
  std::vector<double> stride_m;                // (N)
  std::vector<double> frequency_hz;            // (N)
  int num_rotations = 0, num_angles = 0;

  NaiveCrowd(const GaitSet& set, std::vector<double> w, int n) : weights(std::move(w)) {
    for (const GaitModel& g : set.gaits) {
      Gait out;
      out.mean = g.mean;
      int terms = 0;
      for (const auto& c : g.components) terms += static_cast<int>(c.harmonics.size());
      out.directions.resize(g.mean.size(), terms);
      int t = 0;
      for (const auto& c : g.components) {
        for (size_t i = 0; i < c.harmonics.size(); ++i, ++t) {
          out.directions.col(t) = c.direction;
          out.harmonic.push_back(c.harmonics[i]);
          out.amplitude.push_back(c.amplitude[i]);
          out.phase.push_back(c.phase[i]);
        }
      }
      gaits.push_back(std::move(out));
    }
    for (const PostureBlock& b : set.space->blocks()) {
      blocks.push_back(b);
      if (b.kind == PostureBlock::Kind::kRootOrientation || b.kind == PostureBlock::Kind::kJointRotation) {
        references.emplace_back(set.space->reference(b.joint));
        ++num_rotations;
      } else if (b.kind == PostureBlock::Kind::kChannelAngle) {
        ++num_angles;
      }
    }
    const size_t num_gaits = set.gaits.size();
    for (int c = 0; c < n; ++c) {
      double sum = 0, f = 0, v = 0;
      for (size_t i = 0; i < num_gaits; ++i) sum += weights[c * num_gaits + i];
      for (size_t i = 0; i < num_gaits; ++i) {
        const double k = weights[c * num_gaits + i] + (1 - sum) / static_cast<double>(num_gaits);
        f += k * set.gaits[i].frequency_hz;
        v += k * set.gaits[i].speed_mps;
      }
      frequency_hz.push_back(f);
      stride_m.push_back(v / f);
    }
  }

  void Evaluate(const std::vector<double>& phases, float* rotations, float* positions, float* angles,
                Eigen::VectorXd* p_avg, Eigen::VectorXd* p_w, Eigen::VectorXd* p) const {
    const size_t num_gaits = gaits.size();
    for (size_t c = 0; c < phases.size(); ++c) {
      const double phase = phases[c];
      p_avg->setZero();
      p_w->setZero();
      double sum = 0;
      for (size_t i = 0; i < num_gaits; ++i) {
        const Gait& g = gaits[i];
        *p = g.mean;
        for (size_t t = 0; t < g.harmonic.size(); ++t) {
          p->noalias() += (g.amplitude[t] * std::sin(2 * std::numbers::pi * g.harmonic[t] * phase + g.phase[t])) *
                          g.directions.col(static_cast<Eigen::Index>(t));
        }
        const double w = weights[c * num_gaits + i];
        sum += w;
        *p_avg += *p;
        *p_w += w * *p;
      }
      *p = ((1 - sum) / static_cast<double>(num_gaits)) * *p_avg + *p_w;
      int r = 0, a = 0;
      for (const PostureBlock& b : blocks) {
        switch (b.kind) {
          case PostureBlock::Kind::kRootPosition: {
            float* out = positions + 3 * c;
            out[0] = static_cast<float>((*p)[b.column + 1] + stride_m[c] * phase);
            out[1] = static_cast<float>((*p)[b.column + 2]);
            out[2] = static_cast<float>((*p)[b.column]);
            break;
          }
          case PostureBlock::Kind::kRootOrientation:
          case PostureBlock::Kind::kJointRotation: {
            const Eigen::Vector3d v = p->segment<3>(b.column);
            const double angle = v.norm();
            const Eigen::Quaterniond e =
                angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle)) : Eigen::Quaterniond::Identity();
            const Eigen::Quaterniond q = references[static_cast<size_t>(r)] * e;
            float* out = rotations + (c * num_rotations + r) * 4;
            out[0] = static_cast<float>(q.w());
            out[1] = static_cast<float>(q.x());
            out[2] = static_cast<float>(q.y());
            out[3] = static_cast<float>(q.z());
            ++r;
            break;
          }
          case PostureBlock::Kind::kChannelAngle:
            angles[c * num_angles + a++] = static_cast<float>((*p)[b.column]);
            break;
        }
      }
    }
  }
};

void BM_CrowdNaive(benchmark::State& state) {
  const int num_gaits = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  GaitSet set;
  std::string error;
  if (!Subset(num_gaits, &set, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  const NaiveCrowd crowd(set, RandomWeights(n, num_gaits), n);
  std::vector<double> phases = RandomPhases(n);
  std::vector<float> rotations(static_cast<size_t>(n) * crowd.num_rotations * 4);
  std::vector<float> positions(static_cast<size_t>(n) * 3);
  std::vector<float> angles(static_cast<size_t>(n) * crowd.num_angles);
  const Eigen::Index m = set.space->dimension();
  Eigen::VectorXd p_avg(m), p_w(m), p(m);
  {
    // Both compute the same poses: the largest angle between their quaternions (rad).
    auto evaluator = CrowdPoseEvaluator::Create(set, n);
    if (!evaluator) {
      state.SkipWithError(evaluator.error().c_str());
      return;
    }
    for (int c = 0; c < n; ++c) {
      auto st = evaluator->SetWeights(c, std::span(crowd.weights).subspan(static_cast<size_t>(c) * num_gaits, num_gaits));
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
    crowd.Evaluate(phases, rotations.data(), positions.data(), angles.data(), &p_avg, &p_w, &p);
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
    for (size_t c = 0; c < phases.size(); ++c) phases[c] += kDt * crowd.frequency_hz[c];
    crowd.Evaluate(phases, rotations.data(), positions.data(), angles.data(), &p_avg, &p_w, &p);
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
BENCHMARK(BM_CrowdNaive)->Apply(CrowdArgs)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CrowdSetWeights)->ArgName("G")->Arg(2)->Arg(7)->Arg(20)->Arg(28);

}  // namespace

BENCHMARK_MAIN();
