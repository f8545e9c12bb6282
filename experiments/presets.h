// Named weight presets for a user's CI (issue 5, item 8): `gaitspace sweep SET.json --presets
// PRESETS.toml --junit OUT.xml` judges each preset and writes one JUnit test case per preset.
//
//   [presets]                       # name = weights, in name order
//   tired_strong = "tired=1.5"
//   [[preset]]                      # or a list, in file order (after [presets])
//   name = "half_way"
//   weights = "normal=0.5,tired=0.5"
//
// Weights are `check --weights` text (gait::ParseWeights); gaits not named weigh 0. Errors name
// the file, line and preset: a bad weight text, a gait the set does not have, a repeated name.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/point_result.h"
#include "gaitspace/base/expected.h"

namespace gaitspace::experiments {

struct WeightPreset {
  std::string name;
  std::vector<double> weights;  // (num_gaits), the set's order
};

Expected<std::vector<WeightPreset>> ParsePresets(std::string_view text, std::string_view source,
                                                 std::span<const std::string> gait_names);
Expected<std::vector<WeightPreset>> ReadPresets(const std::string& path, std::span<const std::string> gait_names);

// JUnit XML: one <testsuite name=suite> with a <testcase> per preset (classname = suite);
// a preset that is not plausible gets <failure message="VERDICT">reasons, one per line</failure>.
// No timings, so the same results give the same bytes.
std::string JunitXml(const std::string& suite, const std::vector<WeightPreset>& presets,
                     const std::vector<PointResult>& results);

}  // namespace gaitspace::experiments
