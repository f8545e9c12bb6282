// Adaptive extrapolation-limit search: where along a ray in weight space does plausibility
// end? (issue 5: to +-0.05 in weight with far fewer rollouts than a grid.)
//
// A ray is w(t) = origin + t * direction, t >= 0 (both (num_gaits)). Per ray:
//   1. t = 0: implausible there -> "implausible at the origin", no limit.
//   2. bracket: t = k * bracket_step (k = 1, 2, ..., the last step clipped to max_t) until
//      one is implausible -> [last plausible, first implausible]; plausible up to max_t ->
//      "plausible throughout" (no limit within range).
//   3. bisect the bracket at its midpoint until it is at most `tolerance` wide.
// The result is the bracket: plausibility ends somewhere in [last_plausible_t,
// first_implausible_t], so each end is within `tolerance` of the boundary (the precision of a
// grid of that step). It assumes one boundary along the ray; with several it finds one of them.
//
// The evaluation is injected: rays advance together in rounds, each round asking a
// BatchEvaluator for the points no earlier round asked for (one cache, keyed on the exact
// weight vector, shared by all rays: their common origin is evaluated once), so a sweep can
// run a round's points in parallel and a test can count evaluations of an analytic function.
// The order of points is a function of the rays and answers alone, never of timing.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gaitspace::experiments {

struct Ray {
  std::string name;               // e.g. "normal->tired" or "+tired"
  std::vector<double> origin;     // (num_gaits)
  std::vector<double> direction;  // (num_gaits)
  // origin + t * direction, -0 turned into +0.
  std::vector<double> At(double t) const;
};

struct LimitSearchOptions {
  double max_t = 3.0;          // search t in [0, max_t]
  double bracket_step = 0.5;   // outward step while bracketing
  double tolerance = 0.05;     // final bracket width
  bool IsValid(std::string* error) const;
};

enum class LimitKind { kFound, kPlausibleThroughout, kImplausibleAtOrigin, kStopped };
const char* LimitKindName(LimitKind kind);  // "found", "not found within range", ...

struct RayLimit {
  LimitKind kind = LimitKind::kStopped;
  double last_plausible_t = 0;     // kFound, kPlausibleThroughout (= max_t)
  double first_implausible_t = 0;  // kFound, kImplausibleAtOrigin (= 0)
  std::vector<double> t;           // every t asked for, in order (the curve behind the limit)
  std::vector<bool> plausible;     // (t.size())
};

struct LimitSearchResult {
  std::vector<RayLimit> rays;  // one per input ray
  int evaluations = 0;         // distinct points passed to the evaluator
  int rounds = 0;
  bool stopped = false;        // the evaluator stopped (e.g. Ctrl-C): unfinished rays are kStopped
};

// Judges weight vectors (each (num_gaits)); returns one plausible flag per vector, in order,
// or nothing to stop the search.
using BatchEvaluator = std::function<std::optional<std::vector<bool>>(const std::vector<std::vector<double>>&)>;

// Asserts valid options and rays of one size.
LimitSearchResult SearchLimits(const std::vector<Ray>& rays, const LimitSearchOptions& options,
                               const BatchEvaluator& evaluate);

}  // namespace gaitspace::experiments

namespace gaitspace::experiments {

// The rays of `gaitspace sweep --limits`: from the average (origin_gait empty) along every
// gait's deviation, both ways ("+G": w_G = t, "-G": w_G = -t); or from gait O along the line to
// every other gait G, both ways ("+G": w_O = 1 - t, w_G = t, so t = 1 is G; "-G": w_O = 1 + t,
// w_G = -t, away from G).
// origin_gait: index into gait_names, or -1 for the average (asserted in range).
std::vector<Ray> LimitRays(const std::vector<std::string>& gait_names, int origin_gait);

}  // namespace gaitspace::experiments
