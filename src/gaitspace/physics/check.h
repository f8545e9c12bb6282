// The plausibility check (DESIGN §4) as one job: build the humanoid, sample the reference, run
// the tiers, judge. Plain data in, plain data out.
//
// The humanoid of a gait set is built once from the set (its average gait, whose stance
// frames fit the soles), so every blend of the set is judged on the same body and a sweep can
// share one mjModel. The humanoid of a raw clip is built from the clip itself.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/gait_cycles.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/gait/posture_series.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/physics/contact_cleanup.h"
#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/inverse_dynamics.h"
#include "gaitspace/physics/kinematic_metrics.h"
#include "gaitspace/physics/metrics.h"
#include "gaitspace/physics/reference.h"
#include "gaitspace/physics/verdict.h"

namespace gaitspace::physics {

// An airborne frame whose root needs at most this much force (in body weights) is free fall.
inline constexpr double kFreeFallToleranceBw = 0.25;

struct CheckOptions {
  HumanoidOptions humanoid;
  ReferenceOptions reference;
  KinematicOptions kinematic;
  InverseDynamicsOptions inverse_dynamics;
  ThresholdTable thresholds = DefaultThresholds();
  // Gait models only: clean the feet before judging (contact_cleanup.h), as any engine would
  // after blending; unset judges the blend's own feet.
  std::optional<ContactCleanupOptions> contact_cleanup = ContactCleanupOptions{};
  // Keep the judged reference in the result (for a forward tier run on it afterwards).
  bool keep_reference = false;
  bool IsValid(std::string* error) const;
};

struct CheckResult {
  Verdict verdict;
  MetricSet metrics;
  std::vector<std::string> tiers_run;  // TierName() of each tier measured
  InverseDynamicsResult inverse_dynamics;  // per-frame detail (for --trace)
  std::optional<ContactCleanupSummary> cleanup;  // set when the feet were cleaned (gaits)
  std::vector<std::string> instabilities;  // what made the verdict unstable, if anything
  // Implausible whatever the thresholds say, e.g. "feet not cleaned: ..." (reasons as given).
  std::vector<std::string> findings;
  std::optional<Reference> reference;  // the reference judged (cleaned if so), with keep_reference
  std::string gait_rule;  // clips: how the judged frames were chosen ("no gait: ..." for a whole clip)
  double reference_duration_s = 0;
};

// The check in two steps, so that a caller adding a tier (the forward tier,
// controllers/subject.h) judges once, at the end: Measure* run the kinematic and
// inverse-dynamics tiers and collect metrics, instabilities and findings, leaving the verdict
// unset; JudgeCheck computes it. Check* are both steps.

// The verdict from the result's metrics, instabilities and findings: unstable if any
// instability or non-finite metric (IsUnstable), else implausible if a threshold fails or there
// is a finding, else plausible.
void JudgeCheck(const ThresholdTable& thresholds, CheckResult* result);
// True when the measurements are numerically unstable (what JudgeCheck calls unstable): a
// motion that is not simulated further.
bool IsUnstable(const CheckResult& result);

// Measures a reference as it is (no clean-up).
Expected<CheckResult> MeasureReference(const Humanoid& humanoid, const mjModel* m, const Reference& reference,
                                       const CheckOptions& options);
// Measures a blend (any series on the set's posture space) on a humanoid from BuildSetHumanoid,
// its feet cleaned first unless options.contact_cleanup is unset.
Expected<CheckResult> MeasureGait(const Humanoid& humanoid, const mjModel* m, const gait::PostureSeries& series,
                                  const gait::PostureSpace& space, const CheckOptions& options);
// Measures a raw clip's gait (`cycles`: the clip's, from gait::FindGaitCyclesOrWholeClip with
// options.reference.cycle) on a humanoid from BuildClipHumanoid.
Expected<CheckResult> MeasureClip(const Humanoid& humanoid, const mjModel* m, const motion::Motion& clip,
                                  const gait::GaitCycles& cycles, const CheckOptions& options);

// Judges a reference as it is (no clean-up): the tiers, then the verdict.
Expected<CheckResult> CheckReference(const Humanoid& humanoid, const mjModel* m, const Reference& reference,
                                     const CheckOptions& options);

// The humanoid for every blend of a set (see above).
Expected<Humanoid> BuildSetHumanoid(const gait::GaitSet& set, const HumanoidOptions& options);
// The humanoid for a raw clip, fitted on its gait (`cycles` as for MeasureClip); the second form
// finds the gait itself.
Expected<Humanoid> BuildClipHumanoid(const motion::Motion& clip, const gait::GaitCycles& cycles,
                                     const HumanoidOptions& options);
Expected<Humanoid> BuildClipHumanoid(const motion::Motion& clip, const HumanoidOptions& options,
                                     const gait::GaitCycleOptions& cycle = {});

// Judges a blend: MeasureGait, then JudgeCheck.
Expected<CheckResult> CheckGait(const Humanoid& humanoid, const mjModel* m, const gait::PostureSeries& series,
                                const gait::PostureSpace& space, const CheckOptions& options);
// Judges a raw clip on a humanoid from BuildClipHumanoid: its gait found, MeasureClip, JudgeCheck.
Expected<CheckResult> CheckClip(const Humanoid& humanoid, const mjModel* m, const motion::Motion& clip,
                                const CheckOptions& options);

}  // namespace gaitspace::physics
