// Points of weight space for a sweep: which blends of a gait set to judge.
//
// A point holds one weight per gait of the set, in the set's order, the weights of
// gait::BlendGaits: P = (1 - sum w) p_avg + sum w_i p_i = p_avg + sum w_i (p_i - p_avg). All zero
// is the average gait, a one-hot 1 is that gait, a one-hot w is the average moved w times that
// gait's deviation from it (w > 1 or w < 0 extrapolates). The shapes that sample them (line,
// direction, grid, Halton samples) are in weight_shape.h.
//
// Range values are lo + i * step for i = 0..n-1 (never accumulated, so they do not drift), with
// n = floor((hi - lo) / step + 1e-9) + 1: both ends are in when (hi - lo) / step is whole.
// Every point has a stable id (its index in the list) and a canonical key, "A=w,B=w,..." over
// every gait of the set in the set's order with exact numbers (exact_number.h): a resumed sweep
// matches its finished points by key, and the key is a valid `check --weights` argument.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gaitspace/base/expected.h"

namespace gaitspace::experiments {

// The most points one sampler makes (a typo in --step must not allocate the machine away).
inline constexpr int kMaxPoints = 1000000;

struct WeightPoint {
  int id = 0;                   // index in the sweep's list of points
  std::vector<double> weights;  // (num_gaits), the set's order
  std::string key;              // PointKey(names, weights)
};

// "A=w,B=w,..." (see above); names and weights have the same size.
std::string PointKey(std::span<const std::string> names, std::span<const double> weights);
// A point of the given id (key filled in); -0 weights become +0 so that keys are canonical.
WeightPoint MakePoint(int id, std::span<const std::string> names, std::vector<double> weights);

struct WeightRange {
  double lo = 0.0;
  double hi = 1.0;
  double step = 0.1;  // > 0; unused by the Halton sampler
  // Finite, lo <= hi, step > 0 (when `needs_step`), at most kMaxPoints values.
  bool IsValid(std::string* error, bool needs_step = true) const;
  int Count() const;          // n above (valid ranges only)
  double At(int i) const;     // lo + i * step
};

// "LO:HI" (e.g. "-1:2.5") into lo and hi of `range`; the message names `what` (e.g. "--range").
Status ParseInterval(std::string_view text, std::string_view what, WeightRange* range);

// The radical inverse of `index` in `base` (>= 2): the digits of index mirrored about the point.
double RadicalInverse(unsigned long long index, int base);

}  // namespace gaitspace::experiments
