#include "gaitspace/gait/walk_segment.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>

#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::gait {

bool WalkSegmentOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(speed_tolerance > 0.0 && speed_tolerance < 1.0)) return fail("speed_tolerance must be in (0, 1)");
  if (!(heading_tolerance_deg > 0.0 && heading_tolerance_deg <= 180.0)) {
    return fail("heading_tolerance_deg must be in (0, 180]");
  }
  if (min_cycles < 1) return fail("min_cycles must be at least 1");
  if (frames && (frames->first < 0 || frames->second <= frames->first)) {
    return fail("frames A:B needs 0 <= A < B");
  }
  return true;
}

Expected<WalkSegment> FindWalkSegment(const motion::Motion& motion, int body_root, double period_s,
                                      const WalkSegmentOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  const int n = motion.clip.num_frames;
  const double dt = motion.clip.frame_time;
  if (!(period_s > 0.0)) return Error{"stride period must be positive"};
  const double frames_per_cycle = period_s / dt;
  const int window = std::max(2, static_cast<int>(std::lround(frames_per_cycle)));

  // Horizontal body-root positions in the world.
  std::vector<Eigen::Vector2d> p(static_cast<size_t>(n));
  std::vector<Eigen::Isometry3d> X_WJ;
  for (int f = 0; f < n; ++f) {
    motion::ComputeWorldTransforms(motion.skeleton, motion.clip.frame(f), motion.X_WS(), &X_WJ);
    p[static_cast<size_t>(f)] = X_WJ[static_cast<size_t>(body_root)].translation().head<2>();
  }

  int lo = 0, hi = n;  // [lo, hi): frames the segment is cut from
  if (options.frames) {
    lo = options.frames->first;
    hi = std::min(options.frames->second, n);
    if (lo >= n) return Error{"--frames " + std::to_string(lo) + ":... starts after the clip's " + std::to_string(n) + " frames"};
  } else if (n > window) {
    // Stride-averaged velocity: sample i spans frames [i, i + window].
    const int m = n - window;
    std::vector<double> speed(static_cast<size_t>(m)), heading(static_cast<size_t>(m));
    for (int i = 0; i < m; ++i) {
      const Eigen::Vector2d v = (p[static_cast<size_t>(i + window)] - p[static_cast<size_t>(i)]) / (window * dt);
      speed[static_cast<size_t>(i)] = v.norm();
      heading[static_cast<size_t>(i)] = std::atan2(v.y(), v.x());
    }
    for (int i = 1; i < m; ++i) {
      heading[static_cast<size_t>(i)] = motion::WrapNear(heading[static_cast<size_t>(i)], heading[static_cast<size_t>(i - 1)]);
    }
    std::vector<double> sorted = speed;
    std::nth_element(sorted.begin(), sorted.begin() + m / 2, sorted.end());
    const double median = sorted[static_cast<size_t>(m / 2)];
    const double max_heading_range = options.heading_tolerance_deg * std::numbers::pi / 180.0;
    // Longest window of steady frames whose heading range fits: two pointers with monotonic
    // deques for the running heading minimum and maximum.
    int best_a = 0, best_len = 0;
    std::deque<int> mins, maxs;
    int a = 0;
    for (int b = 0; b < m; ++b) {
      if (std::abs(speed[static_cast<size_t>(b)] - median) > options.speed_tolerance * median) {
        a = b + 1;
        mins.clear();
        maxs.clear();
        continue;
      }
      while (!mins.empty() && heading[static_cast<size_t>(mins.back())] >= heading[static_cast<size_t>(b)]) mins.pop_back();
      while (!maxs.empty() && heading[static_cast<size_t>(maxs.back())] <= heading[static_cast<size_t>(b)]) maxs.pop_back();
      mins.push_back(b);
      maxs.push_back(b);
      while (heading[static_cast<size_t>(maxs.front())] - heading[static_cast<size_t>(mins.front())] > max_heading_range) {
        ++a;
        if (mins.front() < a) mins.pop_front();
        if (maxs.front() < a) maxs.pop_front();
      }
      if (b - a + 1 > best_len) {
        best_len = b - a + 1;
        best_a = a;
      }
    }
    if (best_len == 0) return Error{"no steady walking found in the clip's " + std::to_string(n) + " frames"};
    // Velocity sample i spans frames [i, i + window].
    lo = best_a;
    hi = std::min(n, best_a + best_len - 1 + window + 1);
  }

  const int available = hi - lo;
  // Whole strides that fit, allowing half a frame of rounding (a clip of N strides sampled at
  // round(N T fps) + 1 frames holds N strides).
  const int cycles = static_cast<int>(std::floor((available - 0.5) / frames_per_cycle + 1e-9));
  if (cycles < options.min_cycles) {
    return Error{"only " + std::to_string(std::max(0, cycles)) + " whole stride(s) of " + std::to_string(period_s) +
                 " s in frames " + std::to_string(lo) + "-" + std::to_string(hi - 1) + " (need " +
                 std::to_string(options.min_cycles) + ")"};
  }
  WalkSegment s;
  s.num_cycles = cycles;
  s.period_s = period_s;
  s.num_frames = static_cast<int>(std::lround(cycles * frames_per_cycle));
  s.first_frame = lo + (available - s.num_frames) / 2;

  // Canonical frame and speed from whole strides only, so that nothing depends on the phase the
  // segment starts at: the mean velocity is the displacement over exactly num_cycles strides
  // (position interpolated between frames; one stride fewer if the clip ends first), and the
  // origin puts the mean of x - v t and of y at zero over the segment's samples.
  // A clip of N strides may end up to half a frame before the N-th stride does: then measure
  // over N - 1 strides, so the displacement still spans whole strides.
  int span = cycles;
  if (s.first_frame + span * frames_per_cycle > n - 1 && span > 1) --span;
  const double end_frame = std::min(s.first_frame + span * frames_per_cycle, static_cast<double>(n - 1));
  const int e0 = static_cast<int>(std::floor(end_frame));
  const int e1 = std::min(e0 + 1, n - 1);
  const double a = end_frame - e0;
  const Eigen::Vector2d start = p[static_cast<size_t>(s.first_frame)];
  const Eigen::Vector2d end = (1.0 - a) * p[static_cast<size_t>(e0)] + a * p[static_cast<size_t>(e1)];
  const Eigen::Vector2d d = end - start;
  const double duration = (end_frame - s.first_frame) * dt;
  s.frame.yaw = options.heading_yaw ? *options.heading_yaw : std::atan2(d.y(), d.x());
  const Eigen::Vector2d heading(std::cos(s.frame.yaw), std::sin(s.frame.yaw));
  s.speed_mps = options.heading_yaw ? d.dot(heading) / duration : d.norm() / duration;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (int i = 0; i < s.num_frames; ++i) {
    centre += p[static_cast<size_t>(s.first_frame + i)] - s.speed_mps * i * dt * heading;
  }
  centre /= s.num_frames;
  s.frame.origin = Eigen::Vector3d(centre.x(), centre.y(), 0.0);
  return s;
}

}  // namespace gaitspace::gait
