#include "gaitspace/gait/gait_model.h"

#include <algorithm>
#include <cmath>

namespace gaitspace::gait {

PostureSeries GaitModel::Series() const {
  int max_h = 0;
  for (const GaitComponent& c : components) {
    for (int h : c.harmonics) max_h = std::max(max_h, h);
  }
  const Eigen::Index m = mean.size();
  PostureSeries s;
  s.constant = mean;
  s.sine = Eigen::MatrixXd::Zero(m, max_h);
  s.cosine = Eigen::MatrixXd::Zero(m, max_h);
  s.frequency_hz = frequency_hz;
  s.speed_mps = speed_mps;
  // a sin(x + f) = (a cos f) sin x + (a sin f) cos x.
  for (const GaitComponent& c : components) {
    for (size_t i = 0; i < c.harmonics.size(); ++i) {
      const int col = c.harmonics[i] - 1;
      s.sine.col(col) += c.amplitude[i] * std::cos(c.phase[i]) * c.direction;
      s.cosine.col(col) += c.amplitude[i] * std::sin(c.phase[i]) * c.direction;
    }
  }
  return s;
}

}  // namespace gaitspace::gait
