#include "gaitspace/gait/posture_series.h"

#include <cmath>
#include <numbers>

namespace gaitspace::gait {

void PostureSeries::Evaluate(double phase, Eigen::Ref<Eigen::VectorXd> posture) const {
  posture = constant;
  const double base = 2.0 * std::numbers::pi * phase;
  for (int h = 0; h < harmonics(); ++h) {
    const double a = base * (h + 1);
    posture.noalias() += std::sin(a) * sine.col(h) + std::cos(a) * cosine.col(h);
  }
}

Eigen::VectorXd PostureSeries::Evaluate(double phase) const {
  Eigen::VectorXd p(dimension());
  Evaluate(phase, p);
  return p;
}

Eigen::VectorXd PostureSeries::Derivative(double phase, int order) const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(dimension());
  const double base = 2.0 * std::numbers::pi * phase;
  for (int h = 0; h < harmonics(); ++h) {
    const double k = 2.0 * std::numbers::pi * (h + 1);
    const double a = base * (h + 1);
    const double s = std::sin(a), c = std::cos(a);
    if (order == 1) {
      d += k * (c * sine.col(h) - s * cosine.col(h));
    } else {
      d += -k * k * (s * sine.col(h) + c * cosine.col(h));
    }
  }
  return d;
}

PostureSeries PostureSeries::Shifted(double phase_shift) const {
  PostureSeries out = *this;
  for (int h = 0; h < harmonics(); ++h) {
    // sin(a + d) = sin a cos d + cos a sin d;  cos(a + d) = cos a cos d - sin a sin d.
    const double d = 2.0 * std::numbers::pi * (h + 1) * phase_shift;
    const double cd = std::cos(d), sd = std::sin(d);
    out.sine.col(h) = cd * sine.col(h) - sd * cosine.col(h);
    out.cosine.col(h) = sd * sine.col(h) + cd * cosine.col(h);
  }
  return out;
}

PostureSeries PostureSeries::WithHarmonics(int num_harmonics) const {
  if (num_harmonics <= harmonics()) return *this;
  PostureSeries out = *this;
  out.sine = Eigen::MatrixXd::Zero(dimension(), num_harmonics);
  out.cosine = Eigen::MatrixXd::Zero(dimension(), num_harmonics);
  out.sine.leftCols(harmonics()) = sine;
  out.cosine.leftCols(harmonics()) = cosine;
  return out;
}

}  // namespace gaitspace::gait
