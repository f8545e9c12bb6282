#include "gaitspace/gait/gait_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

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

GaitModel GaitModel::FromSeries(std::string name, std::shared_ptr<const PostureSpace> space,
                                const PostureSeries& series) {
  GaitModel m;
  m.name = std::move(name);
  m.space = std::move(space);
  m.frequency_hz = series.frequency_hz;
  m.speed_mps = series.speed_mps;
  m.mean = series.constant;
  for (int h = 0; h < series.harmonics(); ++h) {
    for (int part = 0; part < 2; ++part) {
      const Eigen::VectorXd& column = part == 0 ? series.sine.col(h) : series.cosine.col(h);
      const double norm = column.norm();
      if (norm == 0.0) continue;
      // sin(x + 0) for the sine column, sin(x + pi/2) = cos x for the cosine column.
      m.components.push_back({column / norm, {h + 1}, {norm}, {part == 0 ? 0.0 : std::numbers::pi / 2}});
    }
  }
  return m;
}

}  // namespace gaitspace::gait
