// The procedural walker: a kinematic walk generator with known ground truth (stride period,
// speed, foot contacts, zero foot skate). It is the project's embedded default data and the
// reference for tests.
//
// The walk is built in the BVH source frame of the walker skeleton (walker_skeleton.h: Y up,
// facing +Z, +X = the character's left), lengths in metres, time t in seconds from frame 0:
//  - Timing: stride period T = 120 / cadence. Right foot stance for phase t/T mod 1 in
//    [0, duty_factor) (right heel strike at t = kT), swing for the rest; the left foot is the
//    same half a stride later.
//  - Feet: the k-th right stance plants the ankle, foot flat with the sole on the floor y = 0,
//    at z = v (kT + duty T / 2), x = -step_width / 2 (left: half a stride later,
//    x = +step_width / 2), toes turned out by toe_out. In swing the ankle travels between
//    consecutive plants with a minimum-jerk profile, lifted by knee_lift sin^2(pi u), and the
//    foot pitches toe down after lift-off and toe up before landing (flat at both ends).
//  - Pelvis (Hips): z = v t exactly; sway toward the stance foot, bounce (highest at
//    mid-stance), yaw, roll and a constant forward tilt. Its base height is chosen so that
//    no leg ever reaches beyond 97% of thigh + shank (PelvisBaseHeight), so the analytic
//    two-link leg IK never clamps and planted feet stay exactly planted.
//  - Trunk leans forward and counter-rotates against the pelvis, the head keeps its world
//    orientation along the heading, arms hang and swing opposite to the same-side leg.
// Every channel but the Hips Zposition is periodic with period T; rotation channels are
// unwrapped over time.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "gaitspace/expected.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/walker_skeleton.h"

namespace gaitspace::motion {

enum class Side { kLeft, kRight };

// How the walker walks. SI units except the angles, which are degrees (they are typed by
// people on the command line). Ranges are checked by IsValid.
struct WalkStyle {
  double speed_mps = 1.3;              // forward speed, m/s, in [0.1, 3]
  double cadence_steps_per_min = 110;  // steps (half strides) per minute, in [40, 200]
  double step_width_m = 0.12;          // lateral distance between the ankles, m, in [0, 0.5]
  double duty_factor = 0.62;           // stance fraction of a stride, in [0.51, 0.85] (walking
                                       // has double support, so > 0.5)
  double trunk_lean_deg = 4;           // forward lean of the chest from vertical, deg, in [-20, 45]
  double knee_lift_m = 0.06;           // swing foot clearance: peak ankle lift, m, in [0.005, 0.3]
  double foot_pitch_deg = 10;          // swing foot pitch (toe down after lift-off, toe up before
                                       // landing), deg, in [0, 45]; reduced where the clearance
                                       // would not keep the toe or heel above the floor
  double arm_swing_deg = 20;           // arm swing amplitude about the lateral axis, deg, in [0, 60]
  double elbow_flex_deg = 15;          // mean elbow flexion, deg, in [0, 120]; a forward-swinging
                                       // arm bends up to 40% more, a backward one 40% less
  double bounce_m = 0.02;              // vertical pelvis bounce amplitude (twice per stride,
                                       // highest at mid-stance), m, in [0, 0.1]
  double hip_sway_m = 0.025;           // lateral pelvis sway amplitude toward the stance foot, m,
                                       // in [0, 0.15]
  double pelvis_yaw_deg = 5;           // pelvis rotation amplitude (the stepping leg's hip forward),
                                       // deg, in [0, 30]
  double pelvis_roll_deg = 3;          // pelvic obliquity amplitude (swing-side hip drops), deg,
                                       // in [0, 20]
  double pelvis_tilt_deg = 2;          // constant forward pelvis tilt, deg, in [-20, 30]
  double chest_yaw_deg = 4;            // chest counter-rotation amplitude against the pelvis, deg,
                                       // in [0, 30]
  double toe_out_deg = 5;              // each foot turned outward from the heading, deg, in [-20, 30]

  // False (with a message naming the field and its range) when a field is out of range.
  bool IsValid(std::string* error) const;
};

// Preset styles for `gaitspace synth --style NAME`: normal, brisk, slow, tired, proud.
std::vector<std::string> WalkStyleNames();
// The preset named `name` (one of WalkStyleNames()), else an error listing the names.
Expected<WalkStyle> WalkStyleByName(std::string_view name);

struct WalkOptions {
  WalkStyle style;
  WalkerDimensions body;
  double fps = 60;  // frames per second, in [1, 1000]
  int cycles = 4;   // whole strides in the clip, in [1, 1000]; the clip has
                    // round(cycles T fps) + 1 frames (at most 1,000,000)

  // False (with a message naming the field, e.g. "style.speed_mps = ...") when out of range.
  bool IsValid(std::string* error) const;
};

// Ground truth. Stride period T = 120 / cadence, s.
double StridePeriod(const WalkStyle& style);
// Stride length = speed T, m.
double StrideLength(const WalkStyle& style);
// Whether the foot on `side` is planted at time t (s): the stance of `side` starts at
// t = kT (right) or (k + 1/2) T (left) and lasts duty_factor T.
bool FootInStance(const WalkStyle& style, Side side, double t);
// The planned ankle joint position at time t in the source frame (metres, Y up, +Z forward);
// the synthesised walk reaches it exactly (world position = X_WS() * this).
Eigen::Vector3d PlannedAnkle(const WalkOptions& options, Side side, double t);
// Hips height about which the pelvis bounces (m above the floor): the highest that keeps both
// legs within 97% of thigh + shank over the whole cycle (sampled numerically). An error when
// options are invalid or a planted foot is out of the leg's reach (the step is too long).
Expected<double> PelvisBaseHeight(const WalkOptions& options);

// The walk as a Motion on MakeWalkerSkeleton(options.body): offsets and position channels in
// metres, rotations in radians, source conventions cm and Y up (so WriteMotion writes a
// typical cm/Y-up BVH), frame_time = 1 / fps. An error naming the field for invalid options.
Expected<Motion> SynthesizeWalk(const WalkOptions& options);

}  // namespace gaitspace::motion
