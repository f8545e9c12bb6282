#include "gaitspace/gait/stride_period.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gaitspace/motion/euler.h"

namespace gaitspace::gait {

bool StridePeriodOptions::IsValid(std::string* error) const {
  if (!(min_period_s > 0.0) || !(max_period_s > min_period_s)) {
    if (error) *error = "stride period range must satisfy 0 < min_period_s < max_period_s";
    return false;
  }
  return true;
}

Expected<StridePeriod> EstimateStridePeriod(const motion::Motion& motion, const StridePeriodOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  const motion::Clip& clip = motion.clip;
  const int n = clip.num_frames;
  const double dt = clip.frame_time;

  // Detrended rotation channels, (n x channels) column-major.
  std::vector<std::vector<double>> signals;
  for (const motion::Joint& j : motion.skeleton.joints()) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      if (!motion::IsRotation(j.channels[k])) continue;
      std::vector<double> x(static_cast<size_t>(n));
      for (int f = 0; f < n; ++f) x[static_cast<size_t>(f)] = clip.at(f, j.first_channel + static_cast<int>(k));
      motion::UnwrapAngles(x.data(), n, 1);
      // Least-squares line through (f, x_f).
      double sf = 0, sx = 0, sff = 0, sfx = 0;
      for (int f = 0; f < n; ++f) {
        sf += f;
        sx += x[static_cast<size_t>(f)];
        sff += static_cast<double>(f) * f;
        sfx += f * x[static_cast<size_t>(f)];
      }
      const double den = n * sff - sf * sf;
      const double slope = den != 0.0 ? (n * sfx - sf * sx) / den : 0.0;
      const double icpt = (sx - slope * sf) / n;
      double var = 0.0;
      for (int f = 0; f < n; ++f) {
        double& v = x[static_cast<size_t>(f)];
        v -= icpt + slope * f;
        var += v * v;
      }
      if (var > 1e-12 * n) signals.push_back(std::move(x));
    }
  }
  if (signals.empty()) return Error{"no rotation channel moves: cannot estimate a stride period"};

  const int min_lag = std::max(2, static_cast<int>(std::floor(options.min_period_s / dt)));
  const int max_lag = std::min(static_cast<int>(std::ceil(options.max_period_s / dt)), n / 3);
  if (max_lag < min_lag + 2) {
    return Error{"clip of " + std::to_string(n) + " frames is too short for two strides of at least " +
                 std::to_string(options.min_period_s) + " s"};
  }

  // r[L] for L in [min_lag - 1, max_lag + 1].
  std::vector<double> r(static_cast<size_t>(max_lag + 2), -2.0);
  for (int lag = min_lag - 1; lag <= max_lag + 1 && lag < n; ++lag) {
    double sxy = 0, sxx = 0, syy = 0;
    for (const std::vector<double>& x : signals) {
      for (int f = 0; f + lag < n; ++f) {
        const double a = x[static_cast<size_t>(f)], b = x[static_cast<size_t>(f + lag)];
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
      }
    }
    r[static_cast<size_t>(lag)] = sxy / std::sqrt(sxx * syy + 1e-300);
  }
  std::vector<int> peaks;
  double best = -2.0;
  for (int lag = min_lag; lag <= max_lag; ++lag) {
    const double v = r[static_cast<size_t>(lag)];
    if (v >= r[static_cast<size_t>(lag - 1)] && v > r[static_cast<size_t>(lag + 1)]) {
      peaks.push_back(lag);
      best = std::max(best, v);
    }
  }
  if (peaks.empty() || best <= 0.0) return Error{"no periodic motion found in the clip"};
  int lag = peaks.front();
  for (int p : peaks) {
    if (r[static_cast<size_t>(p)] >= 0.85 * best) {
      lag = p;
      break;
    }
  }
  const double y0 = r[static_cast<size_t>(lag - 1)], y1 = r[static_cast<size_t>(lag)], y2 = r[static_cast<size_t>(lag + 1)];
  const double curvature = y0 - 2.0 * y1 + y2;
  const double shift = curvature < 0.0 ? 0.5 * (y0 - y2) / curvature : 0.0;
  StridePeriod out;
  out.period_s = (lag + std::clamp(shift, -0.5, 0.5)) * dt;
  out.correlation = y1;
  return out;
}

}  // namespace gaitspace::gait
