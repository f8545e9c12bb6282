// The plausibility metrics of DESIGN §4: names, units and tiers, and a set of measured values.
//
// Tier 1, kinematic (the reference alone, sole points of the humanoid, floor z = 0):
//   penetration_m    deepest sole point below the floor, max over frames (>= 0)
//   float_m          mean over frames of the lowest sole point's height (negative if it sinks)
//   airborne_frac    fraction of frames with no sole point within the contact band of the floor
//   skate_m_per_m    horizontal travel of sole points while within the contact band, summed
//                    over the points of each foot, per metre the root walked (mean of the feet)
//   cleanup_foot_shift_m, cleanup_root_drop_m   gait models only: the foot-contact clean-up
//                    (contact_cleanup.h) the blend needed, max over frames; reported, not judged
// Tier 2, contact-consistent inverse dynamics (the reference alone, no simulation):
//   id_residual_mean_bw / id_residual_p95_bw   root force that no non-negative friction-cone
//                    contact forces at touching sole points supply, / (m g); mean and 95th pct
//   id_torque_rms_nm_per_kg / id_torque_peak_nm_per_kg   joint torques / total mass
// Tier 3, forward simulation (the humanoid tracking the reference with a controller):
//   fell, fall_time_s, assist_force_mean_bw, assist_force_p95_bw, assist_torque_rms_nm_per_kg,
//   foot_slip_m_per_m, torque_rms_nm_per_kg, torque_peak_ratio (peak / limit), saturation_frac,
//   tracking_error_deg, tracking_error_m, cost_of_transport (positive work / (m g distance)).
// Each metric's exact formula is documented where it is computed (kinematic_metrics.h,
// inverse_dynamics.h, rollout.h).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gaitspace::physics {

enum class Tier { kKinematic, kInverseDynamics, kForward };
std::string_view TierName(Tier tier);

struct MetricInfo {
  std::string_view name;
  std::string_view unit;  // "m", "1" (a fraction), "bw" (body weights), ...
  Tier tier;
  std::string_view description;
};

// Every metric, in report order.
std::span<const MetricInfo> AllMetrics();
// The metric of that name, or null.
const MetricInfo* FindMetric(std::string_view name);

// The p-quantile (p in [0, 1]) of `values`, linear between order statistics; 0 if empty.
double Percentile(std::vector<double> values, double p);

// Measured values by name; a tier that was not run leaves its metrics out.
class MetricSet {
 public:
  // Sets a known metric (asserts the name is one of AllMetrics()).
  void Set(std::string_view name, double value);
  std::optional<double> Get(std::string_view name) const;
  // (name, value) in the order of AllMetrics().
  std::vector<std::pair<std::string, double>> Values() const;
  // Names of metrics whose value is NaN or infinite.
  std::vector<std::string> NonFinite() const;
  // Adds every value of `other` (overwriting).
  void Merge(const MetricSet& other);

 private:
  std::vector<std::pair<std::string, double>> values_;
};

}  // namespace gaitspace::physics
