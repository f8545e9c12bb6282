// The markdown report of an experiment (DIR/report.md): what ran, the sweep's figures
// (points, rollouts, plausible fraction, wall time) and its answer: for a limit search one row
// per ray (limit, bracket, the metrics that fail at the bracket's implausible end, points
// used), for a grid the plausible regions and whether one holds the inputs' hull
// (plausible_region.h). Every number is read from the sweep's own files.
#pragma once

#include <string>
#include <vector>

#include "experiments/experiment_config.h"
#include "experiments/results_csv.h"

namespace gaitspace::experiments {

// `summary_json`: the sweep's --summary file; `commands`: the steps as typed.
Expected<std::string> ExperimentReport(const ExperimentConfig& config, const std::string& summary_json,
                                       const ResultsCsvContents& csv, const std::vector<std::string>& commands);

// The metric names of a row's reasons ("skate_m_per_m 0.6 > max 0.45" -> "skate_m_per_m").
std::vector<std::string> FailingMetrics(const PointResult& row);

}  // namespace gaitspace::experiments
