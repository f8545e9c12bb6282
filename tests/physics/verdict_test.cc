// verdict.h: thresholds (defaults, TOML overrides and their errors) and Judge.
#include "gaitspace/physics/verdict.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_paths.h"

namespace gaitspace::physics {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(VerdictTest, DefaultsNameKnownMetricsWithABound) {
  const ThresholdTable t = DefaultThresholds();
  EXPECT_FALSE(t.rows.empty());
  for (const Threshold& row : t.rows) {
    EXPECT_NE(FindMetric(row.metric), nullptr) << row.metric;
    EXPECT_TRUE(row.min || row.max) << row.metric;
    if (row.min && row.max) {
      EXPECT_LE(*row.min, *row.max) << row.metric;
    }
  }
}

TEST(VerdictTest, OverrideErrorsNameFileLineAndKey) {
  struct Case {
    const char* text;
    const char* expect;
  } cases[] = {
      {"[no_such_metric]\nmax = 1\n", "t.toml:1: unknown metric 'no_such_metric'"},
      {"\n[float_m]\nmaximum = 1\n", "t.toml:3: float_m.maximum: expected min or max"},
      {"[float_m]\nmax = \"big\"\n", "t.toml:2: float_m.max: expected a number or \"off\""},
      {"[float_m]\nmax = true\n", "t.toml:2: float_m.max: expected a number"},
      {"[float_m]\nmax = nan\n", "t.toml:2: float_m.max: expected a number"},
      {"float_m = 3\n", "t.toml:1: float_m: expected a table"},
      {"[float_m\nmax = 1\n", "t.toml:1:"},
  };
  for (const Case& c : cases) {
    Expected<ThresholdTable> t = ParseThresholds(c.text, "t.toml");
    ASSERT_FALSE(t.ok()) << c.text;
    EXPECT_TRUE(Contains(t.error(), c.expect)) << t.error();
    EXPECT_THAT(t.error(), Not(HasSubstr("\n"))) << t.error();
  }
  Expected<ThresholdTable> missing = ReadThresholds("/nonexistent/thresholds.toml");
  ASSERT_FALSE(missing.ok());
  EXPECT_TRUE(Contains(missing.error(), "/nonexistent/thresholds.toml")) << missing.error();
}

TEST(VerdictTest, OverridesReplaceAddAndRemoveBoundsAndRoundTrip) {
  Expected<ThresholdTable> t = ParseThresholds(
      "[id_residual_mean_bw]\nmax = 0.5\n[tracking_error_deg]\nmax = 7.123456789\n[float_m]\nmax = \"off\"\nmin = -0.01\n",
      "t.toml");
  ASSERT_TRUE(t.ok()) << t.error();
  EXPECT_EQ(*t->Find("id_residual_mean_bw")->max, 0.5);
  EXPECT_EQ(*t->Find("tracking_error_deg")->max, 7.123456789);  // written back exactly (was 4 digits)
  EXPECT_FALSE(t->Find("float_m")->max.has_value());
  EXPECT_EQ(*t->Find("float_m")->min, -0.01);
  Expected<ThresholdTable> back = ParseThresholds(FormatThresholds(*t), "again.toml", ThresholdTable{});
  ASSERT_TRUE(back.ok()) << back.error();
  for (const Threshold& row : t->rows) {
    if (!row.min && !row.max) continue;
    const Threshold* b = back->Find(row.metric);
    ASSERT_NE(b, nullptr) << row.metric;
    EXPECT_EQ(b->min, row.min) << row.metric;
    EXPECT_EQ(b->max, row.max) << row.metric;
  }
  // Whole numbers are written as TOML floats: beyond 2^53 an integer would not read back.
  ThresholdTable whole;
  whole.rows.push_back({"fall_time_s", std::nullopt, -1.1111111111111008e17});
  whole.rows.push_back({"skate_m_per_m", 3.0, 9.0});
  const std::string whole_text = FormatThresholds(whole);
  EXPECT_TRUE(Contains(whole_text, "max = -111111111111110080.0\n")) << whole_text;
  EXPECT_TRUE(Contains(whole_text, "min = 3.0\nmax = 9.0\n")) << whole_text;
  Expected<ThresholdTable> whole_back = ParseThresholds(whole_text, "whole.toml", ThresholdTable{});
  ASSERT_TRUE(whole_back.ok()) << whole_back.error();
  EXPECT_EQ(whole_back->Find("fall_time_s")->max, -1.1111111111111008e17);
  EXPECT_EQ(whole_back->Find("skate_m_per_m")->min, 3.0);
  // From a file.
  const std::string path = (std::filesystem::path(testing::TempDir()) / "thresholds.toml").string();
  std::ofstream(path) << "[skate_m_per_m]\nmax = 9\n";
  Expected<ThresholdTable> file = ReadThresholds(path);
  ASSERT_TRUE(file.ok()) << file.error();
  EXPECT_EQ(*file->Find("skate_m_per_m")->max, 9.0);
}

TEST(VerdictTest, JudgeNamesEveryFailingMetricWithValueAndBound) {
  ThresholdTable t;
  t.rows = {{"float_m", -0.02, 0.03}, {"id_residual_mean_bw", std::nullopt, 0.12}, {"tracking_error_deg", std::nullopt, 5}};
  MetricSet m;
  m.Set("float_m", 0.01);
  m.Set("id_residual_mean_bw", 0.05);
  Verdict ok = Judge(m, t);
  EXPECT_TRUE(ok.plausible());
  EXPECT_TRUE(ok.reasons.empty());
  EXPECT_EQ(VerdictName(ok.kind), "plausible");
  // tracking_error_deg was not measured: its bound does not apply.
  m.Set("float_m", -0.05);
  m.Set("id_residual_mean_bw", 0.281);
  Verdict bad = Judge(m, t);
  EXPECT_EQ(bad.kind, VerdictKind::kImplausible);
  ASSERT_EQ(bad.reasons.size(), 2u);
  EXPECT_EQ(bad.reasons[0], "float_m -0.05 < min -0.02");
  EXPECT_EQ(bad.reasons[1], "id_residual_mean_bw 0.281 > max 0.12");
  // Exactly at the bound is plausible.
  m.Set("float_m", -0.02);
  m.Set("id_residual_mean_bw", 0.12);
  EXPECT_TRUE(Judge(m, t).plausible());
}

TEST(VerdictTest, NonFiniteMetricsAndInstabilitiesAreUnstable) {
  MetricSet m;
  m.Set("float_m", 0.0);
  Verdict w = Judge(m, DefaultThresholds(), {"MuJoCo warning: Nan, Inf or huge value in QACC at DOF 3"});
  EXPECT_EQ(w.kind, VerdictKind::kUnstable);
  ASSERT_EQ(w.reasons.size(), 1u);
  EXPECT_TRUE(Contains(w.reasons[0], "QACC"));
  m.Set("id_residual_mean_bw", NAN);
  Verdict n = Judge(m, DefaultThresholds());
  EXPECT_EQ(n.kind, VerdictKind::kUnstable);
  EXPECT_EQ(n.reasons, std::vector<std::string>{"id_residual_mean_bw is not finite"});
  EXPECT_EQ(VerdictName(n.kind), "unstable");
}

}  // namespace
}  // namespace gaitspace::physics
