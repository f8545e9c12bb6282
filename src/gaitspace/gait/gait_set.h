// GaitSet: several fitted gaits on one skeleton and one posture space, with names, stored as
// versioned JSON (DESIGN §3). Loading checks the format and version, every size and that every
// number is finite; errors name the file and the field, e.g.
// "set.json: gaits[1].components[0].direction: expected 66 numbers, found 65".
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/gait_model.h"

namespace gaitspace::gait {

inline constexpr int kGaitSetVersion = 1;

struct GaitSet {
  std::shared_ptr<const PostureSpace> space;
  std::vector<GaitModel> gaits;                 // each gait's space is `space`
  std::vector<std::optional<GaitFitSummary>> fits;  // (gaits.size()): how each was fitted, if known

  // Index of the gait with this name, or -1.
  int Find(std::string_view name) const;
  // Adds a gait; fails if its name is taken or its space differs from the set's.
  Status Add(GaitModel gait, std::optional<GaitFitSummary> fit = std::nullopt);
};

std::string GaitSetToJson(const GaitSet& set);
Expected<GaitSet> GaitSetFromJson(std::string_view text, std::string_view source_name);
Status WriteGaitSet(const std::string& path, const GaitSet& set);
Expected<GaitSet> ReadGaitSet(const std::string& path);

}  // namespace gaitspace::gait
