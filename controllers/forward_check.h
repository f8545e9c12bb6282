// The forward tier added to a plausibility check (DESIGN §4 tier 3): the chosen controller
// tracks the reference the check judged (physics::CheckOptions::keep_reference, so a gait's
// cleaned feet are tracked, not its raw ones) and the rollout's metrics join the result, which
// is judged again (physics::Rejudge). The default thresholds hold no forward metric: on real
// walks the controllers measure themselves, not the motion (docs/controllers.md), so the tier
// is reported; a --thresholds table that bounds forward metrics makes them count. A rollout's
// instabilities (MuJoCo warnings, non-finite states) make the verdict unstable.
#pragma once

#include <vector>

#include <mujoco/mujoco.h>

#include "controllers/forward_metrics.h"
#include "gaitspace/expected.h"
#include "gaitspace/physics/check.h"

namespace gaitspace::controllers {

// `result` must hold its reference (keep_reference). `m` from physics::LoadModel(humanoid).
// With `trace` non-null, the rollout's per-step rows are returned there. Errors: no reference
// in the result, invalid options, a rollout that cannot start (rollout.h).
Status AddForwardTier(const physics::Humanoid& humanoid, const mjModel* m, const ForwardOptions& options,
                      const physics::ThresholdTable& thresholds, physics::CheckResult* result,
                      std::vector<TraceRow>* trace = nullptr);

}  // namespace gaitspace::controllers
