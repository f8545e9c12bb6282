#include "gaitspace/gait/stride_period.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/motion/procedural_walker.h"
#include "test_paths.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

// Two "legs" in anti-phase at the stride frequency plus a trunk channel at twice it: the
// autocorrelation has a trough at a step and its peak at the stride.
motion::Motion Oscillator(double period_s, double fps, double seconds) {
  using motion::Channel;
  motion::Joint root{"root", -1, {0, 0, 0}, {Channel::kXrotation, Channel::kYrotation, Channel::kZrotation}};
  motion::Motion m;
  m.skeleton = *motion::Skeleton::Create({root});
  m.clip.frame_time = 1.0 / fps;
  m.clip.num_frames = static_cast<int>(seconds * fps);
  m.clip.num_channels = 3;
  m.clip.values.resize(static_cast<size_t>(3 * m.clip.num_frames));
  for (int f = 0; f < m.clip.num_frames; ++f) {
    const double w = 2 * kPi * f * m.clip.frame_time / period_s;
    m.clip.at(f, 0) = 0.5 * std::sin(w);
    m.clip.at(f, 1) = -0.5 * std::sin(w) + 0.01 * f;  // drifts: detrending removes it
    m.clip.at(f, 2) = std::remainder(0.2 * std::sin(2 * w + 1.0) + 3.0, 2 * kPi);  // wraps at pi
  }
  return m;
}

TEST(StridePeriodTest, RejectsBadOptionsAndShortClips) {
  StridePeriodOptions o;
  o.min_period_s = 2.0;
  o.max_period_s = 1.0;
  EXPECT_FALSE(o.IsValid(nullptr));
  EXPECT_FALSE(EstimateStridePeriod(Oscillator(1.1, 30, 10), o).ok());
  Expected<StridePeriod> short_clip = EstimateStridePeriod(Oscillator(1.1, 30, 1.0));
  ASSERT_FALSE(short_clip.ok());
  EXPECT_THAT(short_clip.error(), HasSubstr("too short"));
}

TEST(StridePeriodTest, RecoversKnownPeriods) {
  for (double period : {0.8, 1.07, 1.3, 1.9}) {
    for (double fps : {30.0, 100.0, 120.0}) {
      Expected<StridePeriod> p = EstimateStridePeriod(Oscillator(period, fps, 12.0));
      ASSERT_TRUE(p.ok()) << p.error();
      EXPECT_NEAR(p->period_s, period, 0.01 * period) << "fps " << fps;
      EXPECT_GT(p->correlation, 0.9);
    }
  }
}

TEST(StridePeriodTest, RecoversTheProceduralWalkersPeriod) {
  for (const std::string& name : motion::WalkStyleNames()) {
    motion::WalkOptions o;
    o.style = *motion::WalkStyleByName(name);
    o.cycles = 6;
    o.fps = 30;
    Expected<motion::Motion> walk = motion::SynthesizeWalk(o);
    ASSERT_TRUE(walk.ok()) << walk.error();
    Expected<StridePeriod> p = EstimateStridePeriod(*walk);
    ASSERT_TRUE(p.ok()) << p.error();
    const double truth = motion::StridePeriod(o.style);
    EXPECT_NEAR(p->period_s, truth, 0.01 * truth) << name;
  }
}

TEST(StridePeriodTest, SharedClipsHaveStridesOfOneToOneAndAHalfSeconds) {
  const std::vector<std::string> clips = testing::SharedClipPaths();
  ASSERT_EQ(clips.size(), 28u);
  for (const std::string& path : clips) {
    Expected<motion::Motion> m = motion::ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    Expected<StridePeriod> p = EstimateStridePeriod(*m);
    ASSERT_TRUE(p.ok()) << path << ": " << p.error();
    // The data's README: stride period 1.0-1.2 s (elderly and exhausted walks run slower).
    EXPECT_GT(p->period_s, 0.9) << path;
    EXPECT_LT(p->period_s, 1.6) << path;
  }
}

}  // namespace
}  // namespace gaitspace::gait
