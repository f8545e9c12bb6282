// One judged point of a sweep: the row of its CSV (results_csv.h).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gaitspace/physics/verdict.h"

namespace gaitspace::experiments {

// A point's verdict: physics::VerdictKind's three, or kError for a point whose blend or check
// failed before a verdict (its reasons say why). Kept as this enum from the check to the CSV.
enum class PointVerdict { kPlausible, kImplausible, kUnstable, kError };

// "plausible", "implausible", "unstable" (physics::VerdictName's) or "error": the CSV's column.
std::string_view PointVerdictName(PointVerdict verdict);
// The inverse of PointVerdictName; nothing for any other text.
std::optional<PointVerdict> ParsePointVerdict(std::string_view name);
PointVerdict ToPointVerdict(physics::VerdictKind kind);

struct PointResult {
  int id = 0;
  std::string key;                              // WeightPoint::key
  std::vector<double> weights;                  // (num_gaits), the set's order
  std::vector<std::optional<double>> metrics;   // (physics::AllMetrics().size()), that order; empty: not measured
  PointVerdict verdict = PointVerdict::kError;
  std::vector<std::string> reasons;             // why not plausible (one line each)
  bool plausible() const { return verdict == PointVerdict::kPlausible; }
};

}  // namespace gaitspace::experiments
