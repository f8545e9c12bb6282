// Stride period (one left + one right step) from the posture autocorrelation.
//
// Every rotation channel is unwrapped and linearly detrended (turns and drift vanish); the
// normalised autocorrelation of the whole posture vector is scanned over lags in
// [min_period_s, max_period_s] (at most a third of the clip, so that two whole cycles fit).
// The stride is the shortest-lag local maximum whose value is at least 0.85 of the highest
// one: a step (half stride) anti-correlates the legs, and multiples of the stride correlate
// less than the stride itself. The peak is refined by a parabola through three lags.
#pragma once

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::gait {

struct StridePeriodOptions {
  double min_period_s = 0.5;
  double max_period_s = 3.0;
  bool IsValid(std::string* error) const;
};

struct StridePeriod {
  double period_s = 0.0;
  double correlation = 0.0;  // normalised autocorrelation at the chosen lag, in [-1, 1]
};

// Fails (message names the clip's frame count) when the clip is too short to hold two strides
// of the shortest period, or has no rotation channel that moves.
Expected<StridePeriod> EstimateStridePeriod(const motion::Motion& motion,
                                            const StridePeriodOptions& options = {});

}  // namespace gaitspace::gait
