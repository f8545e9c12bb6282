// PostureSeries: a gait as one Fourier series of postures over the stride phase,
//
//   p(phase) = c + sum_{h=1..H} (S_h sin(2 pi h phase) + C_h cos(2 pi h phase)),
//
// with phase in [0, 1) per stride and phase 0 at the left heel strike, plus the stride
// frequency and mean forward speed. A fitted gait model (PCA + sines, gait_model.h) collapses
// into this form, and since every blend of gaits is linear in postures, a blend of any number of
// gaits is again one PostureSeries: evaluating it costs the same for 2 or 20 gaits.
#pragma once

#include <Eigen/Core>

namespace gaitspace::gait {

struct PostureSeries {
  Eigen::VectorXd constant;  // (m)
  Eigen::MatrixXd sine;      // (m x H): column h-1 multiplies sin(2 pi h phase)
  Eigen::MatrixXd cosine;    // (m x H)
  double frequency_hz = 0;   // strides per second
  double speed_mps = 0;      // mean forward speed

  int dimension() const { return static_cast<int>(constant.size()); }
  int harmonics() const { return static_cast<int>(sine.cols()); }
  double period_s() const { return 1.0 / frequency_hz; }
  // Stride length = speed / frequency (metres per stride).
  double stride_length_m() const { return speed_mps / frequency_hz; }

  // posture: (m).
  void Evaluate(double phase, Eigen::Ref<Eigen::VectorXd> posture) const;
  Eigen::VectorXd Evaluate(double phase) const;
  // d posture / d phase and d2 posture / d phase2 (multiply by f, f^2 for time derivatives).
  Eigen::VectorXd Derivative(double phase, int order) const;
  // The same gait with its phase origin moved: Shifted(d).Evaluate(p) == Evaluate(p + d).
  PostureSeries Shifted(double phase_shift) const;
  // Pads with zero harmonics up to H (no-op if already as large).
  PostureSeries WithHarmonics(int num_harmonics) const;
};

}  // namespace gaitspace::gait
