// Shared by the experiments tests: a fake point evaluator with jittered timing and a known
// boundary, and a real two-gait set fitted to the procedural walker.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "experiments/sweep.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/motion/procedural_walker.h"
#include "walks.h"

namespace gaitspace::experiments::testing {

// Plausible iff w_b < 0.6 (skate_m_per_m = w_b / 3); later points finish sooner, so completion
// order differs from point order whenever there is more than one job.
inline PointResult FakeEvaluate(const WeightPoint& p) {
  std::this_thread::sleep_for(std::chrono::microseconds(200 * (20 - p.id % 20)));
  Expected<physics::CheckResult> check = physics::CheckResult{};
  physics::CheckResult& c = *check;
  c.metrics.Set("skate_m_per_m", p.weights[1] / 3.0);
  if (p.weights[1] >= 0.6) {
    c.verdict.kind = physics::VerdictKind::kImplausible;
    c.verdict.reasons = {"skate_m_per_m " + std::to_string(p.weights[1] / 3.0) + " > max 0.2"};
  }
  return ToPointResult(p, check);
}

// The walker's normal and tired gaits (4 strides at 30 fps each), one set; the fit summaries
// of the first `with_fits` gaits are recorded in it, the others left unknown.
inline gait::GaitSet WalkerSet(int with_fits = 0) {
  gait::GaitSet set;
  for (const char* style : {"normal", "tired"}) {
    Expected<motion::WalkStyle> ws = motion::WalkStyleByName(style);
    EXPECT_TRUE(ws.ok());
    gait::GaitFitOptions o;
    o.name = style;
    o.space = set.space;
    gait::GaitFitSummary summary;
    Expected<gait::GaitModel> g = gait::FitGait(gaitspace::testing::Walk(*ws, 4, 30), o, &summary);
    EXPECT_TRUE(g.ok()) << g.error();
    if (g.ok()) {
      const bool record = static_cast<int>(set.gaits.size()) < with_fits;
      EXPECT_TRUE(set.Add(std::move(g).value(), record ? std::optional(summary) : std::nullopt).ok());
    }
  }
  return set;
}

}  // namespace gaitspace::experiments::testing
