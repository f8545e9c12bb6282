// SampleGait (gait_sampling.h): invalid options and gaits first, then the frame count, the
// postures of the frames and the loop (frame N repeats frame 0 one stride further on).
#include "gaitspace/gait/gait_sampling.h"

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/procedural_walker.h"
#include "non_finite.h"
#include "walks.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

// The walker fitted once (H = 3 harmonics, 6 components) and shared by the tests below.
const GaitModel& WalkerGait() {
  static const GaitModel* model = [] {
    GaitFitOptions fo;
    fo.name = "walker";
    fo.num_components = 6;
    fo.harmonics = 3;
    Expected<GaitModel> m = FitGait(testing::Walk(motion::WalkStyle{}, 4, 30), fo);
    EXPECT_TRUE(m.ok()) << m.error();
    return new GaitModel(std::move(m).value());
  }();
  return *model;
}

TEST(GaitSamplingTest, OptionsNameTheBadField) {
  EXPECT_TRUE(GaitSamplingOptions().IsValid(nullptr));
  auto error_of = [](const GaitSamplingOptions& o) {
    std::string e;
    EXPECT_FALSE(o.IsValid(&e));
    EXPECT_FALSE(o.IsValid(nullptr));
    return e;
  };
  for (double bad : {0.0, -30.0, 1000.5, kNaN, kInf}) {
    GaitSamplingOptions o;
    o.fps = bad;
    EXPECT_THAT(error_of(o), HasSubstr("fps")) << bad;
  }
  for (int bad : {0, -1, 10001}) {
    GaitSamplingOptions o;
    o.cycles = bad;
    EXPECT_THAT(error_of(o), HasSubstr("cycles")) << bad;
  }
  for (double bad : {kNaN, kInf, -kInf}) {
    GaitSamplingOptions o;
    o.start_phase = bad;
    EXPECT_THAT(error_of(o), HasSubstr("start_phase")) << bad;
  }
  GaitSamplingOptions limits;
  limits.fps = 1000;
  limits.cycles = 10000;
  limits.start_phase = -3.5;
  EXPECT_TRUE(limits.IsValid(nullptr));
}

TEST(GaitSamplingTest, RejectsInvalidOptionsAndGaits) {
  const GaitModel& gait = WalkerGait();
  const PostureSeries series = gait.Series();
  {
    GaitSamplingOptions o;
    o.fps = 0;
    Expected<motion::Motion> m = SampleGait(series, *gait.space, o);
    ASSERT_FALSE(m.ok());
    EXPECT_THAT(m.error(), HasSubstr("fps")) << m.error();
  }
  for (double f : {0.0, -1.0, kNaN}) {
    PostureSeries s = series;
    s.frequency_hz = f;
    Expected<motion::Motion> m = SampleGait(s, *gait.space, {});
    ASSERT_FALSE(m.ok()) << f;
    EXPECT_THAT(m.error(), HasSubstr("frequency")) << m.error();
  }
  for (double v : {kNaN, kInf}) {
    PostureSeries s = series;
    s.speed_mps = v;
    Expected<motion::Motion> m = SampleGait(s, *gait.space, {});
    ASSERT_FALSE(m.ok()) << v;
    EXPECT_THAT(m.error(), HasSubstr("speed")) << m.error();
  }
  {
    PostureSeries s = series;
    s.constant[7] = kNaN;
    Expected<motion::Motion> m = SampleGait(s, *gait.space, {});
    ASSERT_FALSE(m.ok());
    EXPECT_THAT(m.error(), HasSubstr("not finite")) << m.error();
    EXPECT_THAT(m.error(), HasSubstr("frame 0")) << m.error();
  }
  {
    // 10000 strides of over a second at 1000 fps: more than 10^7 frames.
    PostureSeries s = series;
    s.frequency_hz = 0.9;
    GaitSamplingOptions o;
    o.fps = 1000;
    o.cycles = 10000;
    Expected<motion::Motion> m = SampleGait(s, *gait.space, o);
    ASSERT_FALSE(m.ok());
    EXPECT_THAT(m.error(), HasSubstr("10^7")) << m.error();
  }
}

TEST(GaitSamplingTest, FrameCountIsCyclesTimesPeriodTimesFpsRounded) {
  const GaitModel& gait = WalkerGait();
  const PostureSeries series = gait.Series();
  for (double fps : {24.0, 30.0, 59.94, 100.0}) {
    for (int cycles : {1, 3, 7}) {
      GaitSamplingOptions o;
      o.fps = fps;
      o.cycles = cycles;
      Expected<motion::Motion> m = SampleGait(series, *gait.space, o);
      ASSERT_TRUE(m.ok()) << m.error();
      EXPECT_EQ(m->clip.num_frames, static_cast<int>(std::lround(cycles * series.period_s() * fps)))
          << fps << " fps, " << cycles << " cycles";
      EXPECT_DOUBLE_EQ(m->clip.frame_time, 1.0 / fps);
      EXPECT_EQ(m->clip.num_channels, gait.space->skeleton().num_channels());
      EXPECT_EQ(m->clip.values.size(),
                static_cast<size_t>(m->clip.num_frames) * static_cast<size_t>(m->clip.num_channels));
      EXPECT_TRUE(m->skeleton.SameAs(gait.space->skeleton(), 0.0));
      EXPECT_EQ(m->source.up, gait.space->source().up);
      EXPECT_EQ(m->source.unit, gait.space->source().unit);
    }
  }
}

TEST(GaitSamplingTest, FramesHoldTheSeriesPostureAtTheirPhase) {
  const GaitModel& gait = WalkerGait();
  const PostureSeries series = gait.Series();
  for (double start : {0.0, 0.3, -1.75}) {
    GaitSamplingOptions o;
    o.fps = 50;
    o.cycles = 2;
    o.start_phase = start;
    Expected<motion::Motion> m = SampleGait(series, *gait.space, o);
    ASSERT_TRUE(m.ok()) << m.error();
    Eigen::VectorXd p(gait.space->dimension());
    double worst = 0;
    for (int k = 0; k < m->clip.num_frames; ++k) {
      const double t = k / o.fps;
      // The output's world is the canonical frame; x carries v t.
      gait.space->FromFrame(*m, k, CanonicalFrame{}, series.speed_mps * t, p);
      worst = std::max(worst, (p - series.Evaluate(start + t * series.frequency_hz)).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-9) << "start phase " << start;
    // Rotation channels are continuous: no jump near 2 pi between frames.
    for (int k = 1; k < m->clip.num_frames; ++k) {
      for (int c = 0; c < m->clip.num_channels; ++c) {
        ASSERT_LT(std::abs(m->clip.at(k, c) - m->clip.at(k - 1, c)), 1.0) << "frame " << k << " channel " << c;
      }
    }
  }
}

TEST(GaitSamplingTest, LoopsOneStrideLengthAlongPlusX) {
  const GaitModel& gait = WalkerGait();
  PostureSeries series = gait.Series();
  // Exactly 40 frames per stride, so frame 40 + k is a stride after frame k.
  const int per_stride = 40;
  GaitSamplingOptions o;
  o.fps = per_stride * series.frequency_hz;
  o.cycles = 3;
  o.start_phase = 0.15;
  Expected<motion::Motion> m = SampleGait(series, *gait.space, o);
  ASSERT_TRUE(m.ok()) << m.error();
  ASSERT_EQ(m->clip.num_frames, 3 * per_stride);
  const Eigen::Vector3d stride(series.stride_length_m(), 0.0, 0.0);
  EXPECT_NEAR(stride.x(), gait.speed_mps / gait.frequency_hz, 1e-12);
  Eigen::Matrix3Xd a, b;
  double worst = 0;
  for (int k = 0; k + per_stride < m->clip.num_frames; ++k) {
    motion::ComputeWorldPositions(m->skeleton, m->clip.frame(k), m->X_WS(), &a);
    motion::ComputeWorldPositions(m->skeleton, m->clip.frame(k + per_stride), m->X_WS(), &b);
    for (int j = 0; j < a.cols(); ++j) worst = std::max(worst, (b.col(j) - a.col(j) - stride).norm());
  }
  EXPECT_LT(worst, 1e-6);
  // The walk heads along +X of the output's world at the gait's speed.
  motion::ComputeWorldPositions(m->skeleton, m->clip.frame(0), m->X_WS(), &a);
  motion::ComputeWorldPositions(m->skeleton, m->clip.frame(2 * per_stride), m->X_WS(), &b);
  const int root = gait.space->body_root();
  EXPECT_NEAR((b.col(root) - a.col(root)).x(), 2 * stride.x(), 1e-6);
  EXPECT_NEAR((b.col(root) - a.col(root)).y(), 0.0, 1e-6);
}

TEST(GaitSamplingTest, ChangingTheStartPhaseShiftsTheFrames) {
  const GaitModel& gait = WalkerGait();
  const PostureSeries series = gait.Series();
  const int per_stride = 40;
  GaitSamplingOptions a;
  a.fps = per_stride * series.frequency_hz;
  a.cycles = 1;
  GaitSamplingOptions b = a;
  b.start_phase = 10.0 / per_stride;  // 10 frames later
  Expected<motion::Motion> ma = SampleGait(series, *gait.space, a);
  Expected<motion::Motion> mb = SampleGait(series, *gait.space, b);
  ASSERT_TRUE(ma.ok() && mb.ok());
  // Same poses, frame k of b = frame k + 10 of a, apart from the forward position (b starts
  // at x = 0 with its own phase).
  Eigen::Matrix3Xd pa, pb;
  const double dx = 10.0 / a.fps * series.speed_mps;
  for (int k = 0; k + 10 < ma->clip.num_frames; ++k) {
    motion::ComputeWorldPositions(ma->skeleton, ma->clip.frame(k + 10), ma->X_WS(), &pa);
    motion::ComputeWorldPositions(mb->skeleton, mb->clip.frame(k), mb->X_WS(), &pb);
    for (int j = 0; j < pa.cols(); ++j) {
      ASSERT_LT((pa.col(j) - pb.col(j) - Eigen::Vector3d(dx, 0, 0)).norm(), 1e-6) << "frame " << k << " node " << j;
    }
  }
}

}  // namespace
}  // namespace gaitspace::gait
