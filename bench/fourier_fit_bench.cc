// Speed of the Fourier fit (target: a 4-component 300-sample series in < 10 ms; the whole clip
// fit budget is 50 ms). Synthetic paper-form series with noise (power SNR 10), 100 fps unless
// stated.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "gaitspace/gait/fourier_fit.h"

namespace {

constexpr double kPi = std::numbers::pi;

Eigen::MatrixXd Series(int n, double dt, double period_s, int num_harmonics) {
  std::mt19937 engine(1234);
  auto uniform = [&] { return (static_cast<double>(engine()) + 0.5) / 4294967296.0; };
  const double w = 2 * kPi / period_s;
  Eigen::MatrixXd c(n, 4);
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < n; ++i) {
      const double t = i * dt;
      double v = 0;
      if (num_harmonics == 0) {
        v = (1.0 - 0.2 * k) * std::sin((k < 2 ? 1 : 2) * w * t + 0.7 * k);
      } else {
        for (int h = 1; h <= num_harmonics; ++h) v += (1.0 - 0.2 * k) / h * std::sin(h * w * t + 0.7 * k + h);
      }
      // Box-Muller noise, sigma chosen for a power SNR of about 10.
      const double noise = std::sqrt(-2 * std::log(uniform())) * std::cos(2 * kPi * uniform());
      c(i, k) = v + 0.2 * noise;
    }
  }
  return c;
}

// Arguments: n, fps, harmonics (0 = paper form, else S_k = {1..H}), initial period given (0/1).
void BM_FitFourier(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double dt = 1.0 / static_cast<double>(state.range(1));
  const int num_h = static_cast<int>(state.range(2));
  const Eigen::MatrixXd c = Series(n, dt, 1.1, num_h);
  gaitspace::gait::FourierFitOptions options;
  if (num_h > 0) options.harmonics = gaitspace::gait::AllHarmonics(4, num_h);
  if (state.range(3)) options.initial_period_s = 1.0;
  gaitspace::gait::FourierFitSummary summary;
  for (auto _ : state) {
    auto fit = gaitspace::gait::FitFourier(c, dt, options, &summary);
    benchmark::DoNotOptimize(fit);
    if (!fit) state.SkipWithError(fit.error().c_str());
  }
  state.counters["starts_tried"] = summary.starts_tried;
  state.counters["candidates"] = summary.candidates;
}

BENCHMARK(BM_FitFourier)
    ->ArgNames({"n", "fps", "H", "init"})
    ->Args({300, 100, 0, 0})
    ->Args({300, 100, 0, 1})
    ->Args({300, 30, 0, 0})
    ->Args({3000, 100, 0, 0})
    ->Args({3000, 100, 0, 1})
    ->Args({4000, 30, 0, 0})
    ->Args({300, 100, 3, 0})
    ->Args({3000, 100, 3, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
