// The naive per-gait crowd (the baseline `gaitspace crowd` and bench/crowd_bench.cc compare
// CrowdPoseEvaluator with): per character, every gait's model evaluated in double
// (mean + sum_k e_k a sin(2 pi h phase + f)), blended with P = (1 - sum w) p_avg + sum w_i p_i,
// exp map with Eigen::AngleAxisd, times the joint's reference. What a blend costs without
// collapsing it into one series: O(num_gaits) per character and frame. The outputs have
// CrowdPoseEvaluator's layout (crowd_pose.h) and agree with it to its float accuracy.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/crowd_pose.h"
#include "gaitspace/gait/gait_set.h"

namespace gaitspace::gait {

class NaiveCrowdPose {
 public:
  // weights: (num_characters x num_gaits), character-major, finite. Errors: an empty set or one
  // without a posture space, a weight count that is not num_characters x num_gaits, a non-finite
  // weight, a blend whose stride frequency is not positive.
  static Expected<NaiveCrowdPose> Create(const GaitSet& set, std::span<const double> weights, int num_characters);

  // Poses at `phases` (num_characters) into `out` (sizes as CrowdPoseEvaluator::Validate asks;
  // asserted). Not thread-safe: it uses the object's scratch vectors.
  void Evaluate(std::span<const double> phases, const CrowdPoseOutput& out);
  void AdvancePhases(double dt, std::span<double> phases) const;  // phases[c] += dt f_c

  int num_characters() const { return static_cast<int>(frequency_hz_.size()); }
  int num_rotations() const { return static_cast<int>(references_.size()); }
  int num_angles() const { return num_angles_; }

 private:
  struct Gait {
    Eigen::VectorXd mean;        // (m)
    Eigen::MatrixXd directions;  // (m x terms): e_k, one column per (component, harmonic)
    std::vector<int> harmonic;   // (terms)
    std::vector<double> amplitude, phase;  // (terms)
  };
  std::vector<Gait> gaits_;
  std::vector<PostureBlock> blocks_;
  std::vector<Eigen::Quaterniond> references_;  // per rotation block
  std::vector<double> weights_;                 // (N x G)
  std::vector<double> stride_m_, frequency_hz_;  // (N)
  int num_angles_ = 0;
  Eigen::VectorXd p_avg_, p_w_, p_;  // scratch (m)
};

}  // namespace gaitspace::gait
