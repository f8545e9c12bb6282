// The motion a gait's verdict judged, as a clip: `check` of a gait model cleans its feet first
// (contact_cleanup.h), so what `blend --bvh` and `export` write must be that cleaned motion,
// not the raw blend, or a filtered set would not pass its own check as clips.
//
// The blend is sampled as gait::SampleGait does (same frames, channels and conventions); with a
// clean-up, the reference of the same strides is built at the simulation rate and cleaned, and
// every frame takes the cleaned pose of the nearest reference sample (QposToPose: the legs'
// rotations and the root; everything else as sampled).
#pragma once

#include <optional>
#include <string>

#include <mujoco/mujoco.h>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/gait/posture_series.h"
#include "gaitspace/gait/posture_space.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/physics/contact_cleanup.h"
#include "gaitspace/physics/humanoid.h"

namespace gaitspace::physics {

struct JudgedMotion {
  motion::Motion motion;
  bool cleaned = false;  // false: no clean-up asked, or it failed (`why` says why)
  std::string why;
};

// `m` must come from LoadModel(humanoid), humanoid from BuildSetHumanoid of the set `space`
// belongs to. Errors: invalid sampling options, a non-finite blend, a pose the root's channels
// cannot express. A clean-up that fails (plants out of reach) is no error: the raw blend is
// returned with `why` set, as `check` judges it then.
Expected<JudgedMotion> SampleJudgedGait(const Humanoid& humanoid, const mjModel* m, const gait::PostureSeries& series,
                                        const gait::PostureSpace& space, const gait::GaitSamplingOptions& sampling,
                                        const std::optional<ContactCleanupOptions>& cleanup);

}  // namespace gaitspace::physics
