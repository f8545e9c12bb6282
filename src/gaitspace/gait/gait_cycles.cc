#include "gaitspace/gait/gait_cycles.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <utility>

#include "gaitspace/gait/stride_period.h"
#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/root_motion.h"

namespace gaitspace::gait {

bool GaitCycleOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!segment.IsValid(error) || !events.IsValid(error)) return false;
  if (segment_index < 0) return fail("--segment must be at least 1");
  if (segment_index > 0 && segment.frames) return fail("--segment and --frames exclude each other");
  if (speed_mps && !(*speed_mps > 0.0 && *speed_mps < 20.0)) return fail("--speed must be in (0, 20) m/s");
  if (!(min_step_s > 0.0 && max_step_s > min_step_s)) return fail("step duration range must satisfy 0 < min < max");
  if (!(stride_tolerance > 0.0 && stride_tolerance < 1.0)) return fail("stride_tolerance must be in (0, 1)");
  if (!(stride_speed_tolerance > 0.0 && stride_speed_tolerance < 1.0)) {
    return fail("stride_speed_tolerance must be in (0, 1)");
  }
  if (!(max_step_turn_deg > 0.0 && max_step_turn_deg <= 180.0)) return fail("max_step_turn_deg must be in (0, 180]");
  if (!(max_turn_rate_change_deg_s > 0.0)) return fail("max_turn_rate_change_deg_s must be positive");
  if (!(in_place_ratio > 0.0 && in_place_ratio < 1.0)) return fail("in_place_ratio must be in (0, 1)");
  if (!(seam_tolerance > 0.0)) return fail("seam_tolerance must be positive");
  return true;
}

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// A planted frame next to a flight whose backward speed differs from the median of the frames
// within a quarter stride by more than this fraction of it is a touchdown or a takeoff
// (moving), not a plant.
constexpr double kPlantedOutlier = 0.1;

std::string Fmt(const char* format, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

// The body root's position channel columns (source axes X, Y, Z; -1 where absent).
std::array<int, 3> PositionColumns(const motion::Motion& m, int body_root) {
  std::array<int, 3> cols = {-1, -1, -1};
  const motion::Joint& j = m.skeleton.joint(body_root);
  for (size_t k = 0; k < j.channels.size(); ++k) {
    if (!motion::IsRotation(j.channels[k])) {
      cols[static_cast<size_t>(motion::ChannelAxis(j.channels[k]))] = j.first_channel + static_cast<int>(k);
    }
  }
  return cols;
}

// Seamless loops: the loop's length in frames (sub-frame: where between the last two frames,
// or one frame beyond, the first frame would come back), 0 when the clip is no loop; `jump` is
// the seam's mismatch over the median frame-to-frame change. Poses are the rotation
// channels (wrapped differences), so root travel does not count.
double LoopLength(const motion::Motion& m, double tolerance, double* jump) {
  const int n = m.clip.num_frames;
  *jump = 0;
  if (n < 8) return 0;
  std::vector<int> rot;
  for (const motion::Joint& j : m.skeleton.joints()) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      if (motion::IsRotation(j.channels[k])) rot.push_back(j.first_channel + static_cast<int>(k));
    }
  }
  if (rot.empty()) return 0;
  auto d = [&](int a, int b, int col) { return motion::WrapNear(m.clip.at(a, col) - m.clip.at(b, col), 0.0); };
  std::vector<double> steps;
  for (int f = 0; f + 1 < n; ++f) {
    double s = 0;
    for (int col : rot) s += d(f + 1, f, col) * d(f + 1, f, col);
    steps.push_back(std::sqrt(s / static_cast<double>(rot.size())));
  }
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  const double typical = steps[steps.size() / 2];
  if (!(typical > 1e-6)) return 0;  // a still clip is no loop
  // A walking loop moves at its seam: a clip that starts and ends standing is none, whatever
  // its end poses.
  auto step_at = [&](int f) {
    double s = 0;
    for (int col : rot) s += d(f + 1, f, col) * d(f + 1, f, col);
    return std::sqrt(s / static_cast<double>(rot.size()));
  };
  if (step_at(0) < 0.25 * typical || step_at(n - 2) < 0.25 * typical) return 0;
  // Frame 0 against the quadratic through the last three frames at n - 2 + u, u in [0.5, 2.5]
  // (the closed loop's repeated frame near u = 1, the one-frame-short loop's next near u = 2).
  // `target(col)` is the value predicted; frames c - 2, c - 1, c are the three.
  auto mismatch = [&](int c, double u, auto target) {
    double s = 0;
    for (int col : rot) {
      const double d1 = 0.5 * (d(c, c - 1, col) + d(c - 1, c - 2, col));
      const double d2 = d(c, c - 1, col) - d(c - 1, c - 2, col);
      const double e = target(col) - (u * d1 + 0.5 * u * u * d2);
      s += e * e;
    }
    return std::sqrt(s / static_cast<double>(rot.size()));
  };
  double u = 0.5, r = INFINITY;
  for (int i = 100; i <= 500; ++i) {  // u = i / 200
    const double t = i / 200.0;
    const double m = mismatch(n - 1, t, [&](int col) { return d(0, n - 2, col); });
    if (m < r) {
      r = m;
      u = t;
    }
  }
  if (u <= 0.5 || u >= 2.5) return 0;
  // The same prediction inside the clip (the frame u after each triple's middle, interpolated):
  // a seam is seamless when it is as predictable as the clip's own frames are (within twice
  // their 90th percentile: mocap at 30 fps is noisy, and a crossfaded seam bends the last
  // frames' velocity), and within `tolerance` frame changes where the clip is smooth.
  std::vector<double> inside;
  const int whole = static_cast<int>(std::floor(u));
  const double frac = u - whole;
  for (int c = 2; c + whole + 1 < n; ++c) {
    inside.push_back(mismatch(c, u, [&](int col) {
      const int f = c - 1 + whole;
      return d(f, c - 1, col) + frac * d(f + 1, f, col);
    }));
  }
  if (inside.empty()) return 0;
  std::nth_element(inside.begin(), inside.begin() + static_cast<std::ptrdiff_t>(inside.size() * 9 / 10), inside.end());
  const double noise = inside[inside.size() * 9 / 10];
  // ... but never beyond 2.5 x `tolerance`: real takes that merely end at their start's phase
  // (1.7-1.9 frame changes apart on the shared clips) are no authored loops.
  if (r > std::min(std::max(tolerance * typical, 2.0 * noise), 2.5 * tolerance * typical)) return 0;
  // Authored loops are whole frames long (closed, or one frame short): a length a whole frame
  // away that fits within the clip's own noise of the best is that one (noise in the last three
  // frames would otherwise shift every replayed seam by a fraction of a frame).
  double snapped = INFINITY;
  for (const double whole_u : {1.0, 2.0}) {
    const double m = mismatch(n - 1, whole_u, [&](int col) { return d(0, n - 2, col); });
    if (m <= r + noise && m < snapped) {
      snapped = m;
      u = whole_u;
    }
  }
  if (snapped < INFINITY) r = snapped;
  *jump = r / typical;
  return n - 2 + u;
}

// `copies` plays of the loop's first `loop` frames, the root carried on by the travel over one
// loop of `length` frames (sub-frame, read off the last two frames) each time, plus one closing
// frame (the first frame of the next play).
motion::Motion TileLoop(const motion::Motion& m, int body_root, int loop, double length, int copies) {
  const std::array<int, 3> cols = PositionColumns(m, body_root);
  const int n = m.clip.num_frames;
  const int c = m.clip.num_channels;
  std::array<double, 3> travel = {0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    const int col = cols[static_cast<size_t>(a)];
    if (col < 0) continue;
    const double end = m.clip.at(n - 2, col) + (length - (n - 2)) * (m.clip.at(n - 1, col) - m.clip.at(n - 2, col));
    travel[static_cast<size_t>(a)] = end - m.clip.at(0, col);
  }
  motion::Motion out = m;
  out.clip.num_frames = copies * loop + 1;
  out.clip.values.resize(static_cast<size_t>(out.clip.num_frames) * static_cast<size_t>(c));
  for (int f = 0; f < out.clip.num_frames; ++f) {
    const int copy = f / loop, src = f % loop;
    for (int k = 0; k < c; ++k) out.clip.values[static_cast<size_t>(f * c + k)] = m.clip.at(src, k);
    for (int a = 0; a < 3; ++a) {
      const int col = cols[static_cast<size_t>(a)];
      if (col >= 0) out.clip.values[static_cast<size_t>(f * c + col)] += copy * travel[static_cast<size_t>(a)];
    }
  }
  return out;
}

// The clip with the body root carried along a straight line: frame f's body moved rigidly so
// that the root lands at the distance it has walked along the stride-averaged path c (centred
// mean over one stride, narrower near the ends of [lo, hi)) and its offset across it, on the
// line through c(lo) along the path's heading there, turned by the heading change since lo.
// Frames outside [lo, hi) move with the nearest frame inside. A curved walk becomes the straight
// walk it is in its heading frame.
Expected<motion::Motion> Straighten(const motion::Motion& m, int body_root, int stride_frames, int lo, int hi) {
  const int n = m.clip.num_frames;
  std::vector<Eigen::Vector2d> p(static_cast<size_t>(n));
  std::vector<Eigen::Isometry3d> X_WJ;
  for (int f = 0; f < n; ++f) {
    motion::ComputeWorldTransforms(m.skeleton, m.clip.frame(f), m.X_WS(), &X_WJ);
    p[static_cast<size_t>(f)] = X_WJ[static_cast<size_t>(body_root)].translation().head<2>();
  }
  const int half = std::max(1, stride_frames / 2);
  std::vector<Eigen::Vector2d> c(static_cast<size_t>(n));
  for (int f = lo; f < hi; ++f) {
    const int r = std::min({half, f - lo, hi - 1 - f});
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int k = f - r; k <= f + r; ++k) sum += p[static_cast<size_t>(k)];
    c[static_cast<size_t>(f)] = sum / (2 * r + 1);
  }
  // Heading of the averaged path; distance walked from the root's own steps projected on it (the
  // averaged path cuts inside a curve: its length would be short by up to 12 % at 100 deg a
  // stride); the root's offset across the averaged path kept as it is.
  std::vector<double> psi(static_cast<size_t>(n), 0.0), arc(static_cast<size_t>(n), 0.0),
      across(static_cast<size_t>(n), 0.0);
  for (int f = lo; f < hi; ++f) {
    const Eigen::Vector2d d =
        c[static_cast<size_t>(std::min(f + 1, hi - 1))] - c[static_cast<size_t>(std::max(f - 1, lo))];
    psi[static_cast<size_t>(f)] = std::atan2(d.y(), d.x());
    if (f > lo)
      psi[static_cast<size_t>(f)] = motion::WrapNear(psi[static_cast<size_t>(f)], psi[static_cast<size_t>(f - 1)]);
    const Eigen::Vector2d t(std::cos(psi[static_cast<size_t>(f)]), std::sin(psi[static_cast<size_t>(f)]));
    if (f > lo)
      arc[static_cast<size_t>(f)] =
          arc[static_cast<size_t>(f - 1)] + (p[static_cast<size_t>(f)] - p[static_cast<size_t>(f - 1)]).dot(t);
    across[static_cast<size_t>(f)] =
        (p[static_cast<size_t>(f)] - c[static_cast<size_t>(f)]).dot(Eigen::Vector2d(-t.y(), t.x()));
  }
  const double psi0 = psi[static_cast<size_t>(lo)];
  const Eigen::Vector2d h0(std::cos(psi0), std::sin(psi0)), n0(-h0.y(), h0.x());
  std::vector<Eigen::Isometry3d> T(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    const int g = std::clamp(f, lo, hi - 1);
    const Eigen::Vector2d to =
        c[static_cast<size_t>(lo)] + arc[static_cast<size_t>(g)] * h0 + across[static_cast<size_t>(g)] * n0;
    const Eigen::Vector2d from = p[static_cast<size_t>(g)];
    T[static_cast<size_t>(f)] = Eigen::Translation3d(to.x(), to.y(), 0.0) *
                                Eigen::AngleAxisd(psi0 - psi[static_cast<size_t>(g)], Eigen::Vector3d::UnitZ()) *
                                Eigen::Translation3d(-from.x(), -from.y(), 0.0);
  }
  return motion::TransformBodyRoot(m, body_root, T);
}

struct Strike {
  double frame;
  int side;
};

double HeadingAt(const GaitEvents& e, double frame) {
  const int n = e.num_frames;
  const int i = std::clamp(static_cast<int>(std::floor(frame)), 0, n - 1);
  const int j = std::min(i + 1, n - 1);
  const double u = std::clamp(frame - i, 0.0, 1.0);
  return (1 - u) * e.heading[static_cast<size_t>(i)] + u * e.heading[static_cast<size_t>(j)];
}
Eigen::Vector2d PelvisAt(const GaitEvents& e, double frame) {
  const int n = e.num_frames;
  const int i = std::clamp(static_cast<int>(std::floor(frame)), 0, n - 1);
  const int j = std::min(i + 1, n - 1);
  const double u = std::clamp(frame - i, 0.0, 1.0);
  return (1 - u) * e.p_WP[static_cast<size_t>(i)] + u * e.p_WP[static_cast<size_t>(j)];
}

double StrideHeadingAt(const std::vector<double>& heading, double frame) {
  const int n = static_cast<int>(heading.size());
  const int i = std::clamp(static_cast<int>(std::floor(frame)), 0, n - 1);
  const int j = std::min(i + 1, n - 1);
  const double u = std::clamp(frame - i, 0.0, 1.0);
  return (1 - u) * heading[static_cast<size_t>(i)] + u * heading[static_cast<size_t>(j)];
}

// A run of consistent steps: strikes [first, last] of the merged list.
struct Run {
  int first = 0, last = 0;
};

// Why frames [a, b] between segments are not walking.
std::string WhyLeftOut(const GaitEvents& e, const std::vector<Strike>& strikes, double a, double b, double stride_frames) {
  int inside = 0;
  for (const Strike& s : strikes) inside += s.frame > a + 0.5 && s.frame < b - 0.5;
  double lo = INFINITY, hi = -INFINITY;
  for (int f = std::max(0, static_cast<int>(a)); f <= std::min(e.num_frames - 1, static_cast<int>(b)); ++f) {
    lo = std::min(lo, e.heading[static_cast<size_t>(f)]);
    hi = std::max(hi, e.heading[static_cast<size_t>(f)]);
  }
  const double turn = (hi - lo) * kRadToDeg;
  const double seconds = (b - a) * e.frame_time;
  if (turn > 135.0) return Fmt("turn-around (heading swings %.0f deg in %.1f s)", turn, seconds);
  if (turn > 45.0) return Fmt("turning (heading swings %.0f deg in %.1f s)", turn, seconds);
  // At the clip's ends, less than a stride before the first strike or after the last one is
  // only the part of the walk no event bounds.
  if (inside == 0 && stride_frames > 0 && b - a < stride_frames && (a <= 0.5 || b >= e.num_frames - 1.5)) {
    return a <= 0.5 ? "before the first heel strike" : "after the last heel strike";
  }
  if (inside == 0) return Fmt("standing (no step in %.1f s)", seconds);
  const double speed = (PelvisAt(e, b) - PelvisAt(e, a)).norm() / std::max(seconds, 1e-9);
  if (speed < 0.05 * e.stature_m)
    return Fmt("standing or stepping on the spot (%.0f strike(s) in %.1f s)", inside, seconds);
  return Fmt("irregular steps (a stop, a start or a change of pace: %.0f strike(s) in %.1f s)", inside, seconds);
}

// Over frames [a, b) of the events: the mean fraction each foot is in contact (duty factor)
// and the fraction with neither foot planted (flight); zeros for an empty range.
struct ContactShare {
  double duty = 0, flight = 0;
};
ContactShare ContactOver(const GaitEvents& e, int a, int b) {
  double contact = 0;
  int flight = 0;
  for (int f = a; f < b; ++f) {
    const size_t i = static_cast<size_t>(f);
    contact += 0.5 * (e.feet[0].contact[i] + e.feet[1].contact[i]);
    flight += !e.feet[0].planted[i] && !e.feet[1].planted[i];
  }
  if (b <= a) return {};
  return {contact / (b - a), static_cast<double>(flight) / (b - a)};
}

}  // namespace

Expected<GaitCycles> FindGaitCycles(const motion::Motion& motion, const GaitCycleOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  const int n = motion.clip.num_frames;
  const double dt = motion.clip.frame_time;
  GaitCycles out;

  // 1. A seamless loop is judged on three plays of itself.
  double jump = 0;
  const double loop_length = options.segment.frames ? 0.0 : LoopLength(motion, options.seam_tolerance, &jump);
  const int loop = static_cast<int>(std::lround(loop_length));  // whole frames of one play
  Expected<GaitEvents> probe = DetectGaitEvents(motion, options.events);
  if (!probe) return std::move(probe).take_error();
  const int body_root = probe->body_root;
  motion::Motion tiled;
  const motion::Motion* scan = &motion;
  if (loop > 0) {
    if (PositionColumns(motion, body_root)[0] < 0) return Error{"the body root has no position channels"};
    tiled = TileLoop(motion, body_root, loop, loop_length, 3);
    scan = &tiled;
  }
  Expected<GaitEvents> events = loop > 0 ? DetectGaitEvents(*scan, options.events) : std::move(probe);
  if (!events) return std::move(events).take_error();
  const GaitEvents& e = *events;
  const int ns = e.num_frames;

  // 2. Steps and segments.
  std::vector<Strike> strikes;
  for (int side = 0; side < 2; ++side) {
    for (double f : e.feet[static_cast<size_t>(side)].strikes) strikes.push_back({f, side});
    out.num_strikes[side] = static_cast<int>(e.feet[static_cast<size_t>(side)].strikes.size());
  }
  std::sort(strikes.begin(), strikes.end(), [](const Strike& a, const Strike& b) { return a.frame < b.frame; });
  if (loop == 0) out.left_strikes = e.feet[0].strikes;
  const double slow = 0.05 * e.stature_m;  // m/s: speeds below this are "not moving"
  // The hips yaw within each stride: the range is of the heading averaged over a stride (the
  // median of two steps) about each frame.
  std::vector<double> stride_heading = e.heading;
  {
    std::vector<double> steps;
    for (size_t i = 0; i + 1 < strikes.size(); ++i) {
      if (strikes[i].side != strikes[i + 1].side) steps.push_back(strikes[i + 1].frame - strikes[i].frame);
    }
    if (!steps.empty()) {
      std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
      const int half = std::max(1, static_cast<int>(std::lround(steps[steps.size() / 2])));  // half a stride
      std::vector<double> sum(static_cast<size_t>(ns) + 1, 0.0);
      for (int f = 0; f < ns; ++f)
        sum[static_cast<size_t>(f) + 1] = sum[static_cast<size_t>(f)] + e.heading[static_cast<size_t>(f)];
      for (int f = 0; f < ns; ++f) {
        const int a = std::max(0, f - half), b = std::min(ns, f + half + 1);
        stride_heading[static_cast<size_t>(f)] = (sum[static_cast<size_t>(b)] - sum[static_cast<size_t>(a)]) / (b - a);
      }
    }
  }
  std::vector<Run> runs;
  {
    Run run{0, 0};
    auto close = [&](int last) {
      run.last = last;
      if (run.last > run.first) runs.push_back(run);
    };
    // Stride (two steps) ending at strike k: duration (s), pelvis speed and turn rate (deg/s,
    // of the stride-averaged heading).
    auto stride = [&](size_t k) {
      const double d = (strikes[k].frame - strikes[k - 2].frame) * dt;
      const double turn =
          StrideHeadingAt(stride_heading, strikes[k].frame) - StrideHeadingAt(stride_heading, strikes[k - 2].frame);
      return std::tuple{d, (PelvisAt(e, strikes[k].frame) - PelvisAt(e, strikes[k - 2].frame)).norm() / d,
                        turn * kRadToDeg / d};
    };
    for (size_t i = 0; i + 1 < strikes.size(); ++i) {
      const Strike &a = strikes[i], &b = strikes[i + 1];
      const double duration = (b.frame - a.frame) * dt;
      const double turn = std::abs(HeadingAt(e, b.frame) - HeadingAt(e, a.frame)) * kRadToDeg;
      const bool valid = a.side != b.side && duration >= options.min_step_s && duration <= options.max_step_s &&
                         turn <= options.max_step_turn_deg;
      if (!valid) {
        close(static_cast<int>(i));
        run.first = static_cast<int>(i + 1);
        continue;
      }
      // Strides, not steps, are compared: a limp's two steps differ, its strides do not.
      if (static_cast<int>(i) >= run.first + 2) {
        const auto [d1, v1, w1] = stride(i + 1);
        const auto [d0, v0, w0] = stride(i);
        // A curve keeps its turn rate; a turn-around or a change of direction does not.
        const bool consistent = std::abs(d1 - d0) <= options.stride_tolerance * d0 &&
                                std::abs(v1 - v0) <= options.stride_speed_tolerance * std::max(v0, slow) &&
                                std::abs(w1 - w0) <= options.max_turn_rate_change_deg_s;
        if (!consistent) {
          close(static_cast<int>(i));
          run.first = static_cast<int>(i) - 1;
        }
      }
    }
    if (!strikes.empty()) close(static_cast<int>(strikes.size()) - 1);
  }
  for (const Run& r : runs) {
    GaitSegmentInfo s;
    s.first_strike = strikes[static_cast<size_t>(r.first)].frame;
    s.last_strike = strikes[static_cast<size_t>(r.last)].frame;
    s.num_steps = r.last - r.first;
    s.num_strides = s.num_steps / 2;
    s.period_s =
        s.num_strides > 0
            ? (strikes[static_cast<size_t>(r.first + 2 * s.num_strides)].frame - s.first_strike) * dt / s.num_strides
            : 2.0 * (s.last_strike - s.first_strike) * dt / std::max(1, s.num_steps);
    s.speed_mps =
        (PelvisAt(e, s.last_strike) - PelvisAt(e, s.first_strike)).norm() / ((s.last_strike - s.first_strike) * dt);
    double lo = INFINITY, hi = -INFINITY;
    const int f0 = static_cast<int>(std::ceil(s.first_strike)), f1 = static_cast<int>(s.last_strike) + 1;
    for (int f = f0; f < f1; ++f) {
      lo = std::min(lo, stride_heading[static_cast<size_t>(f)]);
      hi = std::max(hi, stride_heading[static_cast<size_t>(f)]);
    }
    s.turn_deg = f1 > f0 ? (hi - lo) * kRadToDeg : 0.0;
    s.duty_factor = ContactOver(e, f0, f1).duty;
    out.segments.push_back(s);
  }
  // Left-out parts: before, between and after the segments (of the scanned clip).
  {
    double stride_frames = 0;  // the longest segment's, to tell the clip's unbounded ends
    int most = 0;
    for (const GaitSegmentInfo& s : out.segments) {
      if (s.num_steps > most) {
        most = s.num_steps;
        stride_frames = s.period_s / dt;
      }
    }
    double at = 0;
    for (const GaitSegmentInfo& s : out.segments) {
      if (s.first_strike - at > 1.0)
        out.left_out.push_back(
            {static_cast<int>(at), static_cast<int>(s.first_strike), WhyLeftOut(e, strikes, at, s.first_strike, stride_frames)});
      at = s.last_strike;
    }
    if (ns - 1 - at > 1.0) out.left_out.push_back({static_cast<int>(at), ns - 1, WhyLeftOut(e, strikes, at, ns - 1, stride_frames)});
  }

  auto describe_parts = [&]() {
    std::string parts;
    for (const LeftOutPart& p : out.left_out) {
      parts += (parts.empty() ? "" : "; ") + std::to_string(p.first_frame) + "-" + std::to_string(p.last_frame) + " " +
               p.why;
    }
    for (const GaitSegmentInfo& s : out.segments) {
      parts += (parts.empty() ? "" : "; ") + Fmt("%.0f-%.0f: ", s.first_strike, s.last_strike) +
               std::to_string(s.num_strides) + Fmt(" stride(s), turn %.0f deg", s.turn_deg);
    }
    return parts.empty() ? std::string("no heel strike found") : parts;
  };

  // 3. The segment.
  WalkSegmentOptions cut = options.segment;
  double period = 0;
  int chosen = -1;
  GaitSegmentInfo chosen_part;  // the chosen segment, or its straight part
  if (loop > 0) {
    // Strides per loop from the middle play's steps.
    double best_period = 0;
    int best_steps = 0;
    for (const GaitSegmentInfo& s : out.segments) {
      if (s.num_steps > best_steps && s.num_strides >= 1) {
        best_steps = s.num_steps;
        best_period = s.period_s;
      }
    }
    if (best_period <= 0)
      return Error{"a seamless loop of " + std::to_string(loop) +
                   " frames, but no stride found in it: " + describe_parts()};
    const int cycles = std::max(1, static_cast<int>(std::lround(loop_length * dt / best_period)));
    period = loop_length * dt / cycles;
    out.loop_frames = loop_length;
    out.seam_jump = jump;
    cut.frames = std::pair{0, loop + 1};
    out.rule = Fmt("seamless loop of %.2f frames (%.0f stride(s)), seam mismatch %.2f of a frame's change", loop_length,
                   cycles, jump);
    if (options.segment_index > 1) return Error{"--segment: a seamless loop is one segment"};
    // Segments and parts were found on three plays of the loop: the loop has one, all of it.
    out.segments.clear();
    out.left_out.clear();
    for (int side = 0; side < 2; ++side) {
      out.num_strikes[side] = 0;
      for (double f : e.feet[static_cast<size_t>(side)].strikes) out.num_strikes[side] += f >= loop && f < 2 * loop;
    }
  } else if (options.segment.frames) {
    // The user's frames: the period of the longest run of alternating steps inside them.
    const auto [a, b] = *options.segment.frames;
    double first = -1, last = -1, run_first = -1;
    int steps = 0, run_steps = 0;
    for (size_t i = 0; i < strikes.size(); ++i) {
      const Strike& s = strikes[i];
      if (s.frame < a || s.frame > b - 1) continue;
      const bool alternates = run_first >= 0 && s.side != strikes[i - 1].side &&
                              (s.frame - strikes[i - 1].frame) * dt >= options.min_step_s &&
                              (s.frame - strikes[i - 1].frame) * dt <= options.max_step_s;
      if (!alternates) {
        run_first = s.frame;
        run_steps = 0;
        continue;
      }
      ++run_steps;
      if (run_steps > steps) {
        steps = run_steps;
        first = run_first;
        last = s.frame;
      }
    }
    if (steps < 2)
      return Error{"fewer than two steady steps in frames " + std::to_string(a) + "-" + std::to_string(b - 1)};
    period = 2.0 * (last - first) * dt / steps;
    out.rule = "frames given";
  } else {
    if (options.segment_index > 0) {
      if (options.segment_index > static_cast<int>(out.segments.size())) {
        return Error{"--segment " + std::to_string(options.segment_index) + ": the clip has " +
                     std::to_string(out.segments.size()) + " segment(s): " + describe_parts()};
      }
      chosen = options.segment_index - 1;
      out.rule = "segment " + std::to_string(options.segment_index) + " as asked";
    } else {
      for (int i = 0; i < static_cast<int>(out.segments.size()); ++i) {
        const GaitSegmentInfo& s = out.segments[static_cast<size_t>(i)];
        if (chosen < 0) {
          chosen = i;
          continue;
        }
        const GaitSegmentInfo& c = out.segments[static_cast<size_t>(chosen)];
        if (s.num_steps > c.num_steps || (s.num_steps == c.num_steps && s.turn_deg < c.turn_deg)) chosen = i;
      }
      out.rule = "the most steps, then the least turn";
    }
    if (chosen < 0 || out.segments[static_cast<size_t>(chosen)].num_steps < 2) {
      return Error{"no walking or running found (fewer than two steady steps): " + describe_parts()};
    }
    GaitSegmentInfo s = out.segments[static_cast<size_t>(chosen)];
    // A segment that turns: its longest straight part (heading range within the tolerance) if
    // that holds half its strides or more (a walk that then turns), else all of it, straightened
    // below (a curved walk).
    if (s.turn_deg > options.segment.heading_tolerance_deg) {
      const Run& r = runs[static_cast<size_t>(chosen)];
      int best_i = r.first, best_j = r.first;
      for (int i = r.first; i < r.last; ++i) {
        double lo_h = INFINITY, hi_h = -INFINITY;
        for (int j = i + 1; j <= r.last; ++j) {
          for (int f = static_cast<int>(std::ceil(strikes[static_cast<size_t>(j - 1)].frame));
               f <= static_cast<int>(strikes[static_cast<size_t>(j)].frame); ++f) {
            lo_h = std::min(lo_h, stride_heading[static_cast<size_t>(f)]);
            hi_h = std::max(hi_h, stride_heading[static_cast<size_t>(f)]);
          }
          if ((hi_h - lo_h) * kRadToDeg > options.segment.heading_tolerance_deg) break;
          if (j - i > best_j - best_i) {
            best_i = i;
            best_j = j;
          }
        }
      }
      const int strides = (best_j - best_i) / 2;
      if (strides >= std::max(options.segment.min_cycles, s.num_strides / 2 + s.num_strides % 2)) {
        s.first_strike = strikes[static_cast<size_t>(best_i)].frame;
        s.last_strike = strikes[static_cast<size_t>(best_j)].frame;
        s.num_steps = best_j - best_i;
        s.num_strides = strides;
        s.period_s = (strikes[static_cast<size_t>(best_i + 2 * strides)].frame - s.first_strike) * dt / strides;
        s.turn_deg = 0;  // within the tolerance: not straightened
        out.rule += Fmt("; its straight part (%.0f of %.0f strides)", strides,
                        out.segments[static_cast<size_t>(chosen)].num_strides);
      }
    }
    chosen_part = s;
    period = s.period_s;
    const double step = 0.5 * period / dt;
    // Within half a step of the clip's ends, the range runs to them (a strike a frame from the
    // end cannot be seen, so where the clip starts must not move the segment).
    int lo = static_cast<int>(std::floor(s.first_strike - step));
    int hi = static_cast<int>(std::ceil(s.last_strike + step)) + 1;
    if (lo < 0.5 * step) lo = 0;
    if (hi > n - 0.5 * step) hi = n;
    cut.frames = std::pair{lo, hi};
  }
  out.chosen = chosen;
  {
    // Contact over the gait's frames (a loop's middle play).
    const int a = loop > 0 ? loop : cut.frames->first;
    const int b = std::min(loop > 0 ? 2 * loop : cut.frames->second, static_cast<int>(e.feet[0].contact.size()));
    const ContactShare share = ContactOver(e, a, b);
    out.duty_factor = share.duty;
    out.flight_fraction = share.flight;
  }

  // 4. In place? The stance feet's backward velocity relative to the pelvis: at every frame
  //    some foot is planted (between its strike and its toe-off, low), and a planted foot moves
  //    back relative to the pelvis at the pelvis's own velocity whether the root travels or not,
  //    so the mean over the frames is the walking velocity (direction and speed).
  Eigen::Vector2d feet_velocity = Eigen::Vector2d::Zero();
  std::vector<bool> has_planted(static_cast<size_t>(ns), false);
  std::vector<Eigen::Vector2d> still(static_cast<size_t>(ns), Eigen::Vector2d::Zero());  // minus the foot's velocity
  {
    const int a = std::max(1, cut.frames->first), b = std::min(ns - 1, cut.frames->second);
    std::array<std::vector<bool>, 2> stance;
    for (int side = 0; side < 2; ++side) {
      const FootEvents& fe = e.feet[static_cast<size_t>(side)];
      stance[static_cast<size_t>(side)].assign(static_cast<size_t>(ns), false);
      // A foot down when the clip starts is in stance until its first toe-off.
      if (!fe.toe_offs.empty() && (fe.strikes.empty() || fe.toe_offs.front() < fe.strikes.front())) {
        for (int f = 0; f < std::min(ns, static_cast<int>(fe.toe_offs.front())); ++f) {
          stance[static_cast<size_t>(side)][static_cast<size_t>(f)] = fe.contact[static_cast<size_t>(f)];
        }
      }
      for (double strike : fe.strikes) {
        const auto off = std::upper_bound(fe.toe_offs.begin(), fe.toe_offs.end(), strike);
        const int end = off == fe.toe_offs.end() ? ns : static_cast<int>(*off);
        for (int f = static_cast<int>(std::ceil(strike)); f < end; ++f) {
          stance[static_cast<size_t>(side)][static_cast<size_t>(f)] = fe.contact[static_cast<size_t>(f)];
        }
      }
    }
    // The lowest foot joint's velocity relative to the pelvis is that of one joint, so the
    // lowest point passing from the ball to the toe tip adds no spike.
    auto pelvis_velocity = [&](int f) -> Eigen::Vector2d {
      return (e.p_WP[static_cast<size_t>(f + 1)] - e.p_WP[static_cast<size_t>(f - 1)]) / (2.0 * dt);
    };
    int frames = 0;
    for (int f = a; f < b; ++f) {
      Eigen::Vector2d v = Eigen::Vector2d::Zero();
      int feet = 0;
      for (int side = 0; side < 2; ++side) {
        if (!stance[static_cast<size_t>(side)][static_cast<size_t>(f)]) continue;
        const FootEvents& fe = e.feet[static_cast<size_t>(side)];
        v += pelvis_velocity(f) - fe.v_WL[static_cast<size_t>(f)];
        ++feet;
      }
      if (feet == 0) continue;
      int pick = stance[0][static_cast<size_t>(f)] ? 0 : 1;
      // Per frame, in double support, the foot whose heel has left the floor rolls on planted
      // toes, the landing one still rolls its ankle forward about the heel: take the one
      // whose lowest point is farther back relative to the pelvis (the trailing, pushing foot).
      if (feet == 2) {
        const double s = e.heading[static_cast<size_t>(f)];
        const Eigen::Vector2d hd(std::cos(s), std::sin(s));
        double back = -INFINITY;
        for (int side = 0; side < 2; ++side) {
          const FootEvents& fe = e.feet[static_cast<size_t>(side)];
          const double behind = (e.p_WP[static_cast<size_t>(f)] - fe.p_WL[static_cast<size_t>(f)]).dot(hd);
          if (behind > back) {
            back = behind;
            pick = side;
          }
        }
      }
      const FootEvents& fe = e.feet[static_cast<size_t>(pick)];
      still[static_cast<size_t>(f)] = -fe.v_WL[static_cast<size_t>(f)];
      has_planted[static_cast<size_t>(f)] = true;
      feet_velocity += v / feet;
      ++frames;
    }
    if (frames > 0) feet_velocity /= frames;
    // A run's foot touching down or taking off still moves while its lowest point is low (the
    // contact height reaches a few centimetres): at each edge of a frame gap with no foot down
    // (flight), frames are dropped while they differ from the median of the frames within a
    // quarter stride by more than kPlantedOutlier of it. A walk has a foot down throughout.
    const Eigen::Vector2d d = feet_velocity.norm() > 0 ? feet_velocity.normalized() : Eigen::Vector2d::UnitX();
    const int w = std::max(1, static_cast<int>(std::lround(0.25 * period / dt)));
    // The planted foot's backward speed relative to the pelvis.
    auto along = [&](int f) { return (pelvis_velocity(f) + still[static_cast<size_t>(f)]).dot(d); };
    auto moving = [&](int f) {
      std::vector<double> around;
      for (int g = std::max(a, f - w); g <= std::min(b - 1, f + w); ++g) {
        if (has_planted[static_cast<size_t>(g)]) around.push_back(along(g));
      }
      const auto mid = around.begin() + static_cast<std::ptrdiff_t>(around.size() / 2);
      std::nth_element(around.begin(), mid, around.end());
      return std::abs(along(f) - *mid) > kPlantedOutlier * std::abs(*mid);
    };
    std::vector<bool> kept = has_planted;
    for (int f = a + 1; f < b; ++f) {
      if (has_planted[static_cast<size_t>(f)] == has_planted[static_cast<size_t>(f - 1)]) continue;
      const int inward = has_planted[static_cast<size_t>(f)] ? 1 : -1;
      for (int g = inward > 0 ? f : f - 1; g >= a && g < b && has_planted[static_cast<size_t>(g)] && moving(g);
           g += inward) {
        kept[static_cast<size_t>(g)] = false;
      }
    }
    has_planted = std::move(kept);
    out.feet_speed_mps = feet_velocity.norm();
  }

  // The posture autocorrelation over the segment refines the strike period (strikes are read
  // off a low-passed signal, a frame or so apart); kept when it agrees within 10 %.
  if (loop == 0) {
    const int a = std::max(0, cut.frames->first), b = std::min(n, cut.frames->second);
    motion::Motion part = motion;
    part.clip.num_frames = b - a;
    part.clip.values.assign(motion.clip.values.begin() + static_cast<std::ptrdiff_t>(a) * motion.clip.num_channels,
                            motion.clip.values.begin() + static_cast<std::ptrdiff_t>(b) * motion.clip.num_channels);
    StridePeriodOptions po;
    po.min_period_s = 0.9 * period;
    po.max_period_s = 1.1 * period;
    Expected<StridePeriod> refined = EstimateStridePeriod(part, po);
    if (refined && std::abs(refined->period_s - period) < 0.1 * period) period = refined->period_s;
  } else {
    cut.min_cycles = 1;
  }

  // 5. Whole strides (a loop: exactly its frames, on the clip closed by one frame; a curved
  //    walk: on the clip straightened along its path).
  const motion::Motion* cut_from = &motion;
  motion::Motion closed;
  if (loop > 0) {
    closed = TileLoop(motion, body_root, loop, loop_length, 1);
    cut_from = &closed;
  } else if (chosen >= 0) {
    const GaitSegmentInfo& s = chosen_part;
    const bool travels = s.speed_mps >= options.in_place_ratio * std::max(out.feet_speed_mps, slow);
    if (travels && s.turn_deg > options.segment.heading_tolerance_deg) {
      Expected<motion::Motion> straight = Straighten(motion, body_root, static_cast<int>(std::lround(period / dt)),
                                                     cut.frames->first, cut.frames->second);
      if (!straight) return Error{"a curved walk cannot be straightened: " + straight.error()};
      out.carried = std::move(straight).value();
      out.straightened = true;
      cut_from = &*out.carried;
      out.turn_rate_deg_s = s.turn_deg / ((s.last_strike - s.first_strike) * dt);
      out.rule += Fmt("; curved (%.0f deg over the segment, %.0f deg/s): straightened along its path", s.turn_deg,
                      out.turn_rate_deg_s);
    }
  }
  Expected<WalkSegment> seg = FindWalkSegment(*cut_from, body_root, period, cut);
  if (!seg) return std::move(seg).take_error();
  const double root_speed = seg->speed_mps;
  if (root_speed < options.in_place_ratio * std::max(out.feet_speed_mps, slow)) {
    // In place: heading from the feet's backward slide, the root's own (small) speed along it.
    cut.heading_yaw = std::atan2(feet_velocity.y(), feet_velocity.x());
    seg = FindWalkSegment(*cut_from, body_root, period, cut);
    if (!seg) return std::move(seg).take_error();
    // The travel the root lacks, frame by frame, so that the planted feet stay where they land
    // (root motion extraction reversed): minus the planted foot's own horizontal velocity, both
    // components (a clip held still drops the pelvis's sway too), interpolated linearly over
    // frames without one (a run's flight keeps its horizontal velocity), integrated
    // (trapezoid) from the segment's first frame. A root that still moves a little is
    // corrected as much as it needs.
    const Eigen::Vector2d h(std::cos(seg->frame.yaw), std::sin(seg->frame.yaw));
    const int first = seg->first_frame, count = seg->num_frames;
    std::vector<Eigen::Vector2d> u(static_cast<size_t>(count), Eigen::Vector2d::Zero());
    int last = -1;  // the last frame with a planted foot
    for (int i = 0; i < count; ++i) {
      const int f = first + i;
      if (f >= ns || !has_planted[static_cast<size_t>(f)]) continue;
      u[static_cast<size_t>(i)] = still[static_cast<size_t>(f)];
      for (int j = last + 1; j < i; ++j) {  // the gap before it; before the first, held
        const double w = last < 0 ? 1.0 : static_cast<double>(j - last) / (i - last);
        u[static_cast<size_t>(j)] = (1.0 - w) * (last < 0 ? u[static_cast<size_t>(i)] : u[static_cast<size_t>(last)]) +
                                    w * u[static_cast<size_t>(i)];
      }
      last = i;
    }
    for (int j = last + 1; last >= 0 && j < count; ++j) u[static_cast<size_t>(j)] = u[static_cast<size_t>(last)];
    std::vector<Eigen::Vector2d> travel(static_cast<size_t>(count), Eigen::Vector2d::Zero());
    for (int i = 1; i < count; ++i) {
      travel[static_cast<size_t>(i)] =
          travel[static_cast<size_t>(i - 1)] + 0.5 * (u[static_cast<size_t>(i - 1)] + u[static_cast<size_t>(i)]) * dt;
    }
    const double duration = (count - 1) * dt;
    const double own_speed = seg->speed_mps;
    const double feet_speed = duration > 0 ? travel.back().dot(h) / duration + own_speed : 0.0;
    // --speed: the travel along the heading scaled so that the walk has that speed (or uniform
    // when the feet give none); across it, kept.
    std::vector<double> along(static_cast<size_t>(count)), across(static_cast<size_t>(count));
    for (int i = 0; i < count; ++i) {
      along[static_cast<size_t>(i)] = travel[static_cast<size_t>(i)].dot(h);
      across[static_cast<size_t>(i)] = travel[static_cast<size_t>(i)].dot(Eigen::Vector2d(-h.y(), h.x()));
    }
    if (options.speed_mps) {
      for (int i = 0; i < count; ++i) {
        double& x = along[static_cast<size_t>(i)];
        x = feet_speed > 0 ? (x + own_speed * i * dt) * (*options.speed_mps / feet_speed) - own_speed * i * dt
                           : (*options.speed_mps - own_speed) * i * dt;
      }
    } else if (!(feet_speed > 0)) {
      return Error{"the clip walks in place but its stance feet do not move backward: give --speed"};
    }
    // The clip given that travel (frames before and after the segment carried on at its mean
    // velocity, so a reference that reads a few frames beyond it sees no stop); the segment is
    // then cut from that travelling clip like any other.
    const Eigen::Vector2d mean_velocity =
        duration > 0 ? Eigen::Vector2d((along.back() - along.front()) / duration, (across.back() - across.front()) / duration)
                     : Eigen::Vector2d::Zero();
    std::vector<Eigen::Isometry3d> T(static_cast<size_t>(cut_from->clip.num_frames), Eigen::Isometry3d::Identity());
    for (int f = 0; f < cut_from->clip.num_frames; ++f) {
      const int i = std::clamp(f - first, 0, count - 1);
      const Eigen::Vector2d beyond = mean_velocity * ((f - first - i) * dt);
      const Eigen::Vector2d x = (along[static_cast<size_t>(i)] + beyond.x()) * h +
                                (across[static_cast<size_t>(i)] + beyond.y()) * Eigen::Vector2d(-h.y(), h.x());
      T[static_cast<size_t>(f)] = Eigen::Translation3d(x.x(), x.y(), 0.0);
    }
    Expected<motion::Motion> travelled = motion::TransformBodyRoot(*cut_from, body_root, T);
    if (!travelled) return Error{"an in-place clip cannot be given its travel: " + travelled.error()};
    out.carried = std::move(travelled).value();
    cut.heading_yaw.reset();
    seg = FindWalkSegment(*out.carried, body_root, period, cut);
    if (!seg) return std::move(seg).take_error();
    seg->in_place = true;
    if (options.speed_mps) seg->speed_mps = *options.speed_mps;  // exactly (whole strides read it within 0.5 %)
    out.own_root_speed_mps = own_speed;
    out.rule += Fmt("; in place (root %.3f m/s), speed %.3f m/s ", own_speed, seg->speed_mps) +
                (options.speed_mps ? "as given" : "from the planted feet");
  } else if (options.speed_mps) {
    return Error{"--speed is for clips that walk in place; this one travels at " + Fmt("%.3f m/s", root_speed)};
  }
  seg->loop = loop > 0;
  out.segment = *seg;
  return out;
}

Expected<GaitCycles> FindGaitCyclesOrWholeClip(const motion::Motion& motion, const GaitCycleOptions& options) {
  Expected<GaitCycles> found = FindGaitCycles(motion, options);
  if (found || options.segment_index > 0 || options.segment.frames) return found;
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  Expected<GaitEvents> events = DetectGaitEvents(motion, options.events);
  if (!events) return std::move(events).take_error();
  const int n = motion.clip.num_frames;
  if (n < 2) return found;
  WalkSegmentOptions whole = options.segment;
  whole.min_cycles = 1;
  whole.frames = std::pair{0, n};
  Expected<WalkSegment> seg = FindWalkSegment(motion, events->body_root, (n - 1) * motion.clip.frame_time, whole);
  if (!seg) return std::move(seg).take_error();
  GaitCycles out;
  out.segment = *seg;
  for (int side = 0; side < 2; ++side) {
    out.num_strikes[side] = static_cast<int>(events->feet[static_cast<size_t>(side)].strikes.size());
  }
  const ContactShare share = ContactOver(*events, 0, n);
  out.duty_factor = share.duty;
  out.flight_fraction = share.flight;
  out.rule = "no gait: the whole clip as one segment (" + found.error() + ")";
  return out;
}

}  // namespace gaitspace::gait
