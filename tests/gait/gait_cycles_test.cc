// FindGaitCycles and DetectGaitEvents (gait_cycles.h, gait_events.h): invalid options first,
// then the walker (known strikes, period and speed) at several frame rates, standing around it,
// turns and a turn-around, one authored loop, an in-place clip, and every shared real clip.
#include "gaitspace/gait/gait_cycles.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "edits.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/stride_period.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/procedural_walker.h"
#include "non_finite.h"
#include "rerig.h"
#include "test_paths.h"
#include "walks.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

using testing::Frames;
using testing::StandAround;
using testing::Walk;

// The body root's horizontal position channels held at their first value: root motion removed,
// as game engines expect (the walker is Y up, so X and Z).
motion::Motion InPlace(const motion::Motion& walk) {
  motion::Motion m = walk;
  const int root = motion::MeasureBody({m.skeleton, m.clip}, m.X_WS()).body_root;
  const motion::Joint& j = m.skeleton.joint(root);
  const Eigen::Vector3d up_S = m.X_WS().linear().transpose() * Eigen::Vector3d::UnitZ();
  for (size_t k = 0; k < j.channels.size(); ++k) {
    if (motion::IsRotation(j.channels[k])) continue;
    const int axis = motion::ChannelAxis(j.channels[k]);
    if (std::abs(up_S[axis]) > 0.5) continue;  // keep the height
    const int col = j.first_channel + static_cast<int>(k);
    for (int f = 0; f < m.clip.num_frames; ++f) {
      m.clip.values[static_cast<size_t>(f * m.clip.num_channels + col)] = walk.clip.at(0, col);
    }
  }
  return m;
}

double PostureRmsDeg(const GaitModel& a, const GaitModel& b);

// `m` fitted with `o` (into o.space), its period and speed within the relative tolerances of
// `want`'s; nullopt (and a test failure) if the fit fails.
std::optional<GaitModel> FitLike(const motion::Motion& m, const GaitFitOptions& o, const GaitFitSummary& want,
                                 double period_tol, double speed_tol, GaitFitSummary* s) {
  Expected<GaitModel> g = FitGait(m, o, s);
  EXPECT_TRUE(g.ok()) << g.error();
  if (!g) return std::nullopt;
  EXPECT_NEAR(s->period_s, want.period_s, period_tol * want.period_s);
  EXPECT_NEAR(s->speed_mps, want.speed_mps, speed_tol * want.speed_mps);
  return std::move(g).value();
}

// Every heel strike DetectGaitEvents finds in a walker clip is within `tolerance` of a stride
// of a planned one (right at t = kT, left half a stride later), and each foot has five or more.
void ExpectStrikesNearThePlan(const motion::Motion& m, double T, double tolerance) {
  const double fps = 1.0 / m.clip.frame_time;
  Expected<GaitEvents> e = DetectGaitEvents(m);
  ASSERT_TRUE(e.ok()) << e.error();
  for (int side = 0; side < 2; ++side) {
    const std::vector<double>& s = e->feet[static_cast<size_t>(side)].strikes;
    EXPECT_GE(s.size(), 5u);
    const double offset = side == 0 ? 0.5 : 0.0;  // left half a stride after the right
    for (double f : s) {
      const double phase = f / fps / T - offset;
      EXPECT_LT(std::abs(phase - std::round(phase)), tolerance) << "side " << side << " at " << f / fps << " s";
    }
  }
}

TEST(GaitCyclesTest, OptionsNameTheBadField) {
  EXPECT_TRUE(GaitCycleOptions().IsValid(nullptr));
  auto error_of = [](const GaitCycleOptions& o) {
    std::string e;
    EXPECT_FALSE(o.IsValid(&e));
    return e;
  };
  GaitCycleOptions o;
  o.segment_index = -1;
  EXPECT_THAT(error_of(o), HasSubstr("--segment"));
  o = {};
  o.speed_mps = 0.0;
  EXPECT_THAT(error_of(o), HasSubstr("--speed"));
  o = {};
  o.stride_tolerance = kNaN;
  EXPECT_THAT(error_of(o), HasSubstr("stride_tolerance"));
  o = {};
  o.stride_speed_tolerance = 1.0;
  EXPECT_THAT(error_of(o), HasSubstr("stride_speed_tolerance"));
  o = {};
  o.max_turn_rate_change_deg_s = 0;
  EXPECT_THAT(error_of(o), HasSubstr("max_turn_rate_change_deg_s"));
  o = {};
  o.segment_index = 1;
  o.segment.frames = std::pair{0, 100};
  EXPECT_THAT(error_of(o), HasSubstr("exclude each other"));
  o = {};
  o.max_step_s = 0.1;
  EXPECT_THAT(error_of(o), HasSubstr("step duration"));
  o = {};
  o.events.min_step_fraction = 0;
  EXPECT_THAT(error_of(o), HasSubstr("min_step_fraction"));
  o = {};
  o.segment.speed_tolerance = 2;
  EXPECT_THAT(error_of(o), HasSubstr("speed_tolerance"));
}

TEST(GaitCyclesTest, ClipsWithoutAGaitSayWhatTheyHold) {
  const motion::Motion walk = Walk({}, 4, 30);
  // Standing only: the first frame held for 3 s.
  const motion::Motion still = StandAround(Frames(walk, 0, 1), 90, 0);
  Expected<GaitCycles> c = FindGaitCycles(still);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.error(), HasSubstr("no walking")) << c.error();
  EXPECT_THAT(c.error(), HasSubstr("standing")) << c.error();
  Expected<GaitCycles> tiny = FindGaitCycles(Frames(walk, 0, 2));
  ASSERT_FALSE(tiny.ok());
  EXPECT_THAT(tiny.error(), HasSubstr("2 frames")) << tiny.error();
  GaitCycleOptions o;
  o.segment_index = 3;
  Expected<GaitCycles> none = FindGaitCycles(Frames(walk, 7, walk.clip.num_frames - 20), o);
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.error(), HasSubstr("1 segment")) << none.error();
  o = {};
  o.speed_mps = 1.0;
  Expected<GaitCycles> travels = FindGaitCycles(walk, o);
  ASSERT_FALSE(travels.ok());
  EXPECT_THAT(travels.error(), HasSubstr("in place")) << travels.error();
}

// To be judged, a clip without a gait is one segment of all its frames, and says why; a walk is
// what FindGaitCycles finds, and an explicit --segment is not replaced.
TEST(GaitCyclesTest, AClipWithoutAGaitIsJudgedWhole) {
  const motion::Motion walk = Walk({}, 4, 30);
  const motion::Motion still = StandAround(Frames(walk, 0, 1), 90, 0);
  Expected<GaitCycles> whole = FindGaitCyclesOrWholeClip(still);
  ASSERT_TRUE(whole.ok()) << whole.error();
  EXPECT_EQ(whole->segment.first_frame, 0);
  EXPECT_GE(whole->segment.num_frames, still.clip.num_frames - 1);
  EXPECT_EQ(whole->segment.num_cycles, 1);
  EXPECT_NEAR(whole->segment.speed_mps, 0.0, 1e-9);
  EXPECT_TRUE(whole->rule.starts_with("no gait")) << whole->rule;
  EXPECT_THAT(whole->rule, HasSubstr("standing")) << whole->rule;
  Expected<GaitCycles> gait = FindGaitCycles(walk), same = FindGaitCyclesOrWholeClip(walk);
  ASSERT_TRUE(gait.ok() && same.ok());
  EXPECT_EQ(same->segment.first_frame, gait->segment.first_frame);
  EXPECT_EQ(same->segment.num_frames, gait->segment.num_frames);
  EXPECT_EQ(same->rule, gait->rule);
  GaitCycleOptions o;
  o.segment_index = 2;
  EXPECT_FALSE(FindGaitCyclesOrWholeClip(still, o).ok());
}

// Heel strikes by the coordinate method sit near the walker's planned ones (right at k T, left
// at (k + 1/2) T) and alternate; their spacing is the period at every frame rate.
TEST(GaitCyclesTest, WalkerStrikesAndPeriodAtEveryFrameRate) {
  const motion::WalkStyle style;
  const double T = motion::StridePeriod(style);
  for (double fps : {24.0, 30.0, 60.0, 120.0, 240.0}) {
    SCOPED_TRACE(fps);
    const motion::Motion m = Walk(style, 6, fps);
    ExpectStrikesNearThePlan(m, T, 0.08);
    Expected<GaitCycles> c = FindGaitCycles(m);
    ASSERT_TRUE(c.ok()) << c.error();
    EXPECT_NEAR(c->segment.period_s, T, 0.01 * T);
    EXPECT_GE(c->segment.num_cycles, 5);
    EXPECT_NEAR(c->segment.speed_mps, style.speed_mps, 1e-3 * style.speed_mps);
    EXPECT_FALSE(c->segment.in_place);
    // Every channel of the walker but the root's travel is periodic: a clip of whole strides is
    // a seamless loop (of all its strides).
    EXPECT_TRUE(c->segment.loop);
    EXPECT_TRUE(c->segments.empty());  // a loop is one segment, all of it
    EXPECT_EQ(c->num_strikes[0], 6);
    EXPECT_EQ(c->num_strikes[1], 6);
    // Cut mid-stride it is no loop: one segment of the strides inside.
    Expected<GaitCycles> cut = FindGaitCycles(Frames(m, 7, m.clip.num_frames - 20));
    ASSERT_TRUE(cut.ok()) << cut.error();
    EXPECT_FALSE(cut->segment.loop);
    ASSERT_EQ(cut->segments.size(), 1u);
    EXPECT_NEAR(cut->segment.period_s, T, 0.01 * T);
    EXPECT_GT(cut->segments[0].duty_factor, 0.5);  // walking has double support
  }
}

// Runs are gaits too: the walker's jog and run (flight in every step) at 30-120 fps give their
// strikes, period and speed like a walk, and in place their feet give their speed. The reach
// peaks before touchdown in a run (the swinging leg is drawn back as it lands), so the strikes
// are read ~8 % of a stride early (0.06 s): within 10 %. In place, no foot shows the travel in
// flight, which is interpolated, while the pelvis surges against the centre of mass (+-15 %):
// within 7 % (measured -0.8 to -5.1 %). Contact by height (a few centimetres) reads the duty
// factor ~0.11 high (printed, not asserted).
TEST(GaitCyclesTest, WalkerRunsAreGaitsAtEveryFrameRate) {
  for (const std::string& name : motion::RunStyleNames()) {
    const motion::WalkStyle style = *motion::WalkStyleByName(name);
    const double T = motion::StridePeriod(style);
    for (double fps : {30.0, 60.0, 120.0}) {
      SCOPED_TRACE(name + " at " + std::to_string(fps));
      const motion::Motion m = Walk(style, 6, fps);
      ExpectStrikesNearThePlan(m, T, 0.1);
      Expected<GaitCycles> cut = FindGaitCycles(Frames(m, 5, m.clip.num_frames - 9));
      ASSERT_TRUE(cut.ok()) << cut.error();
      ASSERT_EQ(cut->segments.size(), 1u);
      EXPECT_NEAR(cut->segment.period_s, T, 0.01 * T);
      EXPECT_GE(cut->segment.num_cycles, 4);
      EXPECT_NEAR(cut->segment.speed_mps, style.speed_mps, 0.01 * style.speed_mps);
      Expected<GaitCycles> still = FindGaitCycles(InPlace(m));
      ASSERT_TRUE(still.ok()) << still.error();
      EXPECT_TRUE(still->segment.in_place);
      EXPECT_NEAR(still->segment.speed_mps, style.speed_mps, 0.07 * style.speed_mps);
      // Both flights are seen, the jog's too, whose feet stay within the contact height through
      // it: in flight neither foot is planted (both move).
      EXPECT_TRUE(cut->IsRun()) << "flight " << cut->flight_fraction;
      EXPECT_TRUE(still->IsRun()) << "flight " << still->flight_fraction;
      std::printf("[ measured ] %s at %.0f fps: period %+.2f%%, duty %.3f (true %.2f), flight %.3f; in place speed %+.1f%%\n",
                  name.c_str(), fps, 100 * (cut->segment.period_s / T - 1), cut->segments[0].duty_factor,
                  style.duty_factor, cut->flight_fraction, 100 * (still->segment.speed_mps / style.speed_mps - 1));
    }
  }
}

TEST(GaitCyclesTest, StandingBeforeAndAfterIsLeftOutAndNamed) {
  const motion::WalkStyle style;
  const double T = motion::StridePeriod(style);
  const double fps = 60;
  const motion::Motion walk = Walk(style, 5, fps);
  const int before = 120, after = 150;
  const motion::Motion m = StandAround(walk, before, after);
  Expected<GaitCycles> c = FindGaitCycles(m);
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_NEAR(c->segment.period_s, T, 0.01 * T);
  EXPECT_GE(c->segment.num_cycles, 4);
  // Widened by a step into the standing, then trimmed to whole strides about the centre: at most
  // half a stride of standing.
  EXPECT_GE(c->segment.first_frame, before - 0.5 * T * fps);
  EXPECT_LE(c->segment.first_frame + c->segment.num_frames, before + walk.clip.num_frames + 0.5 * T * fps);
  ASSERT_EQ(c->left_out.size(), 2u);
  for (const LeftOutPart& p : c->left_out) EXPECT_THAT(p.why, HasSubstr("standing")) << p.why;
}

// A straight walk cut at a strike not at the clip's start is still one segment; a walk turning
// slowly (5 deg/s: under the 20 deg heading tolerance over four strides) keeps its strides.
TEST(GaitCyclesTest, SlowTurnsKeepTheGait) {
  const motion::WalkStyle style;
  const double T = motion::StridePeriod(style);
  const motion::Motion walk = Frames(Walk(style, 8, 60), 10, 450);
  for (double deg_s : {0.0, 5.0}) {
    SCOPED_TRACE(deg_s);
    const motion::Motion m = testing::AddTurn(walk, 0.0, deg_s * std::numbers::pi / 180.0);
    Expected<GaitCycles> c = FindGaitCycles(m);
    ASSERT_TRUE(c.ok()) << c.error();
    EXPECT_FALSE(c->segment.loop);
    EXPECT_FALSE(c->straightened);
    EXPECT_NEAR(c->segment.period_s, T, 0.01 * T);
    EXPECT_GE(c->segment.num_cycles, 3);
  }
}

// A walk bent into a circle (15-90 deg/s: up to 100 deg a stride) is still one gait: found as
// one segment, straightened along its path, and fitted like the straight walk it was bent from.
TEST(GaitCyclesTest, CurvedWalksAreStraightenedIntoTheirGait) {
  const motion::WalkStyle style;
  const double T = motion::StridePeriod(style);
  const motion::Motion walk = Frames(Walk(style, 8, 60), 10, 480);
  GaitFitOptions o;
  o.num_components = 8;
  o.harmonics = 3;
  GaitFitSummary straight_s;
  Expected<GaitModel> straight = FitGait(walk, o, &straight_s);
  ASSERT_TRUE(straight.ok()) << straight.error();
  o.space = straight->space;
  for (double deg_s : {15.0, 45.0, 90.0}) {
    SCOPED_TRACE(deg_s);
    const motion::Motion m = testing::Curved(walk, -std::numbers::pi / 2, deg_s * std::numbers::pi / 180.0);
    Expected<GaitCycles> c = FindGaitCycles(m);
    ASSERT_TRUE(c.ok()) << c.error();
    EXPECT_TRUE(c->straightened) << c->rule;
    EXPECT_NEAR(c->turn_rate_deg_s, deg_s, 0.1 * deg_s);
    EXPECT_NEAR(c->segment.period_s, T, 0.01 * T);
    EXPECT_GE(c->segment.num_cycles, 6);
    // The root's steps projected on the averaged path: 0.4 / 1.1 / 2.4 % short at 15 / 45 / 90 deg/s.
    EXPECT_NEAR(c->segment.speed_mps, style.speed_mps, 0.03 * style.speed_mps);
    GaitFitSummary s;
    const std::optional<GaitModel> curved = FitLike(m, o, straight_s, 0.01, 0.03, &s);
    ASSERT_TRUE(curved);
    const double rms = PostureRmsDeg(*straight, *curved);
    std::printf("[ measured ] walk bent at %.0f deg/s: period %+.2f%%, speed %+.2f%%, posture rms %.2f deg\n", deg_s,
                100 * (s.period_s / straight_s.period_s - 1), 100 * (s.speed_mps / straight_s.speed_mps - 1), rms);
    EXPECT_LT(rms, 1.0);
  }
}

// A turn-around (180 deg in 1.6 s) between two straight walks ends the segment: the parts are
// found either side, the turn is left out and named, and the segment chosen lies on one side.
TEST(GaitCyclesTest, ATurnAroundSplitsTheWalk) {
  const motion::WalkStyle style;
  const double T = motion::StridePeriod(style);
  const double fps = 60;
  const motion::Motion walk = Frames(Walk(style, 10, fps), 10, 640);
  const double t0 = 4.0, t1 = 5.6;
  const motion::Motion m = testing::Bent(walk, -std::numbers::pi / 2, [&](double t) {
    const double u = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    return std::numbers::pi * u * u * (3 - 2 * u);
  });
  Expected<GaitCycles> c = FindGaitCycles(m);
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_NEAR(c->segment.period_s, T, 0.01 * T);
  EXPECT_GE(c->segment.num_cycles, 3);
  EXPECT_GE(c->segments.size(), 2u);
  const int first = c->segment.first_frame, last = first + c->segment.num_frames;
  EXPECT_TRUE(last <= (t0 + 0.3) * fps || first >= (t1 - 0.3) * fps) << first << "-" << last << ": " << c->rule;
  EXPECT_FALSE(c->straightened) << c->rule;
  bool named = false;
  for (const LeftOutPart& p : c->left_out) {
    named |= p.why.find("turn-around") != std::string::npos && p.first_frame < t1 * fps && p.last_frame > t0 * fps;
  }
  EXPECT_TRUE(named);
}

// One authored cycle (synth --cycles 1) is a seamless loop: fitted as exactly one period, it
// matches the fit of four strides of the same walk.
TEST(GaitCyclesTest, OneAuthoredLoopFitsLikeTheWalkItCameFrom) {
  const motion::WalkStyle style;
  const double T = motion::StridePeriod(style);
  for (double fps : {30.0, 60.0}) {
    SCOPED_TRACE(fps);
    const motion::Motion one = Walk(style, 1, fps);
    Expected<GaitCycles> c = FindGaitCycles(one);
    ASSERT_TRUE(c.ok()) << c.error();
    EXPECT_TRUE(c->segment.loop);
    EXPECT_EQ(c->segment.num_cycles, 1);
    // The loop's length is read to a fraction of a frame (the walker's stride is 32.7 frames
    // at 30 fps, 65.5 at 60).
    EXPECT_NEAR(c->segment.period_s, T, 0.15 / fps);
    EXPECT_LT(c->seam_jump, 0.5);
    EXPECT_NEAR(c->segment.speed_mps, style.speed_mps, 0.01 * style.speed_mps);

    GaitFitOptions o;
    o.num_components = 8;
    o.harmonics = 3;
    GaitFitSummary s1, s4;
    Expected<GaitModel> loop = FitGait(one, o, &s1);
    ASSERT_TRUE(loop.ok()) << loop.error();
    Expected<GaitModel> four = FitGait(Walk(style, 4, fps), o, &s4);
    ASSERT_TRUE(four.ok()) << four.error();
    EXPECT_NEAR(s1.period_s, s4.period_s, 5e-3 * s4.period_s);
    EXPECT_NEAR(s1.speed_mps, s4.speed_mps, 0.01 * s4.speed_mps);
    EXPECT_LT(s1.rms_angle_error_deg, s4.rms_angle_error_deg + 0.5);
    EXPECT_LT(s1.rms_position_error_m, s4.rms_position_error_m + 0.005);
  }
}

// An in-place walk (root travel removed) takes its speed from the stance feet and fits like
// the travelling walk; --speed overrides the inferred speed.
TEST(GaitCyclesTest, InPlaceWalkTakesItsSpeedFromTheFeet) {
  const motion::WalkStyle style;
  const motion::Motion walk = Walk(style, 4, 60);
  const motion::Motion still = InPlace(walk);
  Expected<GaitCycles> c = FindGaitCycles(still);
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_TRUE(c->segment.in_place);
  EXPECT_LT(std::abs(c->own_root_speed_mps), 0.01);
  EXPECT_NEAR(c->segment.speed_mps, style.speed_mps, 0.05 * style.speed_mps);
  Expected<GaitCycles> travelling = FindGaitCycles(walk);
  ASSERT_TRUE(travelling.ok());
  EXPECT_NEAR(c->segment.frame.yaw, travelling->segment.frame.yaw, 0.02);
  GaitCycleOptions o;
  o.speed_mps = 0.9;
  Expected<GaitCycles> given = FindGaitCycles(still, o);
  ASSERT_TRUE(given.ok()) << given.error();
  EXPECT_EQ(given->segment.speed_mps, 0.9);

  GaitFitOptions fo;
  fo.num_components = 8;
  fo.harmonics = 3;
  GaitFitSummary a, b;
  ASSERT_TRUE(FitGait(walk, fo, &a).ok());
  Expected<GaitModel> m = FitGait(still, fo, &b);
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_NEAR(b.period_s, a.period_s, 0.01 * a.period_s);
  EXPECT_NEAR(b.speed_mps, a.speed_mps, 0.05 * a.speed_mps);
  EXPECT_LT(b.rms_angle_error_deg, a.rms_angle_error_deg + 0.5);
  // The model travels: its stance feet stay (nearly) put, as the travelling walk's do.
  EXPECT_LT(b.model_skate_m_per_m, a.model_skate_m_per_m + 0.1);
}

// Every shared real clip (three folders, two rigs) has a gait to find, at walking periods and
// speeds; on the Bandai takes the strike period agrees with the posture autocorrelation.
TEST(GaitCyclesTest, EverySharedRealClipHasAGait) {
  std::vector<std::string> clips = testing::SharedClipPaths();
  for (const std::string& dir :
       {testing::SharedDataDir() + "/bandai-namco-walk-dataset-1", testing::SharedDataDir() + "/cmu-142"}) {
    for (const std::string& p : testing::BvhFilesIn(dir)) clips.push_back(p);
  }
  ASSERT_EQ(clips.size(), 28u + 14u + 1u);
  double worst_flight = 0;
  for (const std::string& path : clips) {
    SCOPED_TRACE(path);
    Expected<motion::Motion> m = motion::ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    Expected<GaitCycles> c = FindGaitCycles(*m);
    ASSERT_TRUE(c.ok()) << c.error();
    EXPECT_GE(c->segment.num_cycles, 2);
    EXPECT_GT(c->segment.period_s, 0.6);
    EXPECT_LT(c->segment.period_s, 2.2);
    EXPECT_GT(c->segment.speed_mps, 0.3);
    EXPECT_LT(c->segment.speed_mps, 2.0);
    EXPECT_FALSE(c->segment.in_place);
    // Walks: hardly a frame without a planted foot (a sliding or jittering foot at a heel strike
    // or toe-off; measured at most 0.6 %), half the flight that makes a run.
    EXPECT_FALSE(c->IsRun()) << "flight " << c->flight_fraction;
    EXPECT_LT(c->flight_fraction, 0.5 * kRunFlightFraction);
    worst_flight = std::max(worst_flight, c->flight_fraction);
    if (path.find("dataset-2") != std::string::npos) {
      Expected<StridePeriod> auto_period = EstimateStridePeriod(*m);
      ASSERT_TRUE(auto_period.ok());
      EXPECT_NEAR(c->segment.period_s, auto_period->period_s, 0.05 * auto_period->period_s);
    }
  }
  std::printf("[ measured ] worst flight fraction of a shared walk: %.4f\n", worst_flight);
}

}  // namespace
}  // namespace gaitspace::gait

namespace gaitspace::gait {
namespace {

// RMS over phases of the difference between two gaits on one posture space, root position left
// out (degrees; the rotation coordinates are rotation vectors and angles), at the best phase
// shift within 5 % of a stride (phase alignment reads heel strikes off each model, and the
// models' speeds differ by a few percent).
double PostureRmsDeg(const GaitModel& a, const GaitModel& b) {
  const PostureSeries sa = a.Series(), sb = b.Series();
  double best = INFINITY;
  for (int k = -50; k <= 50; ++k) {
    double sum = 0;
    long count = 0;
    for (int i = 0; i < 50; ++i) {
      const Eigen::VectorXd p = sa.Evaluate(i / 50.0), q = sb.Evaluate(i / 50.0 + k * 1e-3);
      for (const PostureBlock& blk : a.space->blocks()) {
        if (blk.kind == PostureBlock::Kind::kRootPosition) continue;
        const int width = blk.kind == PostureBlock::Kind::kChannelAngle ? 1 : 3;
        sum += (p.segment(blk.column, width) - q.segment(blk.column, width)).squaredNorm();
        count += width;
      }
    }
    best = std::min(best, std::sqrt(sum / static_cast<double>(count)) * 180.0 / std::numbers::pi);
  }
  return best;
}

// One stride of a real take made into an authored loop, and the take with its root travel
// removed, fit like the take they came from (three takes, two datasets).
TEST(GaitCyclesTest, LoopAndInPlaceVersionsOfRealTakesFitLikeTheTake) {
  const std::string data = testing::SharedDataDir();
  for (const std::string name :
       {"bandai-namco-walk/dataset-2_walk_normal_001.bvh", "bandai-namco-walk/dataset-2_walk_elderly_001.bvh",
        "bandai-namco-walk-dataset-1/dataset-1_walk_happy_002.bvh"}) {
    SCOPED_TRACE(name);
    Expected<motion::Motion> m = motion::ReadMotion(data + "/" + name);
    ASSERT_TRUE(m.ok()) << m.error();
    const double dt = m->clip.frame_time;
    Expected<GaitCycles> c = FindGaitCycles(*m);
    ASSERT_TRUE(c.ok()) << c.error();
    GaitFitOptions o;
    o.num_components = 8;
    o.harmonics = 3;
    GaitFitSummary full_s;
    Expected<GaitModel> full = FitGait(*m, o, &full_s);
    ASSERT_TRUE(full.ok()) << full.error();
    o.space = full->space;

    // The loop: the segment's middle stride, its last quarter cross-faded.
    const int stride = static_cast<int>(std::lround(c->segment.period_s / dt));
    const int first = c->segment.first_frame + c->segment.num_frames / 2 - stride / 2;
    const motion::Motion loop = testing::AuthoredLoop(*m, first, stride, stride / 4);
    Expected<GaitCycles> lc = FindGaitCycles(loop);
    ASSERT_TRUE(lc.ok()) << lc.error();
    EXPECT_TRUE(lc->segment.loop) << lc->rule;
    EXPECT_EQ(lc->segment.num_cycles, 1);
    EXPECT_NEAR(lc->segment.period_s, stride * dt, 0.5 * dt);
    // One real stride against the mean of the take's: within the take's own stride-to-stride spread.
    GaitFitSummary loop_s;
    const std::optional<GaitModel> looped = FitLike(loop, o, full_s, 0.05, 0.08, &loop_s);
    ASSERT_TRUE(looped);
    const double loop_rms = PostureRmsDeg(*full, *looped);

    // In place: the same strides, speed from the feet.
    const motion::Motion still = testing::InPlace(*m);
    Expected<GaitCycles> ic = FindGaitCycles(still);
    ASSERT_TRUE(ic.ok()) << ic.error();
    EXPECT_TRUE(ic->segment.in_place);
    // Landing and push-off frames move back slower than the pelvis: on the 43 shared takes the
    // feet's speed is 0.88-1.06 of the root's (mean 0.95; gait_events.md).
    EXPECT_NEAR(ic->segment.speed_mps, c->segment.speed_mps, 0.15 * c->segment.speed_mps);
    GaitFitSummary still_s;
    Expected<GaitModel> fitted = FitGait(still, o, &still_s);
    ASSERT_TRUE(fitted.ok()) << fitted.error();
    EXPECT_NEAR(still_s.period_s, full_s.period_s, 0.01 * full_s.period_s);
    const double still_rms = PostureRmsDeg(*full, *fitted);
    std::printf(
        "[ measured ] %s: loop period %+.1f%%, speed %+.1f%%, posture rms %.2f deg; in place speed %+.1f%%, posture "
        "rms %.2f deg\n",
        name.c_str(), 100 * (loop_s.period_s / full_s.period_s - 1), 100 * (loop_s.speed_mps / full_s.speed_mps - 1),
        loop_rms, 100 * (still_s.speed_mps / full_s.speed_mps - 1), still_rms);
    EXPECT_LT(loop_rms, 5.0);
    EXPECT_LT(still_rms, 1.0);
  }
}

}  // namespace
}  // namespace gaitspace::gait
