// One judged point of a sweep: the row of its CSV (results_csv.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gaitspace::experiments {

// The verdict of a point whose blend or check failed before a verdict (reasons say why), next to
// physics::VerdictName()'s "plausible", "implausible" and "unstable".
inline constexpr const char* kVerdictError = "error";

struct PointResult {
  int id = 0;
  std::string key;                              // WeightPoint::key
  std::vector<double> weights;                  // (num_gaits), the set's order
  std::vector<std::optional<double>> metrics;   // (physics::AllMetrics().size()), that order; empty: not measured
  std::string verdict;                          // "plausible", "implausible", "unstable" or kVerdictError
  std::vector<std::string> reasons;             // why not plausible (one line each)
  bool plausible() const { return verdict == "plausible"; }
};

}  // namespace gaitspace::experiments
