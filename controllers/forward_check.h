// The forward tier added to a plausibility check (DESIGN §4 tier 3): the chosen controller
// tracks the reference the check measured (physics::CheckOptions::keep_reference, so a gait's
// cleaned feet are tracked, not its raw ones) and the rollout's metrics join the result, which
// is then judged once (physics::JudgeCheck; controllers/subject.h runs the whole pipeline). The default thresholds bound the forward metrics of the
// calibrated tracker (whole_body, assist on, MuJoCo's contact law; docs/calibration.md): the
// assist it needs and whether it fell. Other controllers measure themselves more than the motion
// (docs/controllers.md), so their metrics are reported unless a --thresholds table bounds them.
// A rollout's instabilities (MuJoCo warnings, non-finite states) make the verdict unstable.
#pragma once

#include <optional>
#include <vector>

#include <mujoco/mujoco.h>

#include "controllers/forward_metrics.h"
#include "gaitspace/base/expected.h"
#include "gaitspace/physics/check.h"

namespace gaitspace::controllers {

// True for the tracker the default forward bounds were calibrated on: whole_body, assist on,
// MuJoCo's contact law (its other gains are free: a user tuning them is judged by the same bounds).
bool IsCalibratedForward(const ForwardOptions& options);

// physics::DefaultThresholds() for a check whose forward tier runs `forward` (none: no forward
// tier, the table unchanged): the forward-tier rows are left out unless IsCalibratedForward, so
// another controller is reported, not judged. A --thresholds file applies over this table.
physics::ThresholdTable DefaultThresholdsFor(const std::optional<ForwardOptions>& forward);

// Measures the forward tier on `result`'s reference and adds its metrics, tier name and
// instabilities to `result` (judging is left to the caller: physics::JudgeCheck). `result` must
// hold its reference (keep_reference). `m` from physics::LoadModel(humanoid). With `trace`
// non-null, the rollout's per-step rows are returned there. Errors: no reference in the result,
// invalid options, a rollout that cannot start (rollout.h).
Status AddForwardTier(const physics::Humanoid& humanoid, const mjModel* m, const ForwardOptions& options,
                      physics::CheckResult* result, std::vector<TraceRow>* trace = nullptr);

}  // namespace gaitspace::controllers
