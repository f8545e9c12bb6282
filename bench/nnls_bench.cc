// Speed of the bounded least-squares solver (nnls.h) on the problem sizes of DESIGN §4: root
// rows only (6 x 38: 8 sole points x 4 pyramid edges + 6 residual columns, the tier-2 inverse
// dynamics), and the whole-body solves (40 x 70, 70 x 70: 8 points x 8 edges + 6 residual
// columns). Each benchmark iteration solves the next frame of a smoothly varying sequence
// (consecutive frames), cold or warm started. Counters: subproblem solves per call, bounded
// variables positive, and heap allocations per call after warm-up (glibc malloc calls).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "gaitspace/physics/nnls.h"

// Counts malloc calls (Eigen allocates with malloc, not operator new); glibc only.
extern "C" void* __libc_malloc(std::size_t size);  // NOLINT: glibc's allocator entry point
namespace {
std::uint64_t malloc_calls = 0;  // only read around the measured solves
}  // namespace
extern "C" void* malloc(std::size_t size) noexcept {  // NOLINT: interposes glibc malloc
  ++malloc_calls;
  return __libc_malloc(size);
}

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kFrames = 64;  // frames per sequence, cycled
constexpr double kRootLambda = 1e-6;

struct Frame {
  Eigen::MatrixXd a;  // (m x n)
  Eigen::VectorXd b;  // (m)
};
struct Sequence {
  std::vector<Frame> frames;
  int num_bounded = 0;
};

double Uniform(std::mt19937& engine) { return 2.0 * static_cast<double>(engine()) / 4294967295.0 - 1.0; }

// Tier-2 root rows: 8 sole corners (two feet) with 4 pyramid edges (friction 1), wrench about
// a centre of mass swaying over the feet, required wrench = weight plus a varying dynamic part
// that the contacts can only partly supply; 6 residual columns 0.01 I. With a Tikhonov weight of
// 1e-6 (kRootLambda) a residual of r newtons costs 1e-2 r^2, a contact edge force f 1e-6 f^2,
// so contacts supply what they can and the residual the rest.
Sequence RootRows() {
  Sequence s;
  s.num_bounded = 32;
  const double weight = 70 * 9.81;
  const Eigen::Vector3d edges[4] = {{1, 0, 1}, {-1, 0, 1}, {0, 1, 1}, {0, -1, 1}};
  std::vector<Eigen::Vector3d> points;
  for (double foot_y : {0.1, -0.1}) {
    for (double dx : {0.12, -0.08}) {
      for (double dy : {0.04, -0.04}) points.emplace_back(dx, foot_y + dy, 0);
    }
  }
  for (int f = 0; f < kFrames; ++f) {
    const double phase = 2 * kPi * f / kFrames;
    const Eigen::Vector3d com(0.05 * std::sin(phase), 0.12 * std::sin(phase), 0.95);
    Frame frame;
    frame.a.resize(6, 38);
    for (int k = 0; k < 8; ++k) {
      for (int e = 0; e < 4; ++e) frame.a.col(4 * k + e) << edges[e], (points[k] - com).cross(edges[e]);
    }
    frame.a.rightCols(6) = 0.01 * Eigen::MatrixXd::Identity(6, 6);
    frame.b.resize(6);
    frame.b << 80 * std::cos(phase), 40 * std::sin(2 * phase), weight * (1 + 0.2 * std::sin(2 * phase)),
        30 * std::sin(phase), 20 * std::cos(phase), 5 * std::sin(3 * phase);
    s.frames.push_back(frame);
  }
  return s;
}

// Whole-body-like dense rows: random A (m x 70), 64 bounded + 6 free columns, b = A x_true +
// noise with half of x_true's bounded part negative (so about half the bounds bind); A and b
// drift smoothly over the frames.
Sequence Dense(int m) {
  Sequence s;
  s.num_bounded = 64;
  const int n = 70;
  std::mt19937 engine(1234);
  Eigen::MatrixXd a0(m, n), da(m, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) a0(i, j) = Uniform(engine), da(i, j) = 0.02 * Uniform(engine);
  }
  Eigen::VectorXd x_true(n), noise(m), db(m);
  for (int j = 0; j < n; ++j) x_true(j) = Uniform(engine);
  for (int i = 0; i < m; ++i) noise(i) = 0.1 * Uniform(engine), db(i) = 0.05 * Uniform(engine);
  for (int f = 0; f < kFrames; ++f) {
    const double t = std::sin(2 * kPi * f / kFrames);
    Frame frame;
    frame.a = a0 + t * da;
    frame.b = frame.a * x_true + noise + t * db;
    s.frames.push_back(frame);
  }
  return s;
}

// Arguments: rows (6 = root rows, 40, 70), warm start (0/1).
void BM_NnlsSolve(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const Sequence seq = rows == 6 ? RootRows() : Dense(rows);
  gaitspace::physics::NnlsOptions options;
  options.warm_start = state.range(1) != 0;
  if (rows == 6) options.regularization = kRootLambda;
  gaitspace::physics::NnlsSolver solver(options);
  Eigen::VectorXd x(seq.frames[0].a.cols());
  gaitspace::physics::NnlsSummary summary;
  // Warm-up: one pass over the sequence grows the workspace.
  const std::uint64_t warmup_before = malloc_calls;
  for (const Frame& f : seq.frames) {
    if (!solver.Solve(f.a, f.b, seq.num_bounded, &x, &summary).ok()) state.SkipWithError("solve failed");
  }
  const std::uint64_t warmup_calls = malloc_calls - warmup_before;
  std::int64_t iterations = 0, positive = 0, solves = 0, not_converged = 0;
  const std::uint64_t calls_before = malloc_calls;
  std::size_t frame = 0;
  for (auto _ : state) {
    const Frame& f = seq.frames[frame];
    frame = (frame + 1) % seq.frames.size();
    const gaitspace::Status status = solver.Solve(f.a, f.b, seq.num_bounded, &x, &summary);
    benchmark::DoNotOptimize(x.data());
    iterations += summary.iterations;
    positive += summary.num_positive;
    not_converged += summary.converged ? 0 : 1;
    ++solves;
    if (!status.ok()) state.SkipWithError(status.error().c_str());
  }
  const std::uint64_t calls = malloc_calls - calls_before;
  const double per = solves > 0 ? 1.0 / static_cast<double>(solves) : 0.0;
  state.counters["iterations"] = static_cast<double>(iterations) * per;
  state.counters["positive"] = static_cast<double>(positive) * per;
  state.counters["allocs"] = static_cast<double>(calls) * per;
  state.counters["warmup_allocs"] = static_cast<double>(warmup_calls);
  state.counters["not_converged"] = static_cast<double>(not_converged);
}

BENCHMARK(BM_NnlsSolve)
    ->ArgNames({"rows", "warm"})
    ->Args({6, 0})
    ->Args({6, 1})
    ->Args({40, 0})
    ->Args({40, 1})
    ->Args({70, 0})
    ->Args({70, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
