// Experiment configs (issue 5, item 6): one TOML file says which gait set, which sweep, which
// plots and which export; `gaitspace experiment FILE.toml [-o DIR]` turns it into the
// gaitspace commands below and runs them, so an experiment is exactly the commands a user
// could type (they are printed and kept in DIR/experiment.json).
//
//   name = "filtered_set"                   # required; the default output is out/experiments/NAME
//   description = "..."
//   [set]                                   # one of:
//   clips = ["{shared}/bandai-namco-walk/*.bvh"]   # globs, fitted by `gaitspace fit` -> DIR/set.json
//   file = "some/set.json"                  # an existing set
//   fit_args = ["--pcs", "8"]               # extra `fit` options (optional)
//   [sweep]
//   mode = "limits" | "line" | "direction" | "grid" | "samples"   # limits or a weight shape (weight_shape.h)
//   gaits = ["elderly", "active"]           # the shape's gaits: line A:B, grid A,B (two), direction G (one)
//   origin = "normal"                       # limits: "average" (default) or a gait
//   range = [-1.0, 2.5]   step = 0.25   samples = 64   max_weight = 3.0   tolerance = 0.05
//   cycles = 10   jobs = 2   thresholds = "file.toml"
//   controller = "whole_body" | "none"      # the forward tier (default whole_body, as `sweep`)
//   [plots]
//   metrics = ["id_residual_mean_bw"]       # one plot per metric (and per line of a limit search)
//   formats = ["svg", "png"]                # default ["svg"]
//   [export]                                # optional: `gaitspace export --plausible`
//   min_margin = 0.0   cycles = 4   fps = 30
//
// Relative paths are relative to the config's folder; a leading "{shared}/" is $GAITSPACE_SHARED_DATA or,
// unset, the config folder's ../../shared/data (the repository's sibling shared/ folder).
// Unknown tables or keys and values of the wrong type are errors naming the file, line and key.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/weight_shape.h"
#include "gaitspace/base/expected.h"

namespace gaitspace::experiments {

struct ExperimentConfig {
  std::string name, description;
  std::vector<std::string> clip_globs;  // resolved paths (globs not expanded)
  std::string set_file;                 // resolved, or empty when clips are fitted
  std::vector<std::string> fit_args;
  std::string mode;  // "limits" or a WeightShapeKind's name
  std::vector<std::string> gaits;
  std::string origin = "average";
  std::optional<std::pair<double, double>> range;
  std::optional<double> step, max_weight, tolerance;
  std::optional<int> samples, cycles, jobs;
  std::string thresholds;               // resolved path or empty
  std::string controller;               // empty: sweep's default
  std::vector<std::string> plot_metrics;
  std::vector<std::string> plot_formats = {"svg"};
  bool do_export = false;
  std::optional<double> export_min_margin, export_fps;
  std::optional<int> export_cycles;
};

// The weight shape of a config whose mode is not "limits" (samples: `samples`, default 64).
WeightShape ExperimentShape(const ExperimentConfig& c);

// `config_dir` resolves relative paths; `shared_dir` replaces "{shared}".
Expected<ExperimentConfig> ParseExperimentConfig(std::string_view text, std::string_view source,
                                                 const std::string& config_dir, const std::string& shared_dir);
Expected<ExperimentConfig> ReadExperimentConfig(const std::string& path);

// One step of an experiment: a gaitspace command line (without the program name).
struct ExperimentStep {
  std::string what;               // "fit", "sweep", "plot", "export"
  std::vector<std::string> args;  // e.g. {"sweep", "DIR/set.json", "--limits", ...}
  bool may_fail = false;          // exit 1 (some implausible) is a result, not a failure
};

// The commands, given the expanded clip list (empty if the config names a set file) and the
// gait names of the set (needed for the plots of a limit search: one line per other gait).
std::vector<ExperimentStep> SetUpSteps(const ExperimentConfig& c, const std::vector<std::string>& clips,
                                       const std::string& out_dir);
std::vector<ExperimentStep> SweepSteps(const ExperimentConfig& c, const std::vector<std::string>& gait_names,
                                       const std::string& out_dir, bool resume);

// Paths inside the output folder.
std::string ExperimentSetPath(const ExperimentConfig& c, const std::string& out_dir);
std::string ExperimentCsvPath(const std::string& out_dir);
std::string ExperimentSummaryPath(const std::string& out_dir);

}  // namespace gaitspace::experiments
