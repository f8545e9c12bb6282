// Subject: what gaitspace judges, built once, and the one pipeline that judges it (issue 15).
//
// A subject is a raw clip or a gait set, with the humanoid built from it (physics/check.h:
// from a set's average gait, or from the clip's own gait), that humanoid's MuJoCo model and the
// options it is judged with. A clip's gait is found once (gait::FindGaitCyclesOrWholeClip with
// options.check.reference.cycle) and serves both the humanoid and every reference.
//
//   Check(weights): blend (sets) -> reference -> clean feet (sets, unless options say raw) ->
//                   kinematic and inverse-dynamics tiers -> forward tier (unless unstable or
//                   options.forward is unset) -> judged once (physics::JudgeCheck).
//
// `check`, `sweep`, `experiment`, `render`, the viewer and the demo all take this path, so what
// one shows is what another judges. The subject is constant after it is built (the model is
// never written): one subject serves any number of threads, each call making its own mjData.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "controllers/forward_check.h"
#include "controllers/forward_metrics.h"
#include "gaitspace/base/expected.h"
#include "gaitspace/gait/gait_cycles.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/gait/posture_series.h"
#include "gaitspace/motion/conventions.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/physics/check.h"
#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/judged_motion.h"
#include "gaitspace/physics/reference.h"

namespace gaitspace::controllers {

// Everything a verdict depends on besides the motion: the judging flags `check` and `sweep`
// share (mass, cycles, a clip's segment and speed, feet, thresholds, controller).
struct JudgeOptions {
  // humanoid (mass), reference (strides; a clip's gait options), thresholds, feet clean-up.
  // keep_reference is set by the subject when a forward tier needs it.
  physics::CheckOptions check;
  // The forward tier (default: the calibrated tracker); unset: none. The thresholds should be
  // DefaultThresholdsFor(forward) (and a user's file over them): forward_check.h.
  std::optional<ForwardOptions> forward = ForwardOptions{};
  bool IsValid(std::string* error) const;
};

// The kinematic reference of a blend or clip, as shown (render, viewer).
struct ShownReference {
  physics::Reference reference;
  std::string note;  // empty, or why the feet were not cleaned
};

class Subject {
 public:
  // `name` starts every error message of the subject's (a path, usually). Errors: invalid
  // options, an empty set, a clip with no body root, a humanoid or model that cannot be built.
  static Expected<Subject> FromSet(gait::GaitSet set, JudgeOptions options, std::string name);
  static Expected<Subject> FromClip(motion::Motion clip, JudgeOptions options, std::string name);
  // SET.json or CLIP.bvh, by extension (conventions apply to clips). Errors name the file.
  static Expected<Subject> Load(const std::string& path, JudgeOptions options,
                                const motion::ConventionOptions& conventions = {});

  const std::string& name() const { return name_; }
  const JudgeOptions& options() const { return options_; }
  const gait::GaitSet* set() const { return set_ ? &*set_ : nullptr; }       // null for a clip
  const motion::Motion* clip() const { return clip_ ? &*clip_ : nullptr; }  // null for a set
  const physics::Humanoid& humanoid() const { return humanoid_; }
  const mjModel* model() const { return model_.get(); }
  // A clip's gait as found (null for a set).
  const gait::GaitCycles* cycles() const { return cycles_ ? &*cycles_ : nullptr; }
  // The set's gait names in its order (empty for a clip).
  std::vector<std::string> GaitNames() const;

  // One weight per gait of the set (missing names weigh 0) from "NAME=W,..."; empty text gives
  // the average (all 0). Errors: a clip given weights, an unknown or repeated name (the message
  // lists the set's names), a malformed list.
  Expected<std::vector<double>> ParseWeights(const std::string& text) const;
  // The blend of `weights` (one per gait). Errors: a clip, a weight count that is not the set's.
  Expected<gait::PostureSeries> Blend(const std::vector<double>& weights) const;

  // The verdict of the blend `weights` (sets; one per gait) or of the clip (weights empty), on
  // the pipeline above. With `trace` non-null and a forward tier, its per-step rows. Errors (no
  // name prefix; a failed blend begins "blend: "): those of the steps; a motion that measures
  // non-finite is a verdict (unstable), not an error.
  Expected<physics::CheckResult> Check(const std::vector<double>& weights,
                                       std::vector<TraceRow>* trace = nullptr) const;

  // The kinematic reference of the blend (or clip: weights ignored) at the model's timestep:
  // whole strides covering at least `min_seconds` (> 0), for a clip no more than its steady
  // segment (a loop is played on). clean_feet: sets only, with the check's clean-up options
  // (its defaults when the check judges raw feet). Errors begin with the name.
  Expected<ShownReference> Reference(const std::vector<double>& weights, double min_seconds,
                                     bool clean_feet = true) const;

  // The motion Check judges as a clip (sets; physics/judged_motion.h): the blend sampled, its
  // feet cleaned with the check's clean-up options (raw when the check judges raw feet). What
  // `blend --bvh`, `export` and the viewer's export write. Errors: as SampleJudgedGait.
  Expected<physics::JudgedMotion> SampleJudged(const std::vector<double>& weights,
                                               const gait::GaitSamplingOptions& sampling) const;

 private:
  Subject(JudgeOptions options, std::string name) : name_(std::move(name)), options_(std::move(options)) {}
  // `s` with its set or clip given, built (humanoid, model, a clip's gait).
  static Expected<Subject> Built(Subject s);
  Status Build();

  std::string name_;
  JudgeOptions options_;
  std::optional<gait::GaitSet> set_;
  std::optional<motion::Motion> clip_;
  std::optional<gait::GaitCycles> cycles_;
  physics::Humanoid humanoid_;
  physics::MjModelPtr model_;
};

}  // namespace gaitspace::controllers
