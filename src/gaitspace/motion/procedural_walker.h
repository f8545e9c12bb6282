// The procedural walker: a kinematic walk generator with known ground truth (stride period,
// speed, foot contacts and phases, zero foot skate). It is the project's embedded default
// data and the reference for tests.
//
// The walk is built in the BVH source frame of the walker skeleton (walker_skeleton.h: Y up,
// facing +Z, +X = the character's left), lengths in metres, time t in seconds from frame 0:
//  - Timing: stride period T = 120 / cadence. Right foot stance for phase t/T mod 1 in
//    [0, duty_factor) (right heel strike at t = kT), swing for the rest; the left foot is the
//    same half a stride later.
//  - Stance: Perry's three rockers (Perry & Burnfield, "Gait Analysis", 2nd ed. 2010). The
//    k-th right stance has a flat-foot pose: sole on the floor y = 0, ankle at
//    z = v (kT + 0.44 duty T) (the hips pass over it 44% into the stance),
//    x = -step_width / 2 (left: half a stride later, x = +step_width / 2), toes turned out by
//    toe_out. Heel rocker (the first 16% of the stance, ~10% of the stride): the foot lands
//    toe up by heel_strike on its heel point and rolls down about it to flat. Ankle rocker:
//    the foot stays flat while the leg rolls over the ankle, until heel-off
//    (heel_off_fraction of the stance). Forefoot rocker, from heel-off to toe-off: the heel
//    rises as the foot rolls about the toe joint (on the sole line under the ball) up to
//    toe_off, while the toes (ToeBase) stay flat and fixed on the floor, so the ToeBase joint
//    bends by minus the foot's pitch. The pivots (PlannedContacts) stay exactly where they
//    are; a sole point rolling onto or off the floor about a pivot r away moves horizontally
//    only by h^2 / 2r while h above the floor (< 2.6 um while under 1 mm, at 1.75 m stature).
//    The foot lands and leaves the floor still rotating (pitch rates capped at 8 rad/s).
//  - Swing: the ankle and the foot pitch follow cubic Hermite curves from the toe-off pose and
//    velocity to the heel-strike ones (positions and velocities are continuous throughout),
//    so the heel lands exactly on its planned point. The ankle is lifted by
//    knee_lift sin^2(pi u) on top (u: 0 at toe-off, 1 at heel strike), raised automatically
//    if a sole point would otherwise dip below the floor; the foot pitches up to 25 deg more
//    toe down in mid-swing, following the shank; the toes straighten by heel strike.
//  - Pelvis (Hips): z = v t exactly; sway toward the stance foot, bounce (highest 43% into each
//    stance, lowest in double support), yaw, roll and a constant forward tilt. A run's pelvis
//    instead falls freely in flight and is pushed up by a half-sine floor force in stance
//    (lowest in mid-stance), the force averaging the body weight over a step. Its base height
//    h0 is the highest at which no leg ever reaches beyond 99% of thigh + shank
//    (PelvisBaseHeight, sampled), so the analytic two-link leg IK never clamps, the planned
//    foot poses are reached exactly, and the stance knee stays near-straight in mid-stance
//    (normal preset: pelvis ~96% of standing hip height, 4.8 cm peak-to-peak, knee <= 23 deg in
//    mid-stance, ~65 deg at the swing peak).
//  - Trunk leans forward and counter-rotates against the pelvis, the head keeps its world
//    orientation along the heading, arms hang and swing opposite to the same-side leg.
// Every channel but the Hips Zposition is periodic with period T; rotation channels are
// unwrapped over time.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/walker_skeleton.h"

namespace gaitspace::motion {

enum class Side { kLeft, kRight };

// Where a foot is in its gait cycle (Perry's rockers).
enum class FootPhase {
  kHeelRocker,      // from heel strike: the foot rolls down about the heel to flat
  kFootFlat,        // the foot is flat on the floor (ankle rocker)
  kForefootRocker,  // from heel-off: the heel rises about the toe joint, the toes stay flat
  kSwing,           // from toe-off to the next heel strike
};

// How the walker walks. SI units except the angles, which are degrees (they are typed by
// people on the command line). Ranges are checked by IsValid.
struct WalkStyle {
  double speed_mps = 1.3;              // forward speed, m/s, in [0.1, 6]
  double cadence_steps_per_min = 110;  // steps (half strides) per minute, in [40, 200]
  double step_width_m = 0.12;          // lateral distance between the ankles, m, in [0, 0.5]
  double duty_factor = 0.62;           // stance fraction of a stride, in [0.2, 0.85]: > 0.5 is a
                                       // walk (double support), < 0.5 a run (flight, IsRun)
  double trunk_lean_deg = 4;           // forward lean of the chest from vertical, deg, in [-20, 45]
  double knee_lift_m = 0.05;           // swing foot clearance: peak ankle lift over the swing's
                                       // toe-off-to-heel-strike curve, m, in [0.005, 0.3]
  double heel_strike_deg = 27;         // foot pitch toe up at heel strike (heel rocker), deg, in
                                       // [0, 30]
  double heel_off_fraction = 0.5;      // heel rise (heel-off) as a fraction of the stance, in
                                       // [0.3, 0.9] (Perry: ~31% of the stride, half the stance)
  double toe_off_deg = 40;             // foot pitch toe down at toe-off (forefoot rocker), deg, in
                                       // [0, 50]
  double arm_swing_deg = 20;           // arm swing amplitude about the lateral axis, deg, in [0, 60]
  double elbow_flex_deg = 15;          // mean elbow flexion, deg, in [0, 120]; a forward-swinging
                                       // arm bends up to 40% more, a backward one 40% less
  double bounce_m = 0.024;             // vertical pelvis bounce amplitude (twice per stride,
                                       // highest in mid-stance), m, in [0, 0.1]; unused by a
                                       // run, whose height follows from its timing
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

// Preset walks for `gaitspace synth --style NAME` (and the demo's gait set): normal, brisk,
// slow, tired, proud.
std::vector<std::string> WalkStyleNames();
// Preset runs (IsRun), also for `synth --style`: jog, run.
std::vector<std::string> RunStyleNames();
// The preset named `name` (one of WalkStyleNames() or RunStyleNames()), else an error listing
// the names.
Expected<WalkStyle> WalkStyleByName(std::string_view name);
// A run: duty factor < 0.5, so each step ends in a flight phase with both feet off the floor.
bool IsRun(const WalkStyle& style);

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
// Whether the foot on `side` is on the floor at time t (s): the stance of `side` starts at
// t = kT (right) or (k + 1/2) T (left) and lasts duty_factor T.
bool FootInStance(const WalkStyle& style, Side side, double t);
// The phase of the foot on `side` at time t (FootInStance is "not kSwing"): heel rocker for the
// first 16% of the stance, foot flat until heel_off_fraction of it, then forefoot rocker.
FootPhase FootPhaseAt(const WalkStyle& style, Side side, double t);
// The planned ankle (Foot joint) position at time t in the source frame (metres, Y up, +Z
// forward), rockers included; the synthesised walk reaches it exactly (world position =
// X_WS() * this).
Eigen::Vector3d PlannedAnkle(const WalkOptions& options, Side side, double t);
// A sole point held on the floor.
struct SoleContact {
  int sole = 0;              // index into WalkerSolePoints()
  Eigen::Vector3d position;  // source frame, m, on the floor (y = 0)
};
// The sole points the foot on `side` holds fixed on the floor at time t: the heel in the heel
// rocker, all four with the foot flat, the balls and the toe tip in the forefoot rocker, none
// in swing. Within a stance each stays exactly where it is; the synthesised sole points
// coincide with them.
std::vector<SoleContact> PlannedContacts(const WalkOptions& options, Side side, double t);
// Hips height about which the pelvis bounces (m above the floor): the highest that keeps both
// legs within 99% of thigh + shank over the whole cycle (sampled numerically). An error when
// options are invalid or a foot is out of the leg's reach (the step is too long).
Expected<double> PelvisBaseHeight(const WalkOptions& options);

// The walk as a Motion on MakeWalkerSkeleton(options.body): offsets and position channels in
// metres, rotations in radians, source conventions cm and Y up (so WriteMotion writes a
// typical cm/Y-up BVH), frame_time = 1 / fps. An error naming the field for invalid options.
Expected<Motion> SynthesizeWalk(const WalkOptions& options);

}  // namespace gaitspace::motion
