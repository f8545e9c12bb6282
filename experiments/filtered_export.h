// The physically filtered gait set (issue 5, item 5): every plausible row of a sweep with at
// least a given margin, written as BVH or glTF (N strides) for an engine or a crowd system, plus
// `set.json` (the selected blends as a gait set, one gait per blend) and `selection.json` (for
// each: name, id, key, weights, margin, verdict and every metric it was chosen on, with the
// sweep's metadata and the export's options). An earlier export in the same folder (its
// selection.json) is replaced: its files are removed first.
//
// Margin of a row = min over the thresholds on metrics it measured of the relative distance to
// the bound: (max - value) / |max| or (value - min) / |min| (the plain difference when the bound
// is 0). Positive inside every bound; a plausible row has margin >= 0. Rows without a measured
// thresholded metric have no margin and are not exported.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/results_csv.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/physics/verdict.h"

namespace gaitspace::experiments {

std::optional<double> PlausibleMargin(const PointResult& row, const physics::ThresholdTable& thresholds);

struct ExportOptions {
  std::string csv_path;  // names the source in errors and in selection.json
  std::string set_path;
  std::string out_dir;   // created if missing
  double min_margin = 0;
  int cycles = 4;        // strides per BVH
  double fps = 30;
  // "bvh": one BLEND.bvh each; "gltf": one blends.glb (glTF 2.0, motion/gltf_writer.h) with an
  // animation per blend, named as the blend (selection.json: "gltf", and "animation" per blend).
  std::string format = "bvh";
  bool IsValid(std::string* error) const;
};

struct ExportedBlend {
  std::string name;  // "blend_<id>", also the BVH's stem and the gait's name in set.json
  const PointResult* row = nullptr;
  double margin = 0;
};

// Errors: invalid options, a set whose gaits are not the CSV's or whose fingerprint is not the
// one the sweep recorded, a blend or write that fails (naming the file).
Expected<std::vector<ExportedBlend>> ExportPlausible(const ResultsCsvContents& csv, const gait::GaitSet& set,
                                                     std::string_view set_bytes, const ExportOptions& options);

}  // namespace gaitspace::experiments
