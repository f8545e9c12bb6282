#include "controllers/forward_check.h"

#include <string>

namespace gaitspace::controllers {

Status AddForwardTier(const physics::Humanoid& humanoid, const mjModel* m, const ForwardOptions& options,
                      const physics::ThresholdTable& thresholds, physics::CheckResult* result,
                      std::vector<TraceRow>* trace) {
  if (result == nullptr || !result->reference) return Error{"the check kept no reference to simulate"};
  ForwardOptions o = options;
  o.rollout.trace = trace != nullptr;
  Expected<ForwardResult> f = RunForward(humanoid, m, *result->reference, o);
  if (!f) return Error{"forward simulation: " + f.error()};
  result->metrics.Merge(f->metrics);
  result->tiers_run.emplace_back(physics::TierName(physics::Tier::kForward));
  for (const std::string& why : f->instabilities) result->instabilities.push_back("forward simulation: " + why);
  physics::Rejudge(thresholds, result);
  if (trace != nullptr) *trace = std::move(f->trace);
  return {};
}

}  // namespace gaitspace::controllers
