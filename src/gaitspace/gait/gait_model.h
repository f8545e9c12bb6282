// GaitModel: one fitted gait in the paper's form (DESIGN §3; Troje 2002): mean posture p0, K
// principal directions e_k, one or more sines per direction with a shared stride frequency,
// and the mean forward speed:
//
//   p(phase) = p0 + sum_k e_k sum_{h in S_k} a_kh sin(2 pi h phase + f_kh),
//
// phase in [0, 1) per stride, phase 0 at the left heel strike (phase alignment, so that gaits
// are comparable whatever the sign and order of their eigenvectors). The posture layout is the
// gait's PostureSpace; gaits that share one (same skeleton and reference rotations) blend.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gaitspace/gait/posture_series.h"
#include "gaitspace/gait/posture_space.h"

namespace gaitspace::gait {

struct GaitComponent {
  Eigen::VectorXd direction;      // (m) unit principal direction e_k
  std::vector<int> harmonics;     // S_k
  std::vector<double> amplitude;  // (|S_k|) a_kh >= 0, posture units
  std::vector<double> phase;      // (|S_k|) f_kh, radians, relative to the left heel strike
};

struct GaitModel {
  std::string name;
  std::shared_ptr<const PostureSpace> space;  // shared by the gaits of one set
  double frequency_hz = 0;                    // strides per second
  double speed_mps = 0;                       // mean forward speed
  Eigen::VectorXd mean;                       // (m) p0
  std::vector<GaitComponent> components;      // K

  // The model as one Fourier series over the phase (exact, no approximation).
  PostureSeries Series() const;

  // A model that evaluates exactly like `series` (a blend, say): one component per non-zero
  // sine or cosine column, with phase 0 or pi/2. Its directions are unit but not orthogonal.
  static GaitModel FromSeries(std::string name, std::shared_ptr<const PostureSpace> space,
                              const PostureSeries& series);
};

}  // namespace gaitspace::gait
