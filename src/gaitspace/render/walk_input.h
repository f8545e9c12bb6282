// WalkInput: what the renderer and the viewer show, loaded from a gait set (any blend of its
// gaits) or from a raw clip, with the humanoid and MuJoCo model the physics check judges it on.
//
// The humanoid comes from physics::BuildSetHumanoid / BuildClipHumanoid, exactly as
// `gaitspace check` builds it, so what is seen is what is judged. The kinematic reference of a
// blend has its feet cleaned (physics/contact_cleanup.h) as the check does before judging; when
// the clean-up fails (an unreachable plant) the blend's own feet are shown and `note` says why.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gaitspace/expected.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/physics/check.h"
#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/reference.h"

namespace gaitspace::render {

struct WalkInput {
  std::string path;
  std::optional<gait::GaitSet> set;    // a gait-set input (.json)
  std::optional<motion::Motion> clip;  // a clip input (.bvh)
  physics::Humanoid humanoid;
  physics::MjModelPtr model;
  // Gait names of a set input, in the set's order (empty for a clip).
  std::vector<std::string> GaitNames() const;
};

// Loads SET.json or CLIP.bvh (by extension). Errors name the file.
Expected<WalkInput> LoadWalkInput(const std::string& path, const physics::HumanoidOptions& options = {});

// One weight per gait of the set (missing names weigh 0) from "NAME=W,..."; empty text gives
// the average (all 0). Errors: a clip input given weights, an unknown or repeated name (the
// message lists the set's names), a malformed list.
Expected<std::vector<double>> ParseInputWeights(const WalkInput& input, const std::string& text);

struct WalkReference {
  physics::Reference reference;
  std::string note;  // empty, or why the feet were not cleaned
};

// The kinematic reference of the blend `weights` (set inputs; one per gait) or of the clip
// (weights ignored), sampled at the model's timestep: whole strides covering at least
// `min_seconds` (> 0), for a clip no more than its steady segment (a loop is played on).
// clean_feet: gait sets only, as physics::CheckOptions does.
Expected<WalkReference> BuildWalkReference(const WalkInput& input, const std::vector<double>& weights,
                                           double min_seconds, bool clean_feet = true);

// The default verdict of the same blend or clip, as `check` judges it: physics::CheckGait /
// CheckClip with default options, then (unless unstable) the forward tier with the default
// tracker (controllers/forward_check.h).
Expected<physics::CheckResult> CheckWalk(const WalkInput& input, const std::vector<double>& weights);

}  // namespace gaitspace::render
