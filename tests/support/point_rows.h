// Sweep rows for the experiments' tests (the one builder of issue 15; header-only, so that the
// support library needs no experiments target): a row of weights over named gaits, no metric
// measured, and the verdict with its reasons.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "experiments/point_result.h"
#include "experiments/results_csv.h"
#include "experiments/weight_sampler.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::testing {

// Row `id` at weights `w` over `names` (key: experiments::PointKey), every metric unmeasured.
inline experiments::PointResult PointRow(const std::vector<std::string>& names, int id, std::vector<double> w,
                                         experiments::PointVerdict verdict = experiments::PointVerdict::kPlausible,
                                         std::vector<std::string> reasons = {}) {
  experiments::PointResult r;
  r.id = id;
  r.key = experiments::PointKey(names, w);
  r.weights = std::move(w);
  r.metrics.resize(physics::AllMetrics().size());
  r.verdict = verdict;
  r.reasons = std::move(reasons);
  return r;
}

// Plausible or implausible (with `reason`).
inline experiments::PointResult PointRow(const std::vector<std::string>& names, int id, std::vector<double> w,
                                         bool plausible, const std::string& reason = "skate_m_per_m 0.5 > max 0.45") {
  return plausible ? PointRow(names, id, std::move(w))
                   : PointRow(names, id, std::move(w), experiments::PointVerdict::kImplausible, {reason});
}

// Sets a metric of a row by name (which must be one of physics::AllMetrics()).
inline void SetMetric(experiments::PointResult* r, std::string_view name, double value) {
  r->metrics[static_cast<size_t>(physics::FindMetric(name) - physics::AllMetrics().data())] = value;
}

// A sweep's contents: these rows over these gaits, no metadata.
inline experiments::ResultsCsvContents RowsCsv(std::vector<std::string> names, std::vector<experiments::PointResult> rows) {
  experiments::ResultsCsvContents c;
  c.gait_names = std::move(names);
  c.rows = std::move(rows);
  return c;
}

}  // namespace gaitspace::testing
