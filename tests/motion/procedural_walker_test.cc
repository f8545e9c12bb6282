#include "gaitspace/motion/procedural_walker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/walker_skeleton.h"

namespace gaitspace::motion {
namespace {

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

std::vector<Walk> PresetWalks() {
  std::vector<Walk> walks;
  for (const std::string& name : WalkStyleNames()) {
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
      {"speed_mps", &WalkStyle::speed_mps, 0.0, 3.5},
      {"cadence_steps_per_min", &WalkStyle::cadence_steps_per_min, 30, 250},
      {"step_width_m", &WalkStyle::step_width_m, -0.01, 0.6},
      {"duty_factor", &WalkStyle::duty_factor, 0.5, 0.9},
      {"trunk_lean_deg", &WalkStyle::trunk_lean_deg, -30, 60},
      {"knee_lift_m", &WalkStyle::knee_lift_m, 0.0, 0.4},
      {"foot_pitch_deg", &WalkStyle::foot_pitch_deg, -1, 50},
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
      EXPECT_NE(error.find(field), std::string::npos) << error;
      Expected<Motion> m = SynthesizeWalk(o);
      ASSERT_FALSE(m.ok()) << field << " = " << bad;
      EXPECT_NE(m.error().find(field), std::string::npos) << m.error();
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
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    Expected<Motion> m = SynthesizeWalk(o);
    ASSERT_FALSE(m.ok()) << c.field;
    EXPECT_NE(m.error().find(c.field), std::string::npos) << m.error();
  }
}

TEST(ProceduralWalkerTest, RejectsAStepBeyondTheLegsReach) {
  WalkOptions o;
  o.style.speed_mps = 3.0;
  o.style.cadence_steps_per_min = 40;  // a 9 m stride
  ASSERT_TRUE(o.IsValid(nullptr));
  Expected<Motion> m = SynthesizeWalk(o);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("reach"), std::string::npos) << m.error();
  EXPECT_NE(m.error().find("style.speed_mps"), std::string::npos) << m.error();
  EXPECT_FALSE(PelvisBaseHeight(o).ok());
}

TEST(ProceduralWalkerTest, RejectsAnUnknownStyleName) {
  Expected<WalkStyle> s = WalkStyleByName("moonwalk");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("moonwalk"), std::string::npos) << s.error();
  EXPECT_NE(s.error().find("normal"), std::string::npos) << s.error();
}

// 2. Presets and skeleton.
TEST(ProceduralWalkerTest, EveryPresetSynthesisesOnThe21JointSkeleton) {
  const std::vector<std::string> names = WalkStyleNames();
  for (const char* required : {"normal", "brisk", "tired", "proud"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
  ASSERT_EQ(Walks().size(), names.size());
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
  EXPECT_NEAR(X[static_cast<size_t>(sk.FindJoint("LeftUpLeg"))].translation().y(), 0.530 * body.stature_m, 1e-12);
  for (const char* foot : {"LeftFoot", "RightFoot"}) {
    const Eigen::Isometry3d& X_F = X[static_cast<size_t>(sk.FindJoint(foot))];
    for (const Eigen::Vector3d& p : WalkerSolePoints(body)) EXPECT_NEAR((X_F * p).y(), 0.0, 1e-12) << foot;
  }
  const Eigen::Vector3d top = X[static_cast<size_t>(sk.FindJoint("Head")) + 1].translation();  // Head's End Site
  EXPECT_NEAR(top.y(), body.stature_m, 1e-12);
}

// 3. Zero foot skate by construction.
TEST(ProceduralWalkerTest, PlantedFeetDoNotMove) {
  for (const Walk& w : Walks()) {
    SCOPED_TRACE(w.name);
    const Skeleton& sk = w.motion.skeleton;
    for (const Side side : kSides) {
      const std::string s = SideName(side);
      const int ankle = sk.FindJoint(s + "Foot"), toe = sk.FindJoint(s + "ToeBase"), tip = toe + 1;
      ASSERT_TRUE(sk.joint(tip).end_site);
      int stance_frames = 0, current = 0, first = -1;
      double max_move = 0.0;
      for (int f = 0; f < w.motion.clip.num_frames; ++f) {
        const double t = f * w.motion.clip.frame_time;
        int k = 0;
        bool at_event = false;
        const bool stance = InStance(w.options.style, side, t, &k, &at_event);
        if (!at_event) {
          EXPECT_EQ(stance, FootInStance(w.options.style, side, t)) << s << " t " << t;
        }
        if (!stance) continue;
        if (first < 0 || k != current) {  // a new stance: its first frame is the reference
          first = f;
          current = k;
        }
        ++stance_frames;
        for (const int j : {ankle, toe, tip}) {
          const Eigen::Vector3d move = w.X_WJ[static_cast<size_t>(f)][static_cast<size_t>(j)].translation() -
                                       w.X_WJ[static_cast<size_t>(first)][static_cast<size_t>(j)].translation();
          max_move = std::max(max_move, move.norm());
        }
      }
      EXPECT_GT(stance_frames, w.motion.clip.num_frames / 2) << s;
      EXPECT_LT(max_move, 1e-6) << s;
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

// 5. Feet and floor.
TEST(ProceduralWalkerTest, SolesAreOnTheFloorInStanceAndNeverBelowIt) {
  for (const Walk& w : Walks()) {
    SCOPED_TRACE(w.name);
    const Skeleton& sk = w.motion.skeleton;
    const std::array<Eigen::Vector3d, 4> sole = WalkerSolePoints(w.options.body);
    for (const Side side : kSides) {
      const std::string s = SideName(side);
      const int ankle = sk.FindJoint(s + "Foot"), tip = sk.FindJoint(s + "ToeBase") + 1;
      double lowest_swing = 1.0;
      for (int f = 0; f < w.motion.clip.num_frames; ++f) {
        const std::vector<Eigen::Isometry3d>& X = w.X_WJ[static_cast<size_t>(f)];
        const Eigen::Isometry3d& X_WF = X[static_cast<size_t>(ankle)];
        // The toe tip sole point is the ToeBase end site (the toes stay rigid).
        ASSERT_LT((X_WF * sole[3] - X[static_cast<size_t>(tip)].translation()).norm(), 1e-9);
        double lo = 1e9, hi = -1e9;
        for (const Eigen::Vector3d& p : sole) {
          lo = std::min(lo, (X_WF * p).z());
          hi = std::max(hi, (X_WF * p).z());
        }
        int k = 0;
        if (InStance(w.options.style, side, f * w.motion.clip.frame_time, &k)) {
          EXPECT_NEAR(lo, 0.0, 1e-3) << s << " frame " << f;
          EXPECT_NEAR(hi, 0.0, 1e-3) << s << " frame " << f << ": foot not flat";
        } else {
          lowest_swing = std::min(lowest_swing, lo);
        }
      }
      EXPECT_GT(lowest_swing, -1e-3) << s;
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
      const std::string s = SideName(side);
      const int hip = sk.FindJoint(s + "UpLeg"), ankle = sk.FindJoint(s + "Foot");
      const double leg = sk.joint(sk.FindJoint(s + "Leg")).offset.norm() + sk.joint(ankle).offset.norm();
      double max_error = 0.0, max_extension = 0.0;
      for (int f = 0; f < w.motion.clip.num_frames; ++f) {
        const std::vector<Eigen::Isometry3d>& X = w.X_WJ[static_cast<size_t>(f)];
        const Eigen::Vector3d p_WA = X[static_cast<size_t>(ankle)].translation();
        const Eigen::Vector3d planned = X_WS * PlannedAnkle(w.options, side, f * w.motion.clip.frame_time);
        max_error = std::max(max_error, (p_WA - planned).norm());
        max_extension = std::max(max_extension, (p_WA - X[static_cast<size_t>(hip)].translation()).norm() / leg);
      }
      EXPECT_LT(max_error, 1e-9) << s;
      EXPECT_LE(max_extension, 0.97 + 1e-4) << s;
      EXPECT_GT(max_extension, 0.96) << s << ": the pelvis should be as high as the reach allows";
    }
  }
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

}  // namespace
}  // namespace gaitspace::motion
