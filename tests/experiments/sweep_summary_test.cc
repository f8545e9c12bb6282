// sweep_summary.h: the JSON a user's script reads: counts, plausible fraction, and per ray the
// limit (null when none) with its bracket, weights and samples.
#include "experiments/sweep_summary.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

namespace gaitspace::experiments {
namespace {

TEST(SweepSummaryTest, CountsAndLimitsAreInTheJson) {
  SweepSummary s;
  s.mode = "limits";
  s.gaits = {"normal", "tired"};
  s.counts.points = 4;
  s.counts.plausible = 3;
  s.counts.implausible = 1;
  s.rays = LimitRays(s.gaits, 0);
  s.limits.rays.resize(2);
  s.limits.rays[0].kind = LimitKind::kFound;
  s.limits.rays[0].last_plausible_t = 1.25;
  s.limits.rays[0].first_implausible_t = 1.28125;
  s.limits.rays[0].t = {0, 0.5, 1.0};
  s.limits.rays[0].plausible = {true, true, false};
  s.limits.rays[1].kind = LimitKind::kPlausibleThroughout;
  const nlohmann::json j = nlohmann::json::parse(SummaryToJson(s));
  EXPECT_EQ(j["points"], 4);
  EXPECT_DOUBLE_EQ(j["plausible_fraction"].get<double>(), 0.75);
  ASSERT_EQ(j["limits"].size(), 2u);
  EXPECT_EQ(j["limits"][0]["ray"], "+tired");
  EXPECT_EQ(j["limits"][0]["status"], "found");
  EXPECT_EQ(j["limits"][0]["limit"], 1.25);
  EXPECT_EQ(j["limits"][0]["bracket"][1], 1.28125);
  EXPECT_EQ(j["limits"][0]["limit_weights"]["normal"], -0.25);
  EXPECT_EQ(j["limits"][0]["samples"][2]["plausible"], false);
  EXPECT_EQ(j["limits"][1]["status"], "not found within range");
  EXPECT_TRUE(j["limits"][1]["limit"].is_null());
  s.mode = "line";
  EXPECT_FALSE(nlohmann::json::parse(SummaryToJson(s)).contains("limits"));
}

}  // namespace
}  // namespace gaitspace::experiments
