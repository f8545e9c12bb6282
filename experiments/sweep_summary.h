// The JSON summary of a sweep: what was swept, how many points were plausible, how many
// rollouts and how long it took, and for a limit search every ray's limit with the curve
// behind it (every t asked for and its verdict).
//
//   {"set": ..., "csv": ..., "mode": "line" | "direction" | "grid" | "samples" | "limits",
//    "gaits": [...], "jobs": N, "points": N, "rollouts": N, "resumed": N, "plausible": N,
//    "implausible": N, "unstable": N, "errors": N, "plausible_fraction": x, "wall_time_s": x,
//    "stopped": bool,
//    "limits": [{"ray": "+tired", "origin": {gait: w}, "direction": {gait: w},
//                "status": "found" | "not found within range" | "implausible at the origin" | "stopped",
//                "limit": t | null, "bracket": [lo, hi] | null, "limit_weights": {gait: w} | null,
//                "samples": [{"t": t, "plausible": bool}, ...]}, ...],
//    "limit_search": {"max_weight": x, "bracket_step": x, "tolerance": x, "evaluations": N}}
//
// "limit" is the last plausible t (the boundary lies in "bracket", at most "tolerance" wide).
#pragma once

#include <string>
#include <vector>

#include "experiments/limit_search.h"
#include "experiments/sweep.h"
#include "gaitspace/base/expected.h"

namespace gaitspace::experiments {

struct SweepSummary {
  std::string set_path;
  std::string csv_path;
  std::string mode;
  std::vector<std::string> gaits;
  int jobs = 1;
  SweepCounts counts;
  double wall_time_s = 0;
  bool stopped = false;
  // --limits only:
  std::vector<Ray> rays;
  LimitSearchResult limits;
  LimitSearchOptions limit_options;
};

std::string SummaryToJson(const SweepSummary& summary);
Status WriteSummary(const std::string& path, const SweepSummary& summary);

}  // namespace gaitspace::experiments
