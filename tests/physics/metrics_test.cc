// metrics.h: the metric table and MetricSet.
#include "gaitspace/physics/metrics.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

namespace gaitspace::physics {
namespace {

TEST(MetricsTest, TableHoldsDesignsNamesOnceWithUnits) {
  std::set<std::string_view> names;
  for (const MetricInfo& m : AllMetrics()) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_FALSE(m.unit.empty()) << m.name;
    EXPECT_FALSE(m.description.empty()) << m.name;
    EXPECT_EQ(FindMetric(m.name), &m);
  }
  for (const char* name : {"penetration_m", "float_m", "airborne_frac", "skate_m_per_m", "id_residual_mean_bw",
                           "id_residual_p95_bw", "id_torque_rms_nm_per_kg", "id_torque_peak_nm_per_kg", "fell",
                           "fall_time_s", "assist_force_mean_bw", "assist_force_p95_bw", "assist_torque_rms_nm_per_kg",
                           "foot_slip_m_per_m", "torque_rms_nm_per_kg", "torque_peak_ratio", "saturation_frac",
                           "tracking_error_deg", "tracking_error_m", "cost_of_transport"}) {
    EXPECT_NE(FindMetric(name), nullptr) << name;
  }
  EXPECT_EQ(FindMetric("no_such_metric"), nullptr);
  EXPECT_EQ(FindMetric("penetration_m")->tier, Tier::kKinematic);
  EXPECT_EQ(FindMetric("id_residual_p95_bw")->tier, Tier::kInverseDynamics);
  EXPECT_EQ(FindMetric("fell")->tier, Tier::kForward);
}

TEST(MetricsTest, SetKeepsTableOrderOverwritesAndFindsNonFinite) {
  MetricSet s;
  EXPECT_FALSE(s.Get("float_m").has_value());
  s.Set("id_residual_mean_bw", 0.02);
  s.Set("penetration_m", 0.001);
  s.Set("float_m", NAN);
  s.Set("penetration_m", 0.002);
  const auto values = s.Values();
  ASSERT_EQ(values.size(), 3u);
  EXPECT_EQ(values[0].first, "penetration_m");
  EXPECT_EQ(values[0].second, 0.002);
  EXPECT_EQ(values[1].first, "float_m");
  EXPECT_EQ(values[2].first, "id_residual_mean_bw");
  EXPECT_EQ(s.NonFinite(), std::vector<std::string>{"float_m"});
  MetricSet t;
  t.Set("float_m", 0.01);
  t.Set("fell", 1);
  s.Merge(t);
  EXPECT_EQ(*s.Get("float_m"), 0.01);
  EXPECT_EQ(*s.Get("fell"), 1.0);
  EXPECT_TRUE(s.NonFinite().empty());
}

}  // namespace
}  // namespace gaitspace::physics
