#include "gaitspace/physics/metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace gaitspace::physics {

namespace {

constexpr MetricInfo kMetrics[] = {
    {"penetration_m", "m", Tier::kKinematic, "deepest sole point below the floor"},
    {"float_m", "m", Tier::kKinematic, "mean height of the lowest sole point"},
    {"airborne_frac", "1", Tier::kKinematic, "frames with no sole point on the floor that are not free fall"},
    {"flight_frac", "1", Tier::kKinematic, "frames with no sole point on the floor in free fall (a run's flight)"},
    {"skate_m_per_m", "m/m", Tier::kKinematic, "sole travel while on the floor per metre walked"},
    {"cleanup_foot_shift_m", "m", Tier::kKinematic, "most a foot was moved to plant it (gait models)"},
    {"cleanup_root_drop_m", "m", Tier::kKinematic, "most the root was lowered so the legs reach (gait models)"},
    {"id_residual_mean_bw", "bw", Tier::kInverseDynamics, "root force contacts cannot supply, mean"},
    {"id_residual_p95_bw", "bw", Tier::kInverseDynamics, "root force contacts cannot supply, 95th percentile"},
    {"id_loaded_slide_m_per_m", "m/m", Tier::kInverseDynamics, "sole slide weighted by the load it carries, per metre walked"},
    {"id_torque_rms_nm_per_kg", "N m/kg", Tier::kInverseDynamics, "joint torque rms per kg"},
    {"id_torque_peak_nm_per_kg", "N m/kg", Tier::kInverseDynamics, "joint torque peak per kg"},
    {"fell", "1", Tier::kForward, "1 if the humanoid fell"},
    {"fall_time_s", "s", Tier::kForward, "time of the fall (the rollout length if it did not fall)"},
    {"assist_force_mean_bw", "bw", Tier::kForward, "root assist force, mean"},
    {"assist_force_p95_bw", "bw", Tier::kForward, "root assist force, 95th percentile"},
    {"assist_torque_rms_nm_per_kg", "N m/kg", Tier::kForward, "root assist torque rms per kg"},
    {"foot_slip_m_per_m", "m/m", Tier::kForward, "simulated sole slip in contact per metre walked"},
    {"torque_rms_nm_per_kg", "N m/kg", Tier::kForward, "joint torque rms per kg"},
    {"torque_peak_ratio", "1", Tier::kForward, "peak joint torque / its limit"},
    {"saturation_frac", "1", Tier::kForward, "fraction of joint-torque samples at their limit"},
    {"tracking_error_deg", "deg", Tier::kForward, "rms joint angle error"},
    {"tracking_error_m", "m", Tier::kForward, "rms body position error"},
    {"cost_of_transport", "1", Tier::kForward, "positive mechanical work / (m g distance)"},
};

size_t IndexOf(std::string_view name) {
  for (size_t i = 0; i < std::size(kMetrics); ++i) {
    if (kMetrics[i].name == name) return i;
  }
  return std::size(kMetrics);
}

}  // namespace

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string_view TierName(Tier tier) {
  switch (tier) {
    case Tier::kKinematic: return "kinematic";
    case Tier::kInverseDynamics: return "inverse dynamics";
    case Tier::kForward: return "forward simulation";
  }
  return "?";
}

std::span<const MetricInfo> AllMetrics() { return kMetrics; }

const MetricInfo* FindMetric(std::string_view name) {
  const size_t i = IndexOf(name);
  return i < std::size(kMetrics) ? &kMetrics[i] : nullptr;
}

void MetricSet::Set(std::string_view name, double value) {
  assert(FindMetric(name) != nullptr);
  for (auto& [n, v] : values_) {
    if (n == name) {
      v = value;
      return;
    }
  }
  values_.emplace_back(std::string(name), value);
}

std::optional<double> MetricSet::Get(std::string_view name) const {
  for (const auto& [n, v] : values_) {
    if (n == name) return v;
  }
  return std::nullopt;
}

std::vector<std::pair<std::string, double>> MetricSet::Values() const {
  std::vector<std::pair<std::string, double>> out = values_;
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return IndexOf(a.first) < IndexOf(b.first); });
  return out;
}

std::vector<std::string> MetricSet::NonFinite() const {
  std::vector<std::string> out;
  for (const auto& [n, v] : Values()) {
    if (!std::isfinite(v)) out.push_back(n);
  }
  return out;
}

void MetricSet::Merge(const MetricSet& other) {
  for (const auto& [n, v] : other.values_) Set(n, v);
}

}  // namespace gaitspace::physics
