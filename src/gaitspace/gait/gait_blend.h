// Blending and extrapolating gaits (DESIGN §3; Avrahamy & Shovman 2014):
//
//   P(phase) = (1 - sum_i w_i) p_avg(phase) + sum_i w_i p_i(phase),
//
// with p_avg the plain average of every gait in the set and free weights: all-zero weights give
// the average gait, a one-hot weight that gait, sum w > 1 or negative weights extrapolate. The
// stride frequency and the mean speed blend by the same formula; the stride length of the blend
// is then speed / frequency (so L = v / f holds for every blend, rather than L blending
// linearly on its own). All gaits are phase-aligned at the left heel strike, and the result
// is one PostureSeries however many gaits take part.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/gait/posture_series.h"

namespace gaitspace::gait {

struct GaitWeight {
  std::string name;
  double weight = 0.0;
};

// Parses "normal=0.5,tired=1.2" (names as in the set; weights finite numbers).
Expected<std::vector<GaitWeight>> ParseWeights(std::string_view text);

// Sprinters reach about 2.5 strides per second (5 steps); a blend at twice that is no gait but
// weights far outside the set.
inline constexpr double kMaxStrideFrequencyHz = 5.0;

// One weight per gait of the set, in the set's order (missing names weigh 0). Errors: an
// unknown or repeated name (the message lists the set's names).
Expected<std::vector<double>> WeightsInSetOrder(const GaitSet& set, const std::vector<GaitWeight>& weights);

// Errors: an unknown or repeated name (the message lists the set's names), or a blend whose
// stride frequency is not in (0, kMaxStrideFrequencyHz].
Expected<PostureSeries> BlendGaits(const GaitSet& set, const std::vector<GaitWeight>& weights);

// The same with one weight per gait of the set, in the set's order (weights: (gaits.size())).
Expected<PostureSeries> BlendGaits(const GaitSet& set, const std::vector<double>& weights);

}  // namespace gaitspace::gait
