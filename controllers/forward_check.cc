#include "controllers/forward_check.h"

#include <algorithm>
#include <string>

namespace gaitspace::controllers {

bool IsCalibratedForward(const ForwardOptions& options) {
  return options.controller == kDefaultController && options.assist &&
         options.whole_body.contact_law == ContactLaw::kMuJoCo;
}

physics::ThresholdTable DefaultThresholdsFor(const std::optional<ForwardOptions>& forward) {
  physics::ThresholdTable t = physics::DefaultThresholds();
  if (!forward || IsCalibratedForward(*forward)) return t;
  std::erase_if(t.rows, [](const physics::Threshold& row) {
    const physics::MetricInfo* info = physics::FindMetric(row.metric);
    return info != nullptr && info->tier == physics::Tier::kForward;
  });
  return t;
}

Status AddForwardTier(const physics::Humanoid& humanoid, const mjModel* m, const ForwardOptions& options,
                      physics::CheckResult* result, std::vector<TraceRow>* trace) {
  if (result == nullptr || !result->reference) return Error{"the check kept no reference to simulate"};
  ForwardOptions o = options;
  o.rollout.trace = trace != nullptr;
  Expected<ForwardResult> f = RunForward(humanoid, m, *result->reference, o);
  if (!f) return Error{"forward simulation: " + f.error()};
  result->metrics.Merge(f->metrics);
  result->tiers_run.emplace_back(physics::TierName(physics::Tier::kForward));
  for (const std::string& why : f->instabilities) result->instabilities.push_back("forward simulation: " + why);
  if (trace != nullptr) *trace = std::move(f->trace);
  return {};
}

}  // namespace gaitspace::controllers
