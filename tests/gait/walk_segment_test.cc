// FindWalkSegment (walk_segment.h): invalid options first, then the walker (known period,
// speed and heading), clips that are too short, the --frames option and the real clips.
#include "gaitspace/gait/walk_segment.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/gait/stride_period.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/procedural_walker.h"
#include "non_finite.h"
#include "test_paths.h"
#include "walks.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

using testing::Walk;
using testing::Frames;
using testing::StandAround;

int BodyRoot(const motion::Motion& m) { return motion::MeasureBody({m.skeleton, m.clip}, m.X_WS()).body_root; }

Eigen::Vector3d BodyRootIn(const motion::Motion& m, int body_root, int f, const CanonicalFrame& frame) {
  Eigen::Matrix3Xd p;
  motion::ComputeWorldPositions(m.skeleton, m.clip.frame(f), frame.X_CW() * m.X_WS(), &p);
  return p.col(body_root);
}

// Properties every segment has.
void ExpectWellFormed(const WalkSegment& s, const motion::Motion& m, double period_s) {
  EXPECT_GE(s.first_frame, 0);
  EXPECT_LE(s.first_frame + s.num_frames, m.clip.num_frames);
  EXPECT_GE(s.num_cycles, 1);
  EXPECT_EQ(s.period_s, period_s);
  // Whole strides: num_frames = round(cycles * period / dt).
  EXPECT_EQ(s.num_frames, static_cast<int>(std::lround(s.num_cycles * period_s / m.clip.frame_time)));
  EXPECT_EQ(s.frame.origin.z(), 0.0);
}

TEST(WalkSegmentTest, OptionsNameTheBadField) {
  EXPECT_TRUE(WalkSegmentOptions().IsValid(nullptr));
  auto error_of = [](const WalkSegmentOptions& o) {
    std::string e;
    EXPECT_FALSE(o.IsValid(&e));
    EXPECT_FALSE(o.IsValid(nullptr));
    return e;
  };
  for (double bad : {0.0, 1.0, -0.1, 1.5, kNaN}) {
    WalkSegmentOptions o;
    o.speed_tolerance = bad;
    EXPECT_THAT(error_of(o), HasSubstr("speed_tolerance")) << bad;
  }
  for (double bad : {0.0, -5.0, 180.5, kNaN}) {
    WalkSegmentOptions o;
    o.heading_tolerance_deg = bad;
    EXPECT_THAT(error_of(o), HasSubstr("heading_tolerance_deg")) << bad;
  }
  {
    WalkSegmentOptions o;
    o.heading_tolerance_deg = 180.0;  // the upper limit is allowed
    EXPECT_TRUE(o.IsValid(nullptr));
  }
  for (int bad : {0, -3}) {
    WalkSegmentOptions o;
    o.min_cycles = bad;
    EXPECT_THAT(error_of(o), HasSubstr("min_cycles")) << bad;
  }
  for (auto bad : {std::pair{-1, 10}, std::pair{10, 10}, std::pair{20, 5}}) {
    WalkSegmentOptions o;
    o.frames = bad;
    EXPECT_THAT(error_of(o), HasSubstr("frames")) << bad.first << ":" << bad.second;
  }
}

TEST(WalkSegmentTest, RejectsInvalidInput) {
  const motion::WalkStyle style;
  const motion::Motion m = Walk(style, 4, 30);
  const int root = BodyRoot(m);
  const double period = motion::StridePeriod(style);
  WalkSegmentOptions bad;
  bad.speed_tolerance = 0;
  Expected<WalkSegment> e = FindWalkSegment(m, root, period, bad);
  ASSERT_FALSE(e.ok());
  EXPECT_THAT(e.error(), HasSubstr("speed_tolerance")) << e.error();
  for (double p : {0.0, -1.0, kNaN}) {
    Expected<WalkSegment> s = FindWalkSegment(m, root, p);
    ASSERT_FALSE(s.ok()) << p;
    EXPECT_THAT(s.error(), HasSubstr("stride period")) << s.error();
  }
  WalkSegmentOptions after;
  after.frames = std::pair{m.clip.num_frames + 5, m.clip.num_frames + 50};
  Expected<WalkSegment> s = FindWalkSegment(m, root, period, after);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error(), HasSubstr("frames")) << s.error();
  EXPECT_THAT(s.error(), HasSubstr(std::to_string(m.clip.num_frames))) << s.error();
}

TEST(WalkSegmentTest, TooShortAClipNamesTheStridesFound) {
  const motion::WalkStyle style;
  const double period = motion::StridePeriod(style);
  const motion::Motion one = Walk(style, 1, 30);
  Expected<WalkSegment> s = FindWalkSegment(one, BodyRoot(one), period);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error(), HasSubstr("stride")) << s.error();
  EXPECT_THAT(s.error(), HasSubstr("need 2")) << s.error();
  // Asking for one stride only, the same clip is enough.
  WalkSegmentOptions o;
  o.min_cycles = 1;
  Expected<WalkSegment> ok = FindWalkSegment(one, BodyRoot(one), period, o);
  ASSERT_TRUE(ok.ok()) << ok.error();
  EXPECT_EQ(ok->num_cycles, 1);
  // More strides asked than the clip has.
  const motion::Motion four = Walk(style, 4, 30);
  o.min_cycles = 5;
  Expected<WalkSegment> more = FindWalkSegment(four, BodyRoot(four), period, o);
  ASSERT_FALSE(more.ok());
  EXPECT_THAT(more.error(), HasSubstr("stride")) << more.error();
  // Shorter than one stride: nothing to average over.
  motion::Motion stub = four;
  stub.clip.num_frames = 10;
  stub.clip.values.resize(static_cast<size_t>(10 * stub.clip.num_channels));
  Expected<WalkSegment> none = FindWalkSegment(stub, BodyRoot(stub), period);
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.error(), HasSubstr("stride")) << none.error();
}

TEST(WalkSegmentTest, WalkerSegmentIsWholeStridesAtTheStyleSpeedHeadingAlongPlusX) {
  for (const auto& [name, style] : testing::WalkStyles()) {
    SCOPED_TRACE(name);
    const int cycles = 6;
    const motion::Motion m = Walk(style, cycles, 60);
    const int root = BodyRoot(m);
    const double period = motion::StridePeriod(style);
    Expected<WalkSegment> s = FindWalkSegment(m, root, period);
    ASSERT_TRUE(s.ok()) << s.error();
    ExpectWellFormed(*s, m, period);
    // The whole clip walks steadily: every whole stride in it (the clip's frame count is
    // round(cycles T fps) + 1, which may round just below `cycles` strides).
    EXPECT_GE(s->num_cycles, cycles - 1);
    EXPECT_LE(s->num_cycles, cycles);
    EXPECT_NEAR(s->speed_mps, style.speed_mps, 1e-6 * style.speed_mps);
    // The walker faces +Z in its Y-up source frame, which is -Y in the world (Z up). The
    // heading is the displacement over whole strides, interpolated between frames (60 fps: the
    // sway's curvature between two frames tilts it by a few microradians at most).
    EXPECT_NEAR(s->frame.yaw, -kPi / 2, 2e-5);
    // In the canonical frame the walk goes along +X: the body root's x - v t and y average
    // to zero over the segment, and it advances v t.
    double mean_x = 0, mean_y = 0;
    for (int i = 0; i < s->num_frames; ++i) {
      const Eigen::Vector3d p = BodyRootIn(m, root, s->first_frame + i, s->frame);
      mean_x += (p.x() - s->speed_mps * i * m.clip.frame_time) / s->num_frames;
      mean_y += p.y() / s->num_frames;
    }
    EXPECT_LT(std::abs(mean_x), 1e-9);
    EXPECT_LT(std::abs(mean_y), 1e-9);
    const Eigen::Vector3d start = BodyRootIn(m, root, s->first_frame, s->frame);
    const Eigen::Vector3d end = BodyRootIn(m, root, s->first_frame + s->num_frames - 1, s->frame);
    EXPECT_LT(start.head<2>().norm(), 2 * style.hip_sway_m);  // within the sway of the origin
    EXPECT_GT(start.z(), 0.5);
    const double distance = style.speed_mps * (s->num_frames - 1) * m.clip.frame_time;
    EXPECT_NEAR(end.x() - start.x(), distance, 1e-4 * distance);
    EXPECT_LT(std::abs(end.y()), 2 * style.hip_sway_m);
    EXPECT_EQ(s->frame.origin.z(), 0.0);
  }
}

TEST(WalkSegmentTest, StandingStillBeforeAndAfterIsLeftOut) {
  const motion::WalkStyle style;
  const double period = motion::StridePeriod(style), fps = 30;
  const int before = 60, after = 45;  // frames standing still
  const motion::Motion walk = Walk(style, 5, fps), m = StandAround(walk, before, after);
  Expected<WalkSegment> s = FindWalkSegment(m, BodyRoot(m), period);
  ASSERT_TRUE(s.ok()) << s.error();
  ExpectWellFormed(*s, m, period);
  // A stride-long window that is 80% walking is within the 20% speed tolerance, so the
  // segment may reach a fifth of a stride into the standing frames; no more.
  const double slack = 0.25 * period * fps;
  EXPECT_GE(s->first_frame, before - slack);
  EXPECT_LE(s->first_frame + s->num_frames, before + walk.clip.num_frames + slack);
  EXPECT_GE(s->num_cycles, 4);
  EXPECT_NEAR(s->speed_mps, style.speed_mps, 0.05 * style.speed_mps);
}

TEST(WalkSegmentTest, FramesOptionBoundsTheSegment) {
  const motion::WalkStyle style;
  const double period = motion::StridePeriod(style);
  const motion::Motion m = Walk(style, 6, 60);
  const int root = BodyRoot(m);
  const double frames_per_cycle = period * 60;
  for (auto [a, b] : {std::pair{30, 300}, std::pair{0, 140}, std::pair{101, 390}}) {
    SCOPED_TRACE(std::to_string(a) + ":" + std::to_string(b));
    WalkSegmentOptions o;
    o.frames = std::pair{a, b};
    Expected<WalkSegment> s = FindWalkSegment(m, root, period, o);
    ASSERT_TRUE(s.ok()) << s.error();
    ExpectWellFormed(*s, m, period);
    EXPECT_GE(s->first_frame, a);
    EXPECT_LE(s->first_frame + s->num_frames, b);
    // Whole strides in the frames, half a frame of rounding allowed (walk_segment.cc).
    EXPECT_EQ(s->num_cycles, static_cast<int>(std::floor((b - a - 0.5) / frames_per_cycle + 1e-9)));
    // Centred in the frames given.
    EXPECT_LE(std::abs((s->first_frame - a) - (b - s->first_frame - s->num_frames)), 1);
    EXPECT_NEAR(s->speed_mps, style.speed_mps, 1e-5 * style.speed_mps);
  }
  // An end beyond the clip is clipped to it.
  WalkSegmentOptions o;
  o.frames = std::pair{200, 100000};
  Expected<WalkSegment> s = FindWalkSegment(m, root, period, o);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_GE(s->first_frame, 200);
  EXPECT_LE(s->first_frame + s->num_frames, m.clip.num_frames);
  // Frames holding fewer than two strides.
  o.frames = std::pair{0, 100};
  Expected<WalkSegment> few = FindWalkSegment(m, root, period, o);
  ASSERT_FALSE(few.ok());
  EXPECT_THAT(few.error(), HasSubstr("stride")) << few.error();
  EXPECT_THAT(few.error(), HasSubstr("0-99")) << few.error();
}

// The canonical frame of a walk cut at another phase: yaw (rad) and the body root's mean
// lateral position in that frame over the segment (m), for clips started 0..31 frames later.
struct FrameAtShift {
  double yaw = 0, mean_lateral = 0;
};
std::vector<FrameAtShift> FramesAtShifts() {
  const motion::WalkStyle style;
  const double period = motion::StridePeriod(style);
  const int per_stride = 32;
  const motion::Motion walk = Walk(style, 9, per_stride / period);
  const int root = BodyRoot(walk);
  std::vector<FrameAtShift> out;
  for (int shift = 0; shift < per_stride; shift += 3) {
    const motion::Motion m = Frames(walk, shift, 7 * per_stride + 2);
    Expected<WalkSegment> s = FindWalkSegment(m, root, period);
    EXPECT_TRUE(s.ok()) << s.error();
    if (!s.ok()) return out;
    EXPECT_EQ(s->num_frames, 7 * per_stride);
    double lateral = 0;
    for (int f = s->first_frame; f < s->first_frame + s->num_frames; ++f)
      lateral += BodyRootIn(m, root, f, s->frame).y();
    out.push_back({s->frame.yaw, lateral / s->num_frames});
  }
  return out;
}

// A gait's posture must not depend on where in the stride its clip starts (DESIGN §3: a gait
// blended with a time-shifted copy of itself is the gait): heading and origin come from whole
// strides. (Until commit affa326 (walk_segment.cc) the origin was the body root at the
// first frame, which put minus the start phase's sway, up to 2.5 cm, into the lateral
// coordinate, and the heading ran from the first to the last frame, one frame short of whole
// strides, tilting it by up to 8e-4 rad.) 32 frames per stride: no interpolation between frames.
TEST(WalkSegmentTest, CanonicalFrameDoesNotDependOnWhereTheClipStarts) {
  const std::vector<FrameAtShift> frames = FramesAtShifts();
  ASSERT_EQ(frames.size(), 11u);
  for (const FrameAtShift& f : frames) {
    EXPECT_NEAR(f.yaw, -kPi / 2, 1e-9);  // the walker's exact heading
    EXPECT_LT(std::abs(f.mean_lateral), 1e-9);
  }
}

// A clip of N strides has round(N T fps) + 1 frames, so its last whole stride may end up to
// half a frame after its last frame (proud at 60 fps: 6 strides are 372.41 frames, the clip has
// 373). FindWalkSegment counts N strides; heading and speed must still span whole strides (they
// are measured over N - 1 then). Before that fix the end was clamped to the last frame, 0.41
// frame short of whole strides, and the sway tilted the heading by 1e-4 rad.
TEST(WalkSegmentTest, HeadingIsExactWhenTheClipEndsJustShortOfTheLastStride) {
  const motion::WalkStyle style = *motion::WalkStyleByName("proud");
  const motion::Motion m = Walk(style, 6, 60);
  const double period = motion::StridePeriod(style);
  ASSERT_LT(m.clip.num_frames - 1, 6 * period * 60);  // the 6th stride ends after the clip
  Expected<WalkSegment> s = FindWalkSegment(m, BodyRoot(m), period);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_NEAR(s->frame.yaw, -kPi / 2, 1e-6);
  EXPECT_NEAR(s->speed_mps, style.speed_mps, 1e-9);
}

TEST(WalkSegmentTest, SharedClipsHoldAtLeastFourStridesAtWalkingSpeed) {
  const std::vector<std::string> clips = testing::SharedClipPaths();
  ASSERT_EQ(clips.size(), 28u);
  for (const std::string& path : clips) {
    SCOPED_TRACE(path);
    Expected<motion::Motion> m = motion::ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    const int root = BodyRoot(*m);
    Expected<StridePeriod> period = EstimateStridePeriod(*m);
    ASSERT_TRUE(period.ok()) << period.error();
    Expected<WalkSegment> s = FindWalkSegment(*m, root, period->period_s);
    ASSERT_TRUE(s.ok()) << s.error();
    ExpectWellFormed(*s, *m, period->period_s);
    EXPECT_GE(s->num_cycles, 4);
    EXPECT_GT(s->speed_mps, 0.5);
    EXPECT_LT(s->speed_mps, 1.6);
    double max_lateral = 0;
    for (int f = s->first_frame; f < s->first_frame + s->num_frames; ++f) {
      max_lateral = std::max(max_lateral, std::abs(BodyRootIn(*m, root, f, s->frame).y()));
    }
    const Eigen::Vector3d end = BodyRootIn(*m, root, s->first_frame + s->num_frames - 1, s->frame);
    EXPECT_GT(end.x(), 0.5 * s->speed_mps * (s->num_frames - 1) * m->clip.frame_time);
    // Straight: the body root stays within 5 % of the distance walked of the canonical X axis
    // (measured: 4.7-25 cm over 8-10 m; the heading may drift by heading_tolerance_deg).
    EXPECT_LT(max_lateral, 0.05 * end.x());
  }
}

}  // namespace
}  // namespace gaitspace::gait
