#include "gaitspace/motion/procedural_walker.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/walker_skeleton.h"

namespace gaitspace::motion {
namespace {

using ::testing::HasSubstr;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// A preset walk whose fps makes one stride a whole number of frames, so that frame f + N is
// the pose at t + T exactly.
struct Walk {
  std::string name;
  WalkOptions options;
  Motion motion;
  int frames_per_stride = 0;
  std::vector<std::vector<Eigen::Isometry3d>> X_WJ;  // (num_frames x num_joints) world poses
};

// The walks and the runs: the ground truth holds for both.
std::vector<Walk> PresetWalks() {
  std::vector<Walk> walks;
  std::vector<std::string> names = WalkStyleNames();
  for (const std::string& run : RunStyleNames()) names.push_back(run);
  for (const std::string& name : names) {
    Walk w;
    w.name = name;
    Expected<WalkStyle> style = WalkStyleByName(name);
    EXPECT_TRUE(style.ok()) << style.error();
    if (!style) continue;
    w.options.style = *style;
    w.options.cycles = 3;
    const double T = StridePeriod(w.options.style);
    w.frames_per_stride = static_cast<int>(std::lround(60.0 * T));
    w.options.fps = w.frames_per_stride / T;
    Expected<Motion> m = SynthesizeWalk(w.options);
    EXPECT_TRUE(m.ok()) << name << ": " << m.error();
    if (!m) continue;
    w.motion = std::move(m).value();
    for (int f = 0; f < w.motion.clip.num_frames; ++f) {
      w.X_WJ.emplace_back();
      ComputeWorldTransforms(w.motion.skeleton, w.motion.clip.frame(f), w.motion.X_WS(), &w.X_WJ.back());
    }
    walks.push_back(std::move(w));
  }
  return walks;
}

const std::vector<Walk>& Walks() {
  static const std::vector<Walk> walks = PresetWalks();  // synthesised once for all tests
  return walks;
}

// Stance timing straight from the style (not from the walker's code): the stance of a foot
// starts at its heel strike, t = kT (right) or (k + 1/2) T (left), and lasts duty_factor T.
// `at_event` (optional): t is within rounding of a heel strike or toe-off.
bool InStance(const WalkStyle& s, Side side, double t, int* stance_index, bool* at_event = nullptr) {
  const double x = t / (120.0 / s.cadence_steps_per_min) - (side == Side::kLeft ? 0.5 : 0.0);
  const double k = std::floor(x);
  *stance_index = static_cast<int>(k);
  const double phase = x - k;
  if (at_event) *at_event = std::min({phase, 1.0 - phase, std::abs(phase - s.duty_factor)}) < 1e-9;
  return phase < s.duty_factor;
}

constexpr Side kSides[] = {Side::kLeft, Side::kRight};
const char* SideName(Side s) { return s == Side::kLeft ? "Left" : "Right"; }

size_t U(int i) { return static_cast<size_t>(i); }

// Joint indices of one leg of the walker skeleton.
struct Leg {
  int hip, knee, ankle, toe;
};

Leg FindLeg(const Skeleton& sk, Side side) {
  const std::string s = SideName(side);
  return {sk.FindJoint(s + "UpLeg"), sk.FindJoint(s + "Leg"), sk.FindJoint(s + "Foot"), sk.FindJoint(s + "ToeBase")};
}

// World positions of the sole points (heel, balls, toe tip) and of the toe joint, in that order.
std::array<Eigen::Vector3d, 5> SolePoints(const std::vector<Eigen::Isometry3d>& X, const Leg& leg,
                                          const WalkerDimensions& body) {
  std::array<Eigen::Vector3d, 5> p;
  const std::array<WalkerSolePoint, 4> sole = WalkerSolePoints(body);
  for (size_t i = 0; i < sole.size(); ++i) {
    p[i] = X[U(sole[i].segment == FootSegment::kFoot ? leg.ankle : leg.toe)] * sole[i].position;
  }
  p[4] = X[U(leg.toe)].translation();
  return p;
}

// Knee flexion, deg: the angle between thigh and shank.
double KneeFlexionDeg(const std::vector<Eigen::Isometry3d>& X, const Leg& leg) {
  const Eigen::Vector3d thigh = X[U(leg.knee)].translation() - X[U(leg.hip)].translation();
  const Eigen::Vector3d shank = X[U(leg.ankle)].translation() - X[U(leg.knee)].translation();
  return std::acos(std::clamp(thigh.normalized().dot(shank.normalized()), -1.0, 1.0)) * kRadToDeg;
}

// Foot pitch, deg, positive = toe down: the Foot frame's forward axis (its Z) against the floor.
double FootPitchDeg(const std::vector<Eigen::Isometry3d>& X, const Leg& leg) {
  return -std::asin(X[U(leg.ankle)].linear().col(2).z()) * kRadToDeg;
}

// 1. Invalid options.
TEST(ProceduralWalkerTest, RejectsEveryOutOfRangeFieldByName) {
  std::string error;
  ASSERT_TRUE(WalkOptions{}.IsValid(&error)) << error;
  struct Case {
    const char* field;
    double WalkStyle::*member;
    double low, high;  // one value below and one above the range
  };
  const Case cases[] = {
      {"speed_mps", &WalkStyle::speed_mps, 0.0, 6.5},
      {"cadence_steps_per_min", &WalkStyle::cadence_steps_per_min, 30, 250},
      {"step_width_m", &WalkStyle::step_width_m, -0.01, 0.6},
      {"duty_factor", &WalkStyle::duty_factor, 0.15, 0.9},
      {"trunk_lean_deg", &WalkStyle::trunk_lean_deg, -30, 60},
      {"knee_lift_m", &WalkStyle::knee_lift_m, 0.0, 0.4},
      {"heel_strike_deg", &WalkStyle::heel_strike_deg, -1, 35},
      {"heel_off_fraction", &WalkStyle::heel_off_fraction, 0.2, 0.95},
      {"toe_off_deg", &WalkStyle::toe_off_deg, -1, 55},
      {"arm_swing_deg", &WalkStyle::arm_swing_deg, -1, 70},
      {"elbow_flex_deg", &WalkStyle::elbow_flex_deg, -1, 130},
      {"bounce_m", &WalkStyle::bounce_m, -0.01, 0.2},
      {"hip_sway_m", &WalkStyle::hip_sway_m, -0.01, 0.2},
      {"pelvis_yaw_deg", &WalkStyle::pelvis_yaw_deg, -1, 40},
      {"pelvis_roll_deg", &WalkStyle::pelvis_roll_deg, -1, 25},
      {"pelvis_tilt_deg", &WalkStyle::pelvis_tilt_deg, -25, 35},
      {"chest_yaw_deg", &WalkStyle::chest_yaw_deg, -1, 35},
      {"toe_out_deg", &WalkStyle::toe_out_deg, -25, 35},
  };
  for (const Case& c : cases) {
    for (const double bad : {c.low, c.high, std::nan("")}) {
      WalkOptions o;
      o.style.*c.member = bad;
      const std::string field = std::string("style.") + c.field;
      EXPECT_FALSE(o.style.IsValid(nullptr)) << field << " = " << bad;
      EXPECT_FALSE(o.IsValid(&error)) << field << " = " << bad;
      EXPECT_THAT(error, HasSubstr(field)) << error;
      Expected<Motion> m = SynthesizeWalk(o);
      ASSERT_FALSE(m.ok()) << field << " = " << bad;
      EXPECT_THAT(m.error(), HasSubstr(field)) << m.error();
    }
  }
  struct OptionCase {
    const char* field;
    void (*set)(WalkOptions*);
  };
  const OptionCase option_cases[] = {
      {"body.stature_m", [](WalkOptions* o) { o->body.stature_m = 0.3; }},
      {"body.stature_m", [](WalkOptions* o) { o->body.stature_m = 3.0; }},
      {"fps", [](WalkOptions* o) { o->fps = 0.5; }},
      {"fps", [](WalkOptions* o) { o->fps = 2000; }},
      {"cycles", [](WalkOptions* o) { o->cycles = 0; }},
      {"cycles", [](WalkOptions* o) { o->cycles = 1001; }},
      {"cycles",
       [](WalkOptions* o) {  // too many frames in all
         o->cycles = 1000;
         o->fps = 1000;
       }},
  };
  for (const OptionCase& c : option_cases) {
    WalkOptions o;
    c.set(&o);
    EXPECT_FALSE(o.IsValid(&error)) << c.field;
    EXPECT_THAT(error, HasSubstr(c.field)) << error;
    Expected<Motion> m = SynthesizeWalk(o);
    ASSERT_FALSE(m.ok()) << c.field;
    EXPECT_THAT(m.error(), HasSubstr(c.field)) << m.error();
  }
}

TEST(ProceduralWalkerTest, RejectsAStepBeyondTheLegsReach) {
  WalkOptions o;
  o.style.speed_mps = 3.0;
  o.style.cadence_steps_per_min = 40;  // a 9 m stride
  ASSERT_TRUE(o.IsValid(nullptr));
  Expected<Motion> m = SynthesizeWalk(o);
  ASSERT_FALSE(m.ok());
  EXPECT_THAT(m.error(), HasSubstr("reach")) << m.error();
  EXPECT_THAT(m.error(), HasSubstr("style.speed_mps")) << m.error();
  EXPECT_FALSE(PelvisBaseHeight(o).ok());
}

TEST(ProceduralWalkerTest, RejectsAnUnknownStyleName) {
  Expected<WalkStyle> s = WalkStyleByName("moonwalk");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error(), HasSubstr("moonwalk")) << s.error();
  EXPECT_THAT(s.error(), HasSubstr("normal")) << s.error();
}

TEST(ProceduralWalkerTest, NormalIsTheDefaultStyleAndEveryNameIsValid) {
  const WalkStyle normal = *WalkStyleByName("normal"), defaults;
  EXPECT_EQ(std::memcmp(&normal, &defaults, sizeof(WalkStyle)), 0);  // doubles only: no padding
  std::vector<std::string> all = WalkStyleNames();
  for (const std::string& n : RunStyleNames()) all.push_back(n);
  for (const std::string& n : all) {
    Expected<WalkStyle> s = WalkStyleByName(n);
    ASSERT_TRUE(s.ok()) << n;
    std::string why;
    EXPECT_TRUE(s->IsValid(&why)) << n << ": " << why;
    EXPECT_EQ(IsRun(*s), n == "jog" || n == "run") << n;
  }
}

// 2. Presets and skeleton.
TEST(ProceduralWalkerTest, EveryPresetSynthesisesOnThe21JointSkeleton) {
  const std::vector<std::string> names = WalkStyleNames();
  for (const char* required : {"normal", "brisk", "tired", "proud"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
  const std::vector<std::string> runs = RunStyleNames();
  ASSERT_EQ(Walks().size(), names.size() + runs.size());
  for (const std::string& name : names) EXPECT_FALSE(IsRun(*WalkStyleByName(name))) << name;
  for (const std::string& name : runs) EXPECT_TRUE(IsRun(*WalkStyleByName(name))) << name;
  for (const Walk& w : Walks()) {
    SCOPED_TRACE(w.name);
    EXPECT_TRUE(w.options.style.IsValid(nullptr));
    const Skeleton& sk = w.motion.skeleton;
    int joints = 0, end_sites = 0;
    std::set<std::string> unique;
    for (const Joint& j : sk.joints()) {
      (j.end_site ? end_sites : joints) += 1;
      unique.insert(j.name);
      EXPECT_EQ(j.channels.size(), j.end_site ? 0u : (j.parent < 0 ? 6u : 3u)) << j.name;
    }
    EXPECT_EQ(joints, 21);
    EXPECT_EQ(end_sites, 5);
    EXPECT_EQ(unique.size(), sk.joints().size());
    for (const char* name :
         {"Hips", "Spine1", "Head", "LeftArm", "RightForeArm", "LeftUpLeg", "RightFoot", "LeftToeBase"}) {
      EXPECT_GE(sk.FindJoint(name), 0) << name;
    }
    const Clip& clip = w.motion.clip;
    EXPECT_EQ(clip.num_channels, 66);
    EXPECT_EQ(clip.num_frames, 3 * w.frames_per_stride + 1);
    EXPECT_DOUBLE_EQ(clip.frame_time, 1.0 / w.options.fps);
    EXPECT_EQ(w.motion.source.unit, LengthUnit::kCentimetre);
    EXPECT_EQ(w.motion.source.up, UpAxis::kY);
    // No ZXY decomposition near gimbal lock (knees are hinges written directly as X).
    for (const Joint& j : sk.joints()) {
      if (j.end_site || (j.name.ends_with("Leg") && !j.name.ends_with("UpLeg"))) continue;
      const int x = j.first_channel + (j.parent < 0 ? 4 : 1);
      for (int f = 0; f < clip.num_frames; ++f) {
        ASSERT_LT(std::abs(clip.at(f, x)) * kRadToDeg, 80.0) << j.name << " frame " << f;
      }
    }
  }
}

TEST(ProceduralWalkerTest, RestPoseStandsOnTheFloor) {
  const WalkerDimensions body;
  const Skeleton sk = MakeWalkerSkeleton(body);
  std::vector<double> rest(static_cast<size_t>(sk.num_channels()), 0.0);
  rest[1] = sk.joint(0).offset.y();  // Hips Yposition: the rest height
  std::vector<Eigen::Isometry3d> X;
  ComputeWorldTransforms(sk, rest, Eigen::Isometry3d::Identity(), &X);  // source frame, Y up
  EXPECT_NEAR(X[U(sk.FindJoint("LeftUpLeg"))].translation().y(), 0.530 * body.stature_m, 1e-12);
  for (const Side side : kSides) {
    const Leg leg = FindLeg(sk, side);
    for (const WalkerSolePoint& p : WalkerSolePoints(body)) {
      const Eigen::Isometry3d& X_J = X[U(p.segment == FootSegment::kFoot ? leg.ankle : leg.toe)];
      EXPECT_NEAR((X_J * p.position).y(), 0.0, 1e-12) << SideName(side) << " " << p.name;
    }
    // The toe joint (the forefoot rocker's axis) lies on the sole line, the toe tip is the
    // ToeBase end site.
    ASSERT_TRUE(sk.joint(leg.toe + 1).end_site);
    EXPECT_NEAR(X[U(leg.toe)].translation().y(), 0.0, 1e-12);
    EXPECT_NEAR((X[U(leg.toe)] * WalkerSolePoints(body)[3].position - X[U(leg.toe + 1)].translation()).norm(), 0.0,
                1e-12);
  }
  const Eigen::Vector3d top = X[U(sk.FindJoint("Head")) + 1].translation();  // Head's End Site
  EXPECT_NEAR(top.y(), body.stature_m, 1e-12);
}

// 3. Foot phases, contacts and zero foot skate.
TEST(ProceduralWalkerTest, FootPhasesFollowTheStyle) {
  for (const Walk& w : Walks()) {
    SCOPED_TRACE(w.name);
    const WalkStyle& s = w.options.style;
    for (const Side side : kSides) {
      int stance_frames = 0;
      for (int f = 0; f < w.motion.clip.num_frames; ++f) {
        const double t = f * w.motion.clip.frame_time;
        int k = 0;
        bool at_event = false;
        const bool stance = InStance(s, side, t, &k, &at_event);
        stance_frames += stance;
        if (at_event) continue;
        EXPECT_EQ(stance, FootInStance(s, side, t)) << SideName(side) << " t " << t;
        // Fraction of the stance since heel strike: heel rocker for 16%, flat until heel-off.
        const double T = StridePeriod(s), x = t / T - (side == Side::kLeft ? 0.5 : 0.0);
        const double in_stance = (x - std::floor(x)) / s.duty_factor;
        if (std::abs(in_stance - 0.16) < 1e-9 || std::abs(in_stance - s.heel_off_fraction) < 1e-9) continue;
        const FootPhase expected = !stance                           ? FootPhase::kSwing
                                   : in_stance < 0.16                ? FootPhase::kHeelRocker
                                   : in_stance < s.heel_off_fraction ? FootPhase::kFootFlat
                                                                     : FootPhase::kForefootRocker;
        EXPECT_EQ(FootPhaseAt(s, side, t), expected) << SideName(side) << " t " << t;
      }
      // duty_factor of the frames (a walk more than half, a run less), within a frame a stance.
      EXPECT_NEAR(stance_frames, s.duty_factor * (w.motion.clip.num_frames - 1), 2 * 3 + 1) << SideName(side);
    }
  }
}

// Every sole point (heel, balls, toe tip) and the toe joint that is on the floor (< 1 mm) in
// two consecutive frames of a stance moves less than kRollIn horizontally between them, and in
// every stance frame the lowest sole point is on the floor (within 1 mm). The rockers' pivots
// do not move at all (next test): a point rolling onto or off the floor about a pivot at
// distance r moves horizontally by h^2 / 2r while h above it, so by at most (1 mm)^2 / 2 r_min
// while under 1 mm (2.6 um, r_min = heel to ball): that is the geometry of rolling, not a slide.
TEST(ProceduralWalkerTest, SolePointsOnTheFloorDoNotSkate) {
  for (const Walk& w : Walks()) {
    SCOPED_TRACE(w.name);
    const WalkerFoot foot = MakeWalkerFoot(w.options.body);
    const double roll_in = 1e-6 / (2.0 * (foot.heel_back_m + foot.toe_joint_forward_m)) + 1e-9;
    ASSERT_LT(roll_in, 3e-6);
    for (const Side side : kSides) {
      const Leg leg = FindLeg(w.motion.skeleton, side);
      double max_skate = 0.0, lowest = 1.0, highest_lowest = -1.0;
      for (int f = 0; f < w.motion.clip.num_frames; ++f) {
        int k = 0, k_next = 0;
        if (!InStance(w.options.style, side, f * w.motion.clip.frame_time, &k)) continue;
        const std::array<Eigen::Vector3d, 5> p = SolePoints(w.X_WJ[U(f)], leg, w.options.body);
        double low = 1.0;
        for (size_t i = 0; i < 4; ++i) low = std::min(low, p[i].z());
        lowest = std::min(lowest, low);
        highest_lowest = std::max(highest_lowest, low);
        if (f + 1 >= w.motion.clip.num_frames ||
            !InStance(w.options.style, side, (f + 1) * w.motion.clip.frame_time, &k_next) || k_next != k) {
          continue;
        }
        const std::array<Eigen::Vector3d, 5> q = SolePoints(w.X_WJ[U(f + 1)], leg, w.options.body);
        for (size_t i = 0; i < p.size(); ++i) {
          if (p[i].z() < 1e-3 && q[i].z() < 1e-3) max_skate = std::max(max_skate, (q[i] - p[i]).head<2>().norm());
        }
      }
      EXPECT_LT(max_skate, roll_in) << SideName(side);
      EXPECT_GT(lowest, -1e-3) << SideName(side) << ": a sole point below the floor";
      EXPECT_LT(highest_lowest, 1e-3) << SideName(side) << ": no sole point on the floor";
    }
  }
}

TEST(ProceduralWalkerTest, RockerPivotsStayExactlyOnThePlannedContacts) {
  for (const Walk& w : Walks()) {
    SCOPED_TRACE(w.name);
    const Eigen::Isometry3d X_WS = w.motion.X_WS();
    const Clip& clip = w.motion.clip;
    for (const Side side : kSides) {
      const Leg leg = FindLeg(w.motion.skeleton, side);
      const int toe_x = w.motion.skeleton.joint(leg.toe).first_channel + 1;  // channels Z X Y
      double max_error = 0.0, max_move = 0.0, max_toe_error = 0.0;
      int current = -1000, heel_strikes = 0;
      std::array<Eigen::Vector3d, 5> first{};  // each contact where it was first planned
      std::array<bool, 5> seen{};
      for (int f = 0; f < clip.num_frames; ++f) {
        const double t = f * clip.frame_time;
        const std::array<Eigen::Vector3d, 5> p = SolePoints(w.X_WJ[U(f)], leg, w.options.body);
        const double x = t / StridePeriod(w.options.style) - (side == Side::kLeft ? 0.5 : 0.0);
        if (std::abs(x - std::round(x)) < 1e-9) {
          // A frame right at heel strike: the heel is down on its planned point, toe up.
          ++heel_strikes;
          const double strike = (std::round(x) + (side == Side::kLeft ? 0.5 : 0.0)) * StridePeriod(w.options.style);
          const std::vector<SoleContact> heel = PlannedContacts(w.options, side, strike);
          ASSERT_EQ(heel.size(), 1u);
          EXPECT_EQ(heel[0].sole, 0);
          EXPECT_LT((X_WS * heel[0].position - p[0]).norm(), 1e-9);
          EXPECT_NEAR(-FootPitchDeg(w.X_WJ[U(f)], leg), w.options.style.heel_strike_deg, 1e-6);
        }
        int k = 0;
        bool at_event = false;
        if (!InStance(w.options.style, side, t, &k, &at_event) || at_event) continue;
        if (k != current) {
          current = k;
          seen.fill(false);
        }
        const std::vector<SoleContact> contacts = PlannedContacts(w.options, side, t);
        EXPECT_FALSE(contacts.empty()) << SideName(side) << " t " << t;
        const FootPhase phase = FootPhaseAt(w.options.style, side, t);
        for (const SoleContact& c : contacts) {
          const size_t i = U(c.sole);
          EXPECT_EQ(c.position.y(), 0.0);
          max_error = std::max(max_error, (X_WS * c.position - p[i]).norm());
          if (!seen[i]) {
            seen[i] = true;
            first[i] = p[i];
          }
          max_move = std::max(max_move, (p[i] - first[i]).norm());
        }
        if (phase == FootPhase::kForefootRocker) {
          // The toe joint and the toes stay put and flat; the toe joint bends by minus the
          // foot's pitch.
          if (!seen[4]) {
            seen[4] = true;
            first[4] = p[4];
          }
          max_move = std::max(max_move, (p[4] - first[4]).norm());
          max_toe_error = std::max(max_toe_error, std::abs(w.X_WJ[U(f)][U(leg.toe)].linear().col(2).z()));
          max_toe_error =
              std::max(max_toe_error, std::abs(clip.at(f, toe_x) + FootPitchDeg(w.X_WJ[U(f)], leg) / kRadToDeg));
        }
      }
      EXPECT_LT(max_error, 1e-9) << SideName(side);
      EXPECT_LT(max_move, 1e-9) << SideName(side);
      EXPECT_LT(max_toe_error, 1e-9) << SideName(side);
      if (side == Side::kRight) {
        EXPECT_EQ(heel_strikes, 4) << "frames at the right heel strikes";
      }
    }
  }
}

// 4. Speed and period.
TEST(ProceduralWalkerTest, RootAdvancesAtTheStyleSpeedAndThePoseRepeatsEveryStride) {
  for (const Walk& w : Walks()) {
    SCOPED_TRACE(w.name);
    const Clip& clip = w.motion.clip;
    const int N = w.frames_per_stride;
    const int strides = (clip.num_frames - 1) / N;
    const Eigen::Vector3d p0 = w.X_WJ.front()[0].translation();
    const Eigen::Vector3d p1 = w.X_WJ[static_cast<size_t>(strides * N)][0].translation();
    EXPECT_NEAR((p1 - p0).norm() / (strides * N * clip.frame_time), w.options.style.speed_mps, 1e-9);
    EXPECT_NEAR((p1 - p0).norm(), strides * StrideLength(w.options.style), 1e-9);
    const int z_column = 2;  // Hips Zposition: forward
    double max_diff = 0.0;
    for (int f = 0; f + N < clip.num_frames; ++f) {
      for (int c = 0; c < clip.num_channels; ++c) {
        const double expected = c == z_column ? StrideLength(w.options.style) : 0.0;
        if (c == z_column) {
          ASSERT_NEAR(clip.at(f + N, c) - clip.at(f, c), expected, 1e-9) << "frame " << f;
        } else {
          max_diff = std::max(max_diff, std::abs(clip.at(f + N, c) - clip.at(f, c)));
        }
      }
    }
    EXPECT_LT(max_diff, 1e-6);
  }
}

// 5. Swing: clears the floor, lands on the planned heel point.
TEST(ProceduralWalkerTest, SwingFootClearsTheFloorAndLandsOnThePlannedHeel) {
  for (const Walk& w : Walks()) {
    SCOPED_TRACE(w.name);
    const WalkStyle& s = w.options.style;
    const double T = StridePeriod(s);
    for (const Side side : kSides) {
      const Leg leg = FindLeg(w.motion.skeleton, side);
      double lowest_swing = 1.0, highest_mid_swing = 0.0;
      for (int f = 0; f < w.motion.clip.num_frames; ++f) {
        const double t = f * w.motion.clip.frame_time;
        int k = 0;
        if (InStance(s, side, t, &k)) continue;
        const std::array<Eigen::Vector3d, 5> p = SolePoints(w.X_WJ[U(f)], leg, w.options.body);
        double low = 1.0;
        for (const Eigen::Vector3d& q : p) low = std::min(low, q.z());
        lowest_swing = std::min(lowest_swing, low);
        // The next heel strike's planned heel contact is where the heel comes down.
        const double next_strike = (k + 1 + (side == Side::kLeft ? 0.5 : 0.0)) * T;
        const std::vector<SoleContact> landing = PlannedContacts(w.options, side, next_strike);
        ASSERT_EQ(landing.size(), 1u);
        EXPECT_EQ(landing[0].sole, 0);  // the heel
        const double x = t / T - (side == Side::kLeft ? 0.5 : 0.0),
                     u = (x - std::floor(x) - s.duty_factor) / (1.0 - s.duty_factor);
        if (u > 0.3 && u < 0.7) highest_mid_swing = std::max(highest_mid_swing, low);
        // The heel closes in on its landing point as the swing ends.
        if (u > 0.98) {
          EXPECT_LT((p[0] - w.motion.X_WS() * landing[0].position).norm(), 0.02) << "frame " << f;
        }
      }
      EXPECT_GT(lowest_swing, -1e-3) << SideName(side) << ": a sole point below the floor in swing";
      EXPECT_GT(highest_mid_swing, 5e-3) << SideName(side) << ": the foot barely leaves the floor";
    }
  }
}

// 6. IK exactness, and the IK never had to clamp.
TEST(ProceduralWalkerTest, AnklesReachThePlannedTrajectoryExactly) {
  for (const Walk& w : Walks()) {
    SCOPED_TRACE(w.name);
    const Skeleton& sk = w.motion.skeleton;
    const Eigen::Isometry3d X_WS = w.motion.X_WS();
    Expected<double> h0 = PelvisBaseHeight(w.options);
    ASSERT_TRUE(h0.ok()) << h0.error();
    for (const Side side : kSides) {
      const Leg leg = FindLeg(sk, side);
      const double length = sk.joint(leg.knee).offset.norm() + sk.joint(leg.ankle).offset.norm();
      double max_error = 0.0, max_extension = 0.0;
      for (int f = 0; f < w.motion.clip.num_frames; ++f) {
        const std::vector<Eigen::Isometry3d>& X = w.X_WJ[U(f)];
        const Eigen::Vector3d p_WA = X[U(leg.ankle)].translation();
        const Eigen::Vector3d planned = X_WS * PlannedAnkle(w.options, side, f * w.motion.clip.frame_time);
        max_error = std::max(max_error, (p_WA - planned).norm());
        max_extension = std::max(max_extension, (p_WA - X[U(leg.hip)].translation()).norm() / length);
      }
      EXPECT_LT(max_error, 1e-9) << SideName(side);
      EXPECT_LE(max_extension, 0.99 + 1e-4) << SideName(side);
      EXPECT_GT(max_extension, 0.985) << SideName(side) << ": the pelvis should be as high as the reach allows";
    }
  }
}

// Valid but extreme styles: the swing still clears the floor (the lift is raised where
// needed) and the IK never clamps, or the walk is refused as out of reach.
TEST(ProceduralWalkerTest, ExtremeStylesStillClearTheFloorAndNeverOverreach) {
  struct Case {
    double speed, cadence, duty, knee_lift, heel_strike, heel_off, toe_off, stature;
  };
  const Case cases[] = {
      {0.32, 55, 0.63, 0.005, 4.3, 0.86, 28.8, 0.83},  {1.01, 44, 0.73, 0.005, 7.1, 0.75, 41.9, 2.36},
      {1.62, 101, 0.80, 0.005, 29.3, 0.33, 8.2, 2.34}, {1.72, 185, 0.51, 0.144, 29.5, 0.83, 49.9, 1.76},
      {1.65, 192, 0.69, 0.231, 1.4, 0.38, 39.6, 1.58}, {0.5, 60, 0.85, 0.005, 30, 0.9, 50, 1.75},
      {1.3, 110, 0.51, 0.005, 0, 0.3, 0, 1.75},
  };
  int synthesised = 0;
  for (const Case& c : cases) {
    WalkOptions o;
    o.style.speed_mps = c.speed;
    o.style.cadence_steps_per_min = c.cadence;
    o.style.duty_factor = c.duty;
    o.style.knee_lift_m = c.knee_lift;
    o.style.heel_strike_deg = c.heel_strike;
    o.style.heel_off_fraction = c.heel_off;
    o.style.toe_off_deg = c.toe_off;
    o.body.stature_m = c.stature;
    o.fps = 120;
    o.cycles = 1;
    SCOPED_TRACE(testing::Message() << "speed " << c.speed << " cadence " << c.cadence << " duty " << c.duty);
    ASSERT_TRUE(o.IsValid(nullptr));
    Expected<Motion> m = SynthesizeWalk(o);
    if (!m) {
      EXPECT_THAT(m.error(), HasSubstr("reach")) << m.error();
      continue;
    }
    ++synthesised;
    std::vector<Eigen::Isometry3d> X;
    for (const Side side : kSides) {
      const Leg leg = FindLeg(m->skeleton, side);
      const double length = m->skeleton.joint(leg.knee).offset.norm() + m->skeleton.joint(leg.ankle).offset.norm();
      double lowest = 1.0, max_extension = 0.0;
      for (int f = 0; f < m->clip.num_frames; ++f) {
        ComputeWorldTransforms(m->skeleton, m->clip.frame(f), m->X_WS(), &X);
        for (const Eigen::Vector3d& p : SolePoints(X, leg, o.body)) lowest = std::min(lowest, p.z());
        max_extension =
            std::max(max_extension, (X[U(leg.ankle)].translation() - X[U(leg.hip)].translation()).norm() / length);
      }
      EXPECT_GT(lowest, -1e-3) << SideName(side);
      EXPECT_LE(max_extension, 0.99 + 1e-4) << SideName(side);
    }
  }
  EXPECT_GE(synthesised, 4);
}

// 7. BVH round trip.
TEST(ProceduralWalkerTest, WritesACentimetreYUpBvhThatReadsBackToTheSamePoses) {
  const Walk& w = Walks().front();
  const std::string path = ::testing::TempDir() + "procedural_walker_round_trip.bvh";
  ASSERT_TRUE(WriteMotion(path, w.motion).ok());
  Expected<Motion> back = ReadMotion(path);
  std::remove(path.c_str());
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_TRUE(back->source.unit_detected);
  EXPECT_TRUE(back->source.up_detected);
  EXPECT_EQ(back->source.unit, LengthUnit::kCentimetre);
  EXPECT_EQ(back->source.up, UpAxis::kY);
  ASSERT_EQ(back->clip.num_frames, w.motion.clip.num_frames);
  EXPECT_NEAR(back->clip.frame_time, w.motion.clip.frame_time, 1e-9);
  ASSERT_EQ(back->skeleton.num_joints(), w.motion.skeleton.num_joints());
  double max_error = 0.0;
  Eigen::Matrix3Xd p_WJ;
  for (int f = 0; f < back->clip.num_frames; ++f) {
    ComputeWorldPositions(back->skeleton, back->clip.frame(f), back->X_WS(), &p_WJ);
    for (int j = 0; j < p_WJ.cols(); ++j) {
      max_error = std::max(max_error,
                           (p_WJ.col(j) - w.X_WJ[static_cast<size_t>(f)][static_cast<size_t>(j)].translation()).norm());
    }
  }
  EXPECT_LT(max_error, 1e-5);
}

// 8. A human-like walk (normal preset): near-straight stance knee in mid-stance, a realistic
// swing knee, pelvis near standing height, heel strike toe up and toe-off toe down. Reference
// values: Perry & Burnfield, "Gait Analysis", 2nd ed. 2010 (mid-stance knee ~5-15 deg after a
// ~15-20 deg loading peak, swing peak ~60 deg, foot ~20 deg toe up at initial contact).
TEST(ProceduralWalkerTest, TheNormalPresetWalksLikeAPerson) {
  const Walk& w = Walks().front();
  ASSERT_EQ(w.name, "normal");
  const WalkStyle& s = w.options.style;
  const double T = StridePeriod(s), standing_hip = w.motion.skeleton.joint(0).offset.y();
  double pelvis = 0.0, mid_stance_knee = 0.0, swing_knee = 0.0, strike_dorsiflexion = -90.0, off_pitch = -90.0;
  for (int f = 0; f < w.motion.clip.num_frames; ++f) {
    const std::vector<Eigen::Isometry3d>& X = w.X_WJ[U(f)];
    pelvis += X[0].translation().z();
    for (const Side side : kSides) {
      const Leg leg = FindLeg(w.motion.skeleton, side);
      const double x = f * w.motion.clip.frame_time / T - (side == Side::kLeft ? 0.5 : 0.0);
      const double phase = x - std::floor(x);  // of the stride, from heel strike
      const double knee = KneeFlexionDeg(X, leg);
      // Perry's mid-stance: from the other foot's toe-off to heel rise.
      if (phase >= s.duty_factor - 0.5 && phase <= s.heel_off_fraction * s.duty_factor) {
        mid_stance_knee = std::max(mid_stance_knee, knee);
      }
      if (phase >= s.duty_factor) swing_knee = std::max(swing_knee, knee);
      if (phase < 1e-9 || phase > 1.0 - 1e-9) {
        strike_dorsiflexion = std::max(strike_dorsiflexion, -FootPitchDeg(X, leg));
      }
      // The last stance frame, within one frame of toe-off.
      const double frame = w.motion.clip.frame_time / T;
      if (phase < s.duty_factor && phase > s.duty_factor - frame) {
        off_pitch = std::max(off_pitch, FootPitchDeg(X, leg));
      }
    }
  }
  pelvis /= w.motion.clip.num_frames;
  EXPECT_LE(mid_stance_knee, 25.0);
  EXPECT_GE(swing_knee, 45.0);
  EXPECT_LE(swing_knee, 75.0);
  EXPECT_GE(pelvis / standing_hip, 0.92);
  EXPECT_LE(pelvis / standing_hip, 1.0);
  EXPECT_GT(strike_dorsiflexion, 0.0);
  EXPECT_GT(off_pitch, 15.0);
}

// Centre of mass of the walker as point masses at its bones' midpoints, de Leva (1996) male
// fractions (the run's flight is planned on this model).
Eigen::Vector3d CentreOfMass(const Skeleton& sk, const std::vector<Eigen::Isometry3d>& X) {
  auto at = [&](const std::string& name) -> Eigen::Vector3d { return X[U(sk.FindJoint(name))].translation(); };
  auto end = [&](const std::string& name) -> Eigen::Vector3d {
    for (int c : sk.Children(sk.FindJoint(name))) {
      if (sk.joint(c).end_site) return X[U(c)].translation();
    }
    ADD_FAILURE() << name << " has no end site";
    return Eigen::Vector3d::Zero();
  };
  Eigen::Vector3d c = 0.1117 * 0.5 * (at("Hips") + at("Spine")) + 0.1633 * 0.5 * (at("Spine") + at("Spine1")) +
                      0.1596 * 0.5 * (at("Spine1") + at("Neck")) + 0.0694 * 0.5 * (at("Head") + end("Head"));
  for (const std::string s : {"Left", "Right"}) {
    c += 0.0271 * 0.5 * (at(s + "Arm") + at(s + "ForeArm")) + 0.0162 * 0.5 * (at(s + "ForeArm") + at(s + "Hand")) +
         0.0061 * 0.5 * (at(s + "Hand") + end(s + "Hand")) + 0.1416 * 0.5 * (at(s + "UpLeg") + at(s + "Leg")) +
         0.0433 * 0.5 * (at(s + "Leg") + at(s + "Foot")) + 0.0137 * 0.5 * (at(s + "Foot") + at(s + "ToeBase"));
  }
  return c;
}

// 9. A run: between the steps both feet are off the floor (every sole point above it) and the
// centre of mass falls freely, vertical acceleration -g and none forward, through the whole
// flight; the pelvis is lowest in mid-stance.
TEST(ProceduralWalkerTest, RunsFlyBetweenStepsWithTheCentreOfMassInFreeFall) {
  int runs = 0;
  for (const Walk& w : Walks()) {
    if (!IsRun(w.options.style)) continue;
    ++runs;
    SCOPED_TRACE(w.name);
    const WalkStyle& s = w.options.style;
    const double dt = w.motion.clip.frame_time, T = StridePeriod(s);
    int flight_frames = 0;
    double worst_fall = 0.0, worst_forward = 0.0, lowest_sole_in_flight = 1.0;
    auto com = [&](int f) { return CentreOfMass(w.motion.skeleton, w.X_WJ[U(f)]); };
    for (int f = 1; f + 1 < w.motion.clip.num_frames; ++f) {
      bool flight = true;
      for (int g = f - 1; g <= f + 1; ++g) {
        flight = flight && !FootInStance(s, Side::kLeft, g * dt) && !FootInStance(s, Side::kRight, g * dt);
      }
      if (!flight) continue;
      ++flight_frames;
      const Eigen::Vector3d a = (com(f + 1) - 2.0 * com(f) + com(f - 1)) / (dt * dt);  // world: Z up
      worst_fall = std::max(worst_fall, std::abs(a.z() + 9.81));
      worst_forward = std::max(worst_forward, std::abs(a.y()));
      for (const Side side : kSides) {
        const std::array<Eigen::Vector3d, 5> p = SolePoints(w.X_WJ[U(f)], FindLeg(w.motion.skeleton, side), w.options.body);
        for (const Eigen::Vector3d& q : p) lowest_sole_in_flight = std::min(lowest_sole_in_flight, q.z());
      }
    }
    // Flight is 1 - 2 duty of the time; counted here are frames whose neighbours fly too.
    EXPECT_GT(flight_frames, 0.8 * (1.0 - 2.0 * s.duty_factor) * (w.motion.clip.num_frames - 1) - 2 * 6);
    EXPECT_LT(worst_fall, 0.05);  // m/s^2 (0.005 g): the correction is a series of 48 harmonics
    EXPECT_LT(worst_forward, 0.05);
    EXPECT_GT(lowest_sole_in_flight, 0.0) << "a sole point on the floor in flight";
    const int mid = static_cast<int>(std::lround(0.5 * s.duty_factor * T / dt));
    EXPECT_LT(w.X_WJ[U(mid)][0].translation().z(), w.X_WJ[0][0].translation().z() - 0.01);
    std::printf("[ measured ] %s: %d flight frames, centre of mass off free fall by %.3f m/s^2 (up), %.3f (forward)\n",
                w.name.c_str(), flight_frames, worst_fall, worst_forward);
  }
  EXPECT_EQ(runs, static_cast<int>(RunStyleNames().size()));
}

// MeasureBody estimates stature from the pelvis height (0.530 of stature when standing): every
// preset walks tall enough for the estimate to land within 10%. A run's stance knee bends more
// (its pelvis sits lower), so it reads shorter: within 15%.
TEST(ProceduralWalkerTest, MeasureBodyRecoversTheStatureOfEveryPreset) {
  for (const Walk& w : Walks()) {
    const BodyMeasures m = MeasureBody({w.motion.skeleton, w.motion.clip}, w.motion.X_WS());
    EXPECT_EQ(m.pelvis, 0) << w.name;
    const double tolerance = IsRun(w.options.style) ? 0.15 : 0.1;
    EXPECT_NEAR(m.standing_height, w.options.body.stature_m, tolerance * w.options.body.stature_m) << w.name;
  }
}

}  // namespace
}  // namespace gaitspace::motion
