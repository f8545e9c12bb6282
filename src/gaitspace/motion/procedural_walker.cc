#include "gaitspace/motion/procedural_walker.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <span>
#include <utility>

#include <Eigen/Geometry>

#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::motion {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
constexpr EulerOrder kZXY = {2, 0, 1};  // every walker joint's CHANNELS order
// No leg ever reaches beyond this fraction of thigh + shank (knee flexion >= 16 deg), so the
// IK never clamps.
constexpr double kMaxLegExtension = 0.99;
constexpr int kReachSamplesPerStride = 2000;
// The heel rocker takes this fraction of the stance: foot flat at ~10% of the stride, as in
// Perry's loading response (Perry & Burnfield, "Gait Analysis", 2nd ed. 2010: 0-10%).
constexpr double kHeelRocker = 0.16;
// The hips pass over the flat foot's ankle this far into the stance, and the pelvis is
// highest this far into the stance. Both were tuned for the normal preset: they keep the
// stance knee straightest over Perry's mid-stance under the reach limit.
constexpr double kMidStance = 0.44;
constexpr double kPelvisPeak = 0.43;
// The heel rocker starts at foot pitch rate kStrikeRate heel_strike / its duration and the
// forefoot rocker ends at kOffRate toe_off / its duration, neither above kMaxFootRate (rad/s):
// the foot lands and leaves the floor rotating, which keeps the swing leg's reach short just
// before heel strike and just after toe-off.
constexpr double kStrikeRate = 1.0;
constexpr double kOffRate = 2.0;
constexpr double kMaxFootRate = 8.0;
// In mid-swing the foot pitches toe down by up to this much more than the interpolation from
// toe-off to heel strike, so that it follows the swinging shank with the ankle near neutral
// (as in real swing) instead of hooking up early.
constexpr double kSwingToeDownDeg = 25.0;
constexpr double kBumpPeak = 0.03456;  // max of u^3 (1 - u)^2, at u = 0.6
// Swing samples for the floor-clearance check (MakeFootTiming).
constexpr int kSwingSamples = 400;
// Upper arms hang this far down from the T-pose (not quite 90: arms clear the hips).
constexpr double kArmHangDeg = 80.0;
// A forward-swinging arm bends the elbow by up to this fraction more, a backward one less.
constexpr double kElbowSwingGain = 0.4;
constexpr int kMaxFrames = 1000000;
constexpr double kGravity = 9.81;  // m/s^2, a run's flight
// A run's centre-of-mass correction: stride samples, Fourier harmonics kept, fixed-point passes.
constexpr int kCorrectionSamples = 240;
constexpr int kCorrectionHarmonics = 48;
constexpr int kCorrectionIterations = 6;

struct Range {
  const char* name;
  double value, lo, hi;
  const char* unit;
};

// True when every value is in its closed range (NaN is not); else names the first culprit.
bool CheckRanges(std::initializer_list<Range> ranges, const char* prefix, std::string* error) {
  for (const Range& r : ranges) {
    if (r.value >= r.lo && r.value <= r.hi) continue;
    if (error) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s%s = %g is outside [%g, %g]%s%s", prefix, r.name, r.value, r.lo, r.hi,
                    *r.unit ? " " : "", r.unit);
      *error = buf;
    }
    return false;
  }
  return true;
}

Eigen::Matrix3d Rx(double a) { return AxisRotation(0, a); }
Eigen::Matrix3d Ry(double a) { return AxisRotation(1, a); }
Eigen::Matrix3d Rz(double a) { return AxisRotation(2, a); }

int NumFrames(const WalkOptions& o) {
  return static_cast<int>(std::lround(o.cycles * StridePeriod(o.style) * o.fps)) + 1;
}

// Which stance of `side` time t belongs to: index k and time since that stance's heel strike.
void StanceClock(const WalkStyle& s, Side side, double t, double* k, double* since_strike, double* strike) {
  const double T = StridePeriod(s);
  const double first = side == Side::kLeft ? 0.5 * T : 0.0;  // heel strike of stance 0
  // A time computed as a strike time is that strike's, whatever the rounding of t / T.
  *k = std::floor((t - first) / T + 1e-9);
  *strike = first + *k * T;
  *since_strike = t - *strike;
}

// Cubic Hermite interpolation on u in [0, 1] from x0 with derivative (per unit u) v0 to x1, v1.
template <typename T>
T Hermite(const T& x0, const T& v0, const T& x1, const T& v1, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * x0 + (u3 - 2 * u2 + u) * v0 + (-2 * u3 + 3 * u2) * x1 + (u3 - u2) * v1;
}

// The foot's timing and rocker speeds, the same for every stride and both feet.
struct FootTiming {
  // Foot flat, heel-off, toe-off and the next heel strike, s after heel strike.
  double flat = 0, heel_off = 0, toe_off = 0, stride = 0;
  // Foot pitch at heel strike (< 0, toe up) and at toe-off, rad, and its rates there, rad/s.
  double strike_pitch = 0, off_pitch = 0, strike_rate = 0, off_rate = 0;
  double lift = 0;  // swing lift amplitude, m (knee_lift or more)
};

FootPhase PhaseAt(const FootTiming& ft, double since_strike) {
  if (since_strike >= ft.toe_off) return FootPhase::kSwing;
  if (since_strike >= ft.heel_off) return FootPhase::kForefootRocker;
  if (since_strike >= ft.flat) return FootPhase::kFootFlat;
  return FootPhase::kHeelRocker;
}

// The foot's pivots in the Foot frame: the heel (heel rocker) and the toe joint, which lies on
// the sole line (forefoot rocker).
struct FootPivots {
  Eigen::Vector3d heel, toe_joint;
};

FootPivots MakeFootPivots(const WalkerFoot& f) {
  return {{0, -f.ankle_height_m, -f.heel_back_m}, {0, f.toe_joint_height_m - f.ankle_height_m, f.toe_joint_forward_m}};
}

struct FootPlan {
  Eigen::Vector3d ankle;  // source frame, m
  double yaw = 0;         // toe-out, rad (positive turns the toes toward +X)
  double pitch = 0;       // foot (heel to toe joint) pitch, rad, positive = toe down
  double toe_bend = 0;    // ToeBase rotation about its X relative to the foot, rad
  FootPhase phase = FootPhase::kFootFlat;
  Eigen::Vector3d flat_ankle;                                // the stance's ankle with the foot flat
  Eigen::Vector3d ankle_velocity = Eigen::Vector3d::Zero();  // m/s
  double pitch_rate = 0;                                     // rad/s
};

// Stance k of `side` at tau s after its heel strike, tau in [0, toe-off].
FootPlan PlanStance(const WalkOptions& o, const WalkerFoot& foot, const FootTiming& ft, Side side, double k,
                    double tau) {
  const WalkStyle& s = o.style;
  const double strike = (side == Side::kLeft ? 0.5 : 0.0) * ft.stride + k * ft.stride;
  const double sign = side == Side::kLeft ? 1.0 : -1.0;
  FootPlan p;
  p.flat_ankle = {sign * 0.5 * s.step_width_m, foot.ankle_height_m, s.speed_mps * (strike + kMidStance * ft.toe_off)};
  p.ankle = p.flat_ankle;
  p.yaw = sign * s.toe_out_deg * kDegToRad;
  p.phase = tau < ft.toe_off ? PhaseAt(ft, tau) : FootPhase::kForefootRocker;  // toe-off: its end
  const Eigen::Matrix3d R_yaw = Ry(p.yaw);
  const FootPivots pivot = MakeFootPivots(foot);
  // The foot rotating about a pivot that stays on the floor, and what that makes of the ankle
  // (d/dp Rx(p) r = Rx(p + pi/2) r for r in the YZ plane).
  auto roll_about = [&](const Eigen::Vector3d& pivot_F, double pitch, double rate) {
    p.pitch = pitch;
    p.pitch_rate = rate;
    p.ankle = p.flat_ankle + R_yaw * (pivot_F - Rx(pitch) * pivot_F);
    p.ankle_velocity = -R_yaw * Rx(pitch + 0.5 * kPi) * pivot_F * rate;
  };
  if (p.phase == FootPhase::kHeelRocker) {
    // Heel rocker: lands toe up on the heel and rolls down about it to flat. pitch =
    // strike_pitch (1 - w)^3 (1 + a w), w from 0 (heel strike) to 1 (foot flat): the rate
    // starts at strike_rate and ends at zero with zero acceleration.
    const double D = ft.flat, w = tau / D, m = 1.0 - w, top = ft.strike_pitch;
    const double a = top < 0 ? 3.0 + ft.strike_rate * D / top : 3.0;  // in [2, 3]
    roll_about(pivot.heel, top * m * m * m * (1.0 + a * w), -top * m * m * (3.0 * (1.0 + a * w) - a * m) / D);
  } else if (p.phase == FootPhase::kForefootRocker) {
    // Forefoot rocker: the heel rises about the toe joint; the toes stay flat on the floor.
    // pitch = off_pitch w^3 ((4 - c) + (c - 3) w), w from 0 (heel-off) to 1 (toe-off): it
    // starts with zero rate and acceleration, and the foot leaves the floor still rolling, at
    // off_rate (c = off_rate duration / off_pitch, in [0, 2]).
    const double D = ft.toe_off - ft.heel_off, w = std::min(1.0, (tau - ft.heel_off) / D), top = ft.off_pitch;
    const double c = top > 0 ? ft.off_rate * D / top : 0.0;
    roll_about(pivot.toe_joint, top * w * w * w * ((4 - c) + (c - 3) * w),
               top * w * w * (3 * (4 - c) + 4 * (c - 3) * w) / D);
    p.toe_bend = -p.pitch;
  }
  return p;
}

// The swing from stance k's toe-off (`off`) to stance k + 1's heel strike (`on`), u in [0, 1].
// The ankle and the foot pitch follow cubic Hermite curves that continue the toe-off motion
// (position and velocity) and meet the heel strike's; on top, the ankle is lifted by
// lift sin^2(pi u) and the foot pitched toe down by the mid-swing bump. The toes straighten
// from their toe-off bend to rest, at rest by heel strike.
FootPlan PlanSwing(const FootTiming& ft, const FootPlan& off, const FootPlan& on, double u) {
  const double D = ft.stride - ft.toe_off, sn = std::sin(kPi * u);
  FootPlan p = on;
  p.phase = FootPhase::kSwing;
  p.ankle = Hermite<Eigen::Vector3d>(off.ankle, D * off.ankle_velocity, on.ankle, D * on.ankle_velocity, u);
  p.ankle.y() += ft.lift * sn * sn;
  p.pitch = Hermite<double>(off.pitch, D * off.pitch_rate, on.pitch, D * on.pitch_rate, u);
  const double m = 1.0 - u;  // the bump u^3 (1 - u)^2 keeps the end values and rates
  p.pitch += kSwingToeDownDeg * kDegToRad * u * u * u * m * m / kBumpPeak;
  p.toe_bend = Hermite<double>(off.toe_bend, -D * off.pitch_rate, 0.0, 0.0, u);
  return p;
}

// Height of the lowest sole point relative to the ankle (m) for a foot with this pitch and toe
// bend (the toe-out yaw does not change heights). y' = y cos a - z sin a is the height of
// (y, z) in a frame pitched by a.
double LowestSole(const std::array<WalkerSolePoint, 4>& soles, const Eigen::Vector3d& toe_joint, double pitch,
                  double toe_bend) {
  auto height = [](const Eigen::Vector3d& p, double a) { return p.y() * std::cos(a) - p.z() * std::sin(a); };
  double lowest = std::numeric_limits<double>::infinity();
  for (const WalkerSolePoint& sole : soles) {
    lowest = std::min(lowest, sole.segment == FootSegment::kFoot
                                  ? height(sole.position, pitch)
                                  : height(toe_joint, pitch) + height(sole.position, pitch + toe_bend));
  }
  return lowest;
}

// The timing and rates of `s`, with lift = knee_lift (the sole may dip below the floor).
FootTiming MakeFootTiming(const WalkStyle& s) {
  FootTiming ft;
  ft.stride = StridePeriod(s);
  ft.toe_off = s.duty_factor * ft.stride;
  ft.flat = kHeelRocker * ft.toe_off;
  ft.heel_off = s.heel_off_fraction * ft.toe_off;
  ft.strike_pitch = -s.heel_strike_deg * kDegToRad;
  ft.off_pitch = s.toe_off_deg * kDegToRad;
  // The hand-off rates, capped so that the swing's cubic pitch curve overshoots the toe-off
  // and heel-strike pitches by at most ~12% of its pitch change.
  const double swing = ft.stride - ft.toe_off;
  const double cap = std::min(kMaxFootRate, 2.0 * (ft.off_pitch - ft.strike_pitch) / swing);
  ft.strike_rate = std::min(kStrikeRate * -ft.strike_pitch / ft.flat, cap);
  ft.off_rate = std::min(kOffRate * ft.off_pitch / (ft.toe_off - ft.heel_off), cap);
  ft.lift = s.knee_lift_m;
  return ft;
}

FootTiming MakeFootTiming(const WalkOptions& o) {
  const WalkStyle& s = o.style;
  FootTiming ft = MakeFootTiming(s);
  // The lift: knee_lift, raised just enough that no sole point dips below the floor (sampled
  // over the swing; heights depend on neither the side nor the stride).
  ft.lift = 0.0;
  const WalkerFoot foot = MakeWalkerFoot(o.body);
  const Eigen::Vector3d toe_joint = MakeFootPivots(foot).toe_joint;
  const std::array<WalkerSolePoint, 4> soles = WalkerSolePoints(o.body);
  const FootPlan off = PlanStance(o, foot, ft, Side::kRight, 0, ft.toe_off);
  const FootPlan on = PlanStance(o, foot, ft, Side::kRight, 1, 0.0);
  double extra = 0.0;
  for (int n = 1; n < kSwingSamples; ++n) {
    const double u = static_cast<double>(n) / kSwingSamples, sn = std::sin(kPi * u);
    const FootPlan p = PlanSwing(ft, off, on, u);
    const double low = p.ankle.y() + LowestSole(soles, toe_joint, p.pitch, p.toe_bend) + s.knee_lift_m * sn * sn;
    if (low < 0) extra = std::max(extra, -low / (sn * sn));
  }
  ft.lift = s.knee_lift_m + extra;
  return ft;
}

FootPlan PlanFoot(const WalkOptions& o, const FootTiming& ft, Side side, double t) {
  const WalkerFoot foot = MakeWalkerFoot(o.body);
  double k, tau, strike;
  StanceClock(o.style, side, t, &k, &tau, &strike);
  if (tau < ft.toe_off) return PlanStance(o, foot, ft, side, k, tau);
  const double u = std::clamp((tau - ft.toe_off) / (ft.stride - ft.toe_off), 0.0, 1.0);
  return PlanSwing(ft, PlanStance(o, foot, ft, side, k, ft.toe_off), PlanStance(o, foot, ft, side, k + 1, 0.0), u);
}

struct PelvisPlan {
  Eigen::Vector3d position;  // source frame, m
  Eigen::Matrix3d rotation;
  double yaw = 0, tilt = 0;  // rad
};

// A run's pelvis height above its height at touchdown, t s after a right heel strike (m).
// Each step (T / 2) has a stance of s = duty T and a flight of f = T / 2 - s. In flight the
// pelvis falls freely; in stance the floor pushes with a half sine whose mean over the step
// is the body weight, so the vertical acceleration is a = (pi A / s) sin(pi tau / s) - g with
// A = g T / 4. Integrated from the touchdown velocity -g f / 2, the height is back at its
// touchdown value at takeoff (+g f / 2 up) and again at the next touchdown: periodic, with
// continuous velocity and acceleration (a = -g at both ends of the stance).
double RunBounce(const WalkStyle& s, double t) {
  const double half = 0.5 * StridePeriod(s), stance = s.duty_factor * StridePeriod(s), flight = half - stance;
  const double tau = t - std::floor(t / half) * half, A = kGravity * half / 2.0;
  if (tau < stance) {
    return -0.5 * kGravity * flight * tau + A * (tau - stance / kPi * std::sin(kPi * tau / stance)) -
           0.5 * kGravity * tau * tau;
  }
  const double up = tau - stance;
  return 0.5 * kGravity * flight * up - 0.5 * kGravity * up * up;
}

// A run's pelvis offset (source frame) as a function of time: periodic with the stride, a
// Fourier series so that it is smooth to any derivative. Empty (zero) for a walk.
struct PelvisCorrection {
  double period = 0;
  std::vector<Eigen::Vector3d> cosines, sines;  // harmonic h of the stride frequency, h = 0..
  Eigen::Vector3d At(double t) const {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (size_t h = 0; h < cosines.size(); ++h) {
      const double a = 2.0 * kPi * static_cast<double>(h) * t / period;
      x += cosines[h] * std::cos(a) + sines[h] * std::sin(a);
    }
    return x;
  }
};

// The pelvis at time t with base height h0, offset by `correction` when there is one.
PelvisPlan PlanPelvis(const WalkStyle& s, double h0, double t, const PelvisCorrection* correction = nullptr) {
  const double T = StridePeriod(s), w = 2.0 * kPi / T;
  const double since_mid = t - kPelvisPeak * s.duty_factor * T;  // right mid-stance
  const double c1 = std::cos(w * since_mid), c2 = std::cos(2.0 * w * since_mid);
  const double height = IsRun(s) ? RunBounce(s, t) : s.bounce_m * c2;
  PelvisPlan p;
  p.position = {-s.hip_sway_m * c1, h0 + height, s.speed_mps * t};
  if (correction && !correction->cosines.empty()) p.position += correction->At(t);
  // Right hip forward at right heel strike (positive yaw turns +Z toward +X, the left).
  p.yaw = s.pelvis_yaw_deg * kDegToRad * std::cos(w * t);
  p.tilt = s.pelvis_tilt_deg * kDegToRad;
  // The swing side drops: negative roll lowers +X (the left hip) during right stance.
  const double roll = -s.pelvis_roll_deg * kDegToRad * c1;
  p.rotation = Ry(p.yaw) * Rx(p.tilt) * Rz(roll);
  return p;
}

// Joint indices of the walker skeleton; [0] left, [1] right.
struct Rig {
  int hips, spine, chest, neck, head;
  std::array<int, 2> arm, forearm, upleg, leg, foot, toe;
};

Rig MakeRig(const Skeleton& sk) {
  auto find = [&sk](const std::string& name) {
    const int i = sk.FindJoint(name);
    assert(i >= 0);
    return i;
  };
  Rig r{find("Hips"), find("Spine"), find("Spine1"), find("Neck"), find("Head"), {}, {}, {}, {}, {}, {}};
  for (size_t i = 0; i < 2; ++i) {
    const std::string s = i == 0 ? "Left" : "Right";
    r.arm[i] = find(s + "Arm");
    r.forearm[i] = find(s + "ForeArm");
    r.upleg[i] = find(s + "UpLeg");
    r.leg[i] = find(s + "Leg");
    r.foot[i] = find(s + "Foot");
    r.toe[i] = find(s + "ToeBase");
  }
  return r;
}

// Writes the ZXY Euler angles of R_local into joint j's rotation channels and returns the
// rotation forward kinematics rebuilds from them (children are solved against that one, so
// rounding never accumulates down a chain).
Eigen::Matrix3d WriteRotation(const Joint& j, const Eigen::Matrix3d& R_local, std::span<double> row) {
  const Eigen::Vector3d a = MatrixToEuler(R_local, kZXY);
  const size_t c = static_cast<size_t>(j.first_channel) + (j.channels.size() - 3);  // after positions
  for (size_t k = 0; k < 3; ++k) row[c + k] = a[static_cast<Eigen::Index>(k)];
  return EulerToMatrix(kZXY, a);
}

// One frame of channel values at time t. row: (num_channels), zero-filled by the caller.
void PoseAt(const WalkOptions& o, const FootTiming& ft, const Skeleton& sk, const Rig& rig, double h0, double t,
            std::span<double> row, const PelvisCorrection* correction) {
  const WalkStyle& s = o.style;
  const double wt = 2.0 * kPi * t / StridePeriod(s);

  const PelvisPlan pelvis = PlanPelvis(s, h0, t, correction);
  const Joint& hips = sk.joint(rig.hips);
  for (size_t k = 0; k < 3; ++k)
    row[static_cast<size_t>(hips.first_channel) + k] = pelvis.position[static_cast<Eigen::Index>(k)];
  const Eigen::Matrix3d R_P = WriteRotation(hips, pelvis.rotation, row);

  // Trunk: the chest leans and counter-rotates against the pelvis, the spine goes halfway, and
  // both undo the pelvic roll; the neck goes halfway to a level head facing the heading.
  const double lean = s.trunk_lean_deg * kDegToRad;
  const double chest_yaw = -s.chest_yaw_deg * kDegToRad * std::cos(wt);
  const Eigen::Matrix3d R_S =
      R_P * WriteRotation(sk.joint(rig.spine),
                          R_P.transpose() * Ry(0.5 * (pelvis.yaw + chest_yaw)) * Rx(0.5 * (pelvis.tilt + lean)), row);
  const Eigen::Matrix3d R_C = R_S * WriteRotation(sk.joint(rig.chest), R_S.transpose() * Ry(chest_yaw) * Rx(lean), row);
  const Eigen::Matrix3d R_N =
      R_C * WriteRotation(sk.joint(rig.neck), R_C.transpose() * Ry(0.5 * chest_yaw) * Rx(0.5 * lean), row);
  WriteRotation(sk.joint(rig.head), R_N.transpose(), row);

  for (size_t i = 0; i < 2; ++i) {
    const bool left = i == 0;
    const double sign = left ? 1.0 : -1.0;  // +X is the left
    const Side side = left ? Side::kLeft : Side::kRight;

    // Arm: hangs from the T-pose, swings about the lateral axis against the same-side leg
    // (right arm back at right heel strike; positive X rotation swings a hanging arm back).
    // The swing is relative to gravity, not to the leaning chest; the shoulders stay at rest.
    const double forward = left ? std::cos(wt) : -std::cos(wt);  // +1 = fully forward
    const double swing = -forward * s.arm_swing_deg * kDegToRad;
    const Eigen::Matrix3d R_arm = Ry(chest_yaw) * Rx(swing) * Rz(-sign * kArmHangDeg * kDegToRad);
    WriteRotation(sk.joint(rig.arm[i]), R_C.transpose() * R_arm, row);
    // Elbow: a hinge about the hanging upper arm's Y; this sign brings the forearm forward.
    const double elbow = s.elbow_flex_deg * kDegToRad * (1.0 + kElbowSwingGain * forward);
    WriteRotation(sk.joint(rig.forearm[i]), Ry(-sign * elbow), row);

    // Leg: analytic two-link IK from the hip joint to the planned ankle, knee toward the
    // pelvis' forward direction.
    const Joint& upleg = sk.joint(rig.upleg[i]);
    const Joint& leg = sk.joint(rig.leg[i]);
    const double a = leg.offset.norm(), b = sk.joint(rig.foot[i]).offset.norm();
    const FootPlan foot = PlanFoot(o, ft, side, t);
    const Eigen::Vector3d H = pelvis.position + R_P * upleg.offset;
    const Eigen::Vector3d d = foot.ankle - H;
    const double dist = d.norm();
    const Eigen::Vector3d u = d / dist;
    const Eigen::Vector3d fwd = R_P.col(2);
    const Eigen::Vector3d bend = (fwd - fwd.dot(u) * u).normalized();
    const double x = (a * a - b * b + dist * dist) / (2.0 * dist);
    assert(dist < a + b);  // PelvisBaseHeight keeps every leg within kMaxLegExtension
    const Eigen::Vector3d K = H + x * u + std::sqrt(std::max(0.0, a * a - x * x)) * bend;
    // Thigh frame: Y up the bone, Z forward in the leg's plane, X = Y x Z the knee's hinge.
    const Eigen::Vector3d ty = (H - K).normalized();
    const Eigen::Vector3d tz = (bend - bend.dot(ty) * ty).normalized();
    Eigen::Matrix3d R_T_desired;
    R_T_desired << ty.cross(tz), ty, tz;
    const Eigen::Matrix3d R_T = R_P * WriteRotation(upleg, R_P.transpose() * R_T_desired, row);
    // Knee: a pure hinge about the thigh's X, written directly (ZXY Euler would flip its
    // branch beyond 90 deg). The shank direction is R_T Rx(q) (0,-1,0) = -cos q Y - sin q Z.
    const Eigen::Vector3d shank = (foot.ankle - (H + R_T * leg.offset)).normalized();
    const double knee = std::atan2(-shank.dot(R_T.col(2)), -shank.dot(R_T.col(1)));
    row[static_cast<size_t>(leg.first_channel) + 1] = knee;  // channels Z X Y
    const Eigen::Matrix3d R_shank = R_T * Rx(knee);
    // Ankle: the foot takes its planned world orientation; the toes bend about their joint.
    WriteRotation(sk.joint(rig.foot[i]), R_shank.transpose() * Ry(foot.yaw) * Rx(foot.pitch), row);
    WriteRotation(sk.joint(rig.toe[i]), Rx(foot.toe_bend), row);
  }
}

// The base height for `correction`: each sample bounds h0 by the height at which that leg is
// at full allowed reach; the motion is periodic, so one stride covers the whole walk.
Expected<double> BaseHeight(const WalkOptions& o, const FootTiming& ft, const Skeleton& sk, const Rig& rig,
                            const PelvisCorrection* correction) {
  const double reach = kMaxLegExtension * (sk.joint(rig.leg[0]).offset.norm() + sk.joint(rig.foot[0]).offset.norm());
  const double T = StridePeriod(o.style);
  double h0 = std::numeric_limits<double>::infinity();
  for (int n = 0; n < kReachSamplesPerStride; ++n) {
    const double t = T * n / kReachSamplesPerStride;
    const PelvisPlan pelvis = PlanPelvis(o.style, 0.0, t, correction);
    for (size_t i = 0; i < 2; ++i) {
      const Eigen::Vector3d H = pelvis.position + pelvis.rotation * sk.joint(rig.upleg[i]).offset;
      const Eigen::Vector3d d = PlanFoot(o, ft, i == 0 ? Side::kLeft : Side::kRight, t).ankle - H;
      const double horizontal2 = d.x() * d.x() + d.z() * d.z();
      if (horizontal2 >= reach * reach) {
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "walk style: a foot is out of the leg's reach (%.3f m from the hip horizontally, the leg "
                      "reaches %.3f m): lower style.speed_mps or style.duty_factor, raise "
                      "style.cadence_steps_per_min or body.stature_m",
                      std::sqrt(horizontal2), reach);
        return Error{buf};
      }
      h0 = std::min(h0, d.y() + std::sqrt(reach * reach - horizontal2));
    }
  }
  return h0;
}

// The walker's body as point masses at its bones' midpoints, with de Leva's (1996) male
// segment fractions (the humanoid builder's table, physics/segment_table.h; motion/ cannot
// use it): enough to put a run's centre of mass where the humanoid's will be.
struct MassPoint {
  int a = 0, b = 0;  // joints; the point is their midpoint
  double fraction = 0;
};

std::vector<MassPoint> MassPoints(const Skeleton& sk, const Rig& rig) {
  auto end_site = [&sk](int j) {  // the End Site below joint j
    for (int c : sk.Children(j)) {
      if (sk.joint(c).end_site) return c;
    }
    assert(false);
    return j;
  };
  std::vector<MassPoint> points = {{rig.hips, rig.spine, 0.1117},
                                   {rig.spine, rig.chest, 0.1633},
                                   {rig.chest, rig.neck, 0.1596},
                                   {rig.head, end_site(rig.head), 0.0694}};
  for (size_t i = 0; i < 2; ++i) {
    const int hand = sk.FindJoint(i == 0 ? "LeftHand" : "RightHand");
    assert(hand >= 0);
    points.push_back({rig.arm[i], rig.forearm[i], 0.0271});
    points.push_back({rig.forearm[i], hand, 0.0162});
    points.push_back({hand, end_site(hand), 0.0061});
    points.push_back({rig.upleg[i], rig.leg[i], 0.1416});
    points.push_back({rig.leg[i], rig.foot[i], 0.0433});
    points.push_back({rig.foot[i], rig.toe[i], 0.0137});
  }
  return points;
}

struct RunPlan {
  double h0 = 0;                  // pelvis base height, m
  PelvisCorrection correction;  // empty for a walk
};

// A walk's base height; a run's too, with the pelvis offset that makes the centre of mass of
// the mass points (not only the pelvis) fall freely in flight and follow the half-sine floor
// force in stance: the planned pelvis path is the centre of mass's (less its mean offset from
// the pelvis), and the offset the pose adds is taken back out. The legs' IK depends a little
// on the pelvis, so the offset is iterated to a fixed point (kCorrectionIterations).
Expected<RunPlan> PlanBody(const WalkOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) return Error{why};
  const Skeleton sk = MakeWalkerSkeleton(o.body);
  const Rig rig = MakeRig(sk);
  const FootTiming ft = MakeFootTiming(o);
  RunPlan plan;
  Expected<double> h0 = BaseHeight(o, ft, sk, rig, nullptr);
  if (!h0) return std::move(h0).take_error();
  plan.h0 = *h0;
  if (!IsRun(o.style)) return plan;
  const double T = StridePeriod(o.style);
  const std::vector<MassPoint> points = MassPoints(sk, rig);
  std::vector<double> row(static_cast<size_t>(sk.num_channels()));
  Eigen::Matrix3Xd p;
  std::vector<Eigen::Vector3d> offset(kCorrectionSamples);  // centre of mass from the pelvis
  plan.correction.period = T;
  for (int iteration = 0; iteration < kCorrectionIterations; ++iteration) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int k = 0; k < kCorrectionSamples; ++k) {
      std::fill(row.begin(), row.end(), 0.0);
      PoseAt(o, ft, sk, rig, plan.h0, T * k / kCorrectionSamples, row, &plan.correction);
      ComputeWorldPositions(sk, row, Eigen::Isometry3d::Identity(), &p);
      Eigen::Vector3d com = Eigen::Vector3d::Zero();
      for (const MassPoint& m : points) com += m.fraction * 0.5 * (p.col(m.a) + p.col(m.b));
      offset[static_cast<size_t>(k)] = com - p.col(rig.hips);
      mean += offset[static_cast<size_t>(k)] / kCorrectionSamples;
    }
    // The pelvis offset that cancels the centre of mass's own: height and travel (Y, Z); the
    // sideways sway is left as planned.
    PelvisCorrection next;
    next.period = T;
    next.cosines.assign(kCorrectionHarmonics + 1, Eigen::Vector3d::Zero());
    next.sines.assign(kCorrectionHarmonics + 1, Eigen::Vector3d::Zero());
    for (int k = 0; k < kCorrectionSamples; ++k) {
      Eigen::Vector3d target = mean - offset[static_cast<size_t>(k)];
      target.x() = 0.0;
      for (int h = 0; h <= kCorrectionHarmonics; ++h) {
        const double a = 2.0 * kPi * h * k / kCorrectionSamples, w = (h == 0 ? 1.0 : 2.0) / kCorrectionSamples;
        next.cosines[static_cast<size_t>(h)] += w * std::cos(a) * target;
        next.sines[static_cast<size_t>(h)] += w * std::sin(a) * target;
      }
    }
    plan.correction = std::move(next);
    h0 = BaseHeight(o, ft, sk, rig, &plan.correction);
    if (!h0) return std::move(h0).take_error();
    plan.h0 = *h0;
  }
  return plan;
}

}  // namespace

bool WalkStyle::IsValid(std::string* error) const {
  return CheckRanges({{"speed_mps", speed_mps, 0.1, 6.0, "m/s"},
                      {"cadence_steps_per_min", cadence_steps_per_min, 40, 200, "steps/min"},
                      {"step_width_m", step_width_m, 0.0, 0.5, "m"},
                      {"duty_factor", duty_factor, 0.2, 0.85, ""},
                      {"trunk_lean_deg", trunk_lean_deg, -20, 45, "deg"},
                      {"knee_lift_m", knee_lift_m, 0.005, 0.3, "m"},
                      {"heel_strike_deg", heel_strike_deg, 0, 30, "deg"},
                      {"heel_off_fraction", heel_off_fraction, 0.3, 0.9, ""},
                      {"toe_off_deg", toe_off_deg, 0, 50, "deg"},
                      {"arm_swing_deg", arm_swing_deg, 0, 60, "deg"},
                      {"elbow_flex_deg", elbow_flex_deg, 0, 120, "deg"},
                      {"bounce_m", bounce_m, 0.0, 0.1, "m"},
                      {"hip_sway_m", hip_sway_m, 0.0, 0.15, "m"},
                      {"pelvis_yaw_deg", pelvis_yaw_deg, 0, 30, "deg"},
                      {"pelvis_roll_deg", pelvis_roll_deg, 0, 20, "deg"},
                      {"pelvis_tilt_deg", pelvis_tilt_deg, -20, 30, "deg"},
                      {"chest_yaw_deg", chest_yaw_deg, 0, 30, "deg"},
                      {"toe_out_deg", toe_out_deg, -20, 30, "deg"}},
                     "", error);
}

std::vector<std::string> WalkStyleNames() { return {"normal", "brisk", "slow", "tired", "proud"}; }

std::vector<std::string> RunStyleNames() { return {"jog", "run"}; }

bool IsRun(const WalkStyle& style) { return style.duty_factor < 0.5; }

namespace {

// The named styles, every WalkStyle field in declaration order (normal is WalkStyle{}).
//   brisk: fast and long-striding, big arm swing; slow: a stroll, short steps, small swing;
//   tired: bent forward, wide-based, shuffling (flatter feet), arms hanging; proud: upright
//   (leaning back a little), high steps, big arm swing; jog and run: flight phases (duty factor
//   < 0.5), legs and arms bent.
struct NamedStyle {
  std::string_view name;
  WalkStyle style;
};
constexpr NamedStyle kStyles[] = {
    // speed cadence width duty  lean  knee   heel off   toe  arm elbow bounce sway yaw roll tilt chest toe-out
    {"normal", {1.3, 110, 0.12, 0.62, 4, 0.05, 27, 0.5, 40, 20, 15, 0.024, 0.025, 5, 3, 2, 4, 5}},
    {"brisk", {1.7, 125, 0.12, 0.60, 6, 0.06, 28, 0.5, 45, 30, 35, 0.025, 0.02, 7, 4, 2, 6, 5}},
    {"slow", {0.8, 90, 0.12, 0.66, 4, 0.045, 20, 0.55, 30, 12, 12, 0.013, 0.03, 3, 2, 2, 2, 5}},
    {"tired", {0.9, 96, 0.15, 0.66, 14, 0.035, 15, 0.6, 25, 8, 10, 0.01, 0.04, 3, 5, 6, 2, 8}},
    {"proud", {1.35, 116, 0.10, 0.62, -3, 0.08, 28, 0.5, 40, 28, 20, 0.022, 0.02, 6, 2, 0, 6, 10}},
    {"jog", {2.3, 160, 0.07, 0.42, 6, 0.11, 14, 0.4, 35, 28, 75, 0.024, 0.01, 6, 4, 2, 6, 3}},
    {"run", {3.2, 170, 0.07, 0.36, 8, 0.16, 10, 0.4, 40, 35, 85, 0.024, 0.01, 8, 4, 2, 8, 3}},
};

}  // namespace

Expected<WalkStyle> WalkStyleByName(std::string_view name) {
  for (const NamedStyle& s : kStyles) {
    if (s.name == name) return s.style;
  }
  std::string known;
  for (const std::string& n : WalkStyleNames()) known += (known.empty() ? "" : ", ") + n;
  for (const std::string& n : RunStyleNames()) known += ", " + n;
  return Error{"unknown walk style '" + std::string(name) + "' (known: " + known + ")"};
}

bool WalkOptions::IsValid(std::string* error) const {
  std::string why;
  if (!style.IsValid(&why)) {
    if (error) *error = "style." + why;
    return false;
  }
  if (!body.IsValid(&why)) {
    if (error) *error = "body." + why;
    return false;
  }
  if (!CheckRanges({{"fps", fps, 1, 1000, "frames/s"}, {"cycles", static_cast<double>(cycles), 1, 1000, ""}}, "",
                   error)) {
    return false;
  }
  const double frames = cycles * StridePeriod(style) * fps;
  if (frames > kMaxFrames) {
    if (error) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "cycles * stride period * fps = %.0f frames; at most %d (lower cycles or fps)",
                    frames, kMaxFrames);
      *error = buf;
    }
    return false;
  }
  return true;
}

double StridePeriod(const WalkStyle& style) { return 120.0 / style.cadence_steps_per_min; }

double StrideLength(const WalkStyle& style) { return style.speed_mps * StridePeriod(style); }

bool FootInStance(const WalkStyle& style, Side side, double t) {
  double k, since_strike, strike;
  StanceClock(style, side, t, &k, &since_strike, &strike);
  return since_strike < style.duty_factor * StridePeriod(style);
}

FootPhase FootPhaseAt(const WalkStyle& style, Side side, double t) {
  double k, since_strike, strike;
  StanceClock(style, side, t, &k, &since_strike, &strike);
  return PhaseAt(MakeFootTiming(style), since_strike);
}

Eigen::Vector3d PlannedAnkle(const WalkOptions& options, Side side, double t) {
  // The lift (the costlier part of the timing) only matters in swing.
  const bool stance = FootInStance(options.style, side, t);
  return PlanFoot(options, stance ? MakeFootTiming(options.style) : MakeFootTiming(options), side, t).ankle;
}

std::vector<SoleContact> PlannedContacts(const WalkOptions& options, Side side, double t) {
  const FootPlan p = PlanFoot(options, MakeFootTiming(options.style), side, t);  // the lift is irrelevant
  const Eigen::Matrix3d R_yaw = Ry(p.yaw);
  const Eigen::Vector3d toe_joint = MakeFootPivots(MakeWalkerFoot(options.body)).toe_joint;
  const std::array<WalkerSolePoint, 4> soles = WalkerSolePoints(options.body);
  std::vector<SoleContact> contacts;
  for (size_t i = 0; i < soles.size(); ++i) {
    const bool on_toes = soles[i].segment == FootSegment::kToeBase;
    if (p.phase == FootPhase::kSwing || (p.phase == FootPhase::kHeelRocker && on_toes) ||
        (p.phase == FootPhase::kForefootRocker && !on_toes)) {
      continue;
    }
    // Where the point is with the foot flat, which the rockers keep.
    contacts.push_back(
        {static_cast<int>(i), p.flat_ankle + R_yaw * (on_toes ? toe_joint + soles[i].position : soles[i].position)});
  }
  return contacts;
}

Expected<double> PelvisBaseHeight(const WalkOptions& o) {
  Expected<RunPlan> plan = PlanBody(o);
  if (!plan) return std::move(plan).take_error();
  return plan->h0;
}

Expected<Motion> SynthesizeWalk(const WalkOptions& options) {
  Expected<RunPlan> plan = PlanBody(options);  // validates the options too
  if (!plan) return std::move(plan).take_error();
  Motion m;
  m.skeleton = MakeWalkerSkeleton(options.body);
  m.source.unit = LengthUnit::kCentimetre;
  m.source.up = UpAxis::kY;
  const Rig rig = MakeRig(m.skeleton);
  const FootTiming ft = MakeFootTiming(options);
  Clip& clip = m.clip;
  clip.frame_time = 1.0 / options.fps;
  clip.num_frames = NumFrames(options);
  clip.num_channels = m.skeleton.num_channels();
  clip.values.assign(static_cast<size_t>(clip.num_frames) * static_cast<size_t>(clip.num_channels), 0.0);
  for (int f = 0; f < clip.num_frames; ++f) {
    PoseAt(options, ft, m.skeleton, rig, plan->h0, f * clip.frame_time, clip.frame(f), &plan->correction);
  }
  for (const Joint& j : m.skeleton.joints()) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      if (!IsRotation(j.channels[k])) continue;
      UnwrapAngles(clip.values.data() + j.first_channel + static_cast<int>(k), clip.num_frames, clip.num_channels);
    }
  }
  return m;
}

}  // namespace gaitspace::motion
