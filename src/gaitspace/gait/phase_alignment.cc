#include "gaitspace/gait/phase_alignment.h"

#include <algorithm>
#include <cmath>

#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::gait {

namespace {

constexpr int kSamples = 200;

// Phase of the heel strike of one ankle from its forward positions x[i] at phases i / kSamples
// (x[kSamples] = x[0] + stride length).
Expected<double> HeelStrike(const std::vector<double>& x, double stride_length) {
  std::vector<double> u(kSamples);  // forward displacement per sample, in strides per stride
  for (int i = 0; i < kSamples; ++i) {
    const double next = i + 1 < kSamples ? x[static_cast<size_t>(i + 1)] : x[0] + stride_length;
    u[static_cast<size_t>(i)] = (next - x[static_cast<size_t>(i)]) * kSamples / stride_length;
  }
  // u is 1 on average; stance is u ~ 0, swing u ~ 2-3. The heel strike is the first fall
  // through half the mean after the swing's peak speed: the peak is unambiguous, while the
  // stance of a shuffling or noisy foot may rise above the threshold and fall again.
  const int peak = static_cast<int>(std::max_element(u.begin(), u.end()) - u.begin());
  int best = -1;
  for (int k = 0; k < kSamples; ++k) {
    const int i = (peak + k) % kSamples;
    const double a = u[static_cast<size_t>(i)], b = u[static_cast<size_t>((i + 1) % kSamples)];
    if (a >= 0.5 && b < 0.5) {
      best = i;
      break;
    }
  }
  if (best < 0) return Error{"an ankle never slows below half the walking speed: no heel strike found"};
  const double a = u[static_cast<size_t>(best)], b = u[static_cast<size_t>((best + 1) % kSamples)];
  // u[i] is the speed over [i, i+1], centred at i + 1/2; interpolate the crossing.
  const double frac = (a - 0.5) / (a - b);
  const double phase = (best + 0.5 + frac) / kSamples;
  return phase - std::floor(phase);
}

}  // namespace

Expected<HeelStrikes> FindHeelStrikes(const PostureSeries& series, const PostureSpace& space) {
  if (!(series.stride_length_m() > 0.0)) return Error{"phase alignment needs a forward walking speed"};
  GaitSamplingOptions so;
  so.cycles = 1;
  so.fps = kSamples * series.frequency_hz;
  Expected<motion::Motion> m = SampleGait(series, space, so);
  if (!m) return std::move(m).take_error();
  if (m->clip.num_frames != kSamples) return Error{"phase alignment: sampling failed"};
  const motion::BodyMeasures body = motion::MeasureBody({m->skeleton, m->clip}, m->X_WS(), kSamples);
  if (body.feet.size() != 2) return Error{"phase alignment: no two feet found in the skeleton"};

  std::vector<Eigen::Matrix3Xd> p(kSamples);
  for (int i = 0; i < kSamples; ++i) motion::ComputeWorldPositions(m->skeleton, m->clip.frame(i), m->X_WS(), &p[static_cast<size_t>(i)]);
  auto mean = [&](int joint, int axis) {
    double s = 0;
    for (const Eigen::Matrix3Xd& q : p) s += q(axis, joint);
    return s / kSamples;
  };
  // The ankle: the foot leaf's first ancestor whose lowest point over the stride is at least
  // 2.5 % of the standing height above the floor (toe joints and toe tips touch the floor).
  auto lowest = [&](int joint) {
    double z = INFINITY;
    for (const Eigen::Matrix3Xd& q : p) z = std::min(z, q(2, joint));
    return z - body.floor_height;
  };
  int ankles[2];
  for (int k = 0; k < 2; ++k) {
    int j = m->skeleton.joint(body.feet[static_cast<size_t>(k)]).parent;
    while (j >= 0 && m->skeleton.joint(j).parent >= 0 && lowest(j) < 0.025 * body.standing_height) {
      j = m->skeleton.joint(j).parent;
    }
    if (j < 0) return Error{"phase alignment: a foot has no ankle joint"};
    ankles[k] = j;
  }
  const bool first_is_left = mean(body.feet[0], 1) > mean(body.feet[1], 1);
  HeelStrikes out;
  out.left_ankle = first_is_left ? ankles[0] : ankles[1];
  out.right_ankle = first_is_left ? ankles[1] : ankles[0];

  // Forward position of an ankle at any phase, straight from the series (no sampling grid).
  std::vector<double> channels(static_cast<size_t>(m->skeleton.num_channels()));
  Eigen::VectorXd posture(series.dimension());
  Eigen::Matrix3Xd positions;
  auto ankle_x = [&](int ankle, double phase) {
    series.Evaluate(phase, posture);
    space.ToChannels(posture, series.speed_mps * phase / series.frequency_hz, {}, channels);
    motion::ComputeWorldPositions(m->skeleton, channels, m->X_WS(), &positions);
    return positions(0, ankle);
  };
  for (int side = 0; side < 2; ++side) {
    const int ankle = side == 0 ? out.left_ankle : out.right_ankle;
    std::vector<double> x(kSamples);
    for (int i = 0; i < kSamples; ++i) x[static_cast<size_t>(i)] = p[static_cast<size_t>(i)](0, ankle);
    Expected<double> coarse = HeelStrike(x, series.stride_length_m());
    if (!coarse) return std::move(coarse).take_error();
    // Refine the crossing of half the walking speed by bisection on the continuous series;
    // speed by a central difference over 1e-5 of a stride.
    const double h = 1e-5;
    auto excess = [&](double phase) {
      return (ankle_x(ankle, phase + h) - ankle_x(ankle, phase - h)) / (2 * h * series.stride_length_m()) - 0.5;
    };
    double lo = *coarse - 1.0 / kSamples, hi = *coarse + 1.0 / kSamples;
    if (excess(lo) > 0.0 && excess(hi) < 0.0) {
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        (excess(mid) > 0.0 ? lo : hi) = mid;
      }
      const double phase = 0.5 * (lo + hi);
      (side == 0 ? out.left_phase : out.right_phase) = phase - std::floor(phase);
    } else {
      (side == 0 ? out.left_phase : out.right_phase) = *coarse;
    }
  }
  return out;
}

}  // namespace gaitspace::gait
