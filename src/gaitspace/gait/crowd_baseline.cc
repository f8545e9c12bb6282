#include "gaitspace/gait/crowd_baseline.h"

#include <cassert>
#include <cmath>
#include <numbers>
#include <string>

namespace gaitspace::gait {

Expected<NaiveCrowdPose> NaiveCrowdPose::Create(const GaitSet& set, std::span<const double> weights, int n) {
  if (set.gaits.empty() || !set.space) return Error{"the naive crowd needs a gait set with a posture space"};
  const size_t num_gaits = set.gaits.size();
  if (n < 1 || weights.size() != static_cast<size_t>(n) * num_gaits) {
    return Error{"the naive crowd needs num_characters x num_gaits weights (" + std::to_string(n) + " x " +
                 std::to_string(num_gaits) + "), got " + std::to_string(weights.size())};
  }
  NaiveCrowdPose c;
  c.weights_.assign(weights.begin(), weights.end());
  for (double w : c.weights_) {
    if (!std::isfinite(w)) return Error{"the naive crowd's weights must be finite"};
  }
  for (const GaitModel& g : set.gaits) {
    Gait out;
    out.mean = g.mean;
    int terms = 0;
    for (const auto& comp : g.components) terms += static_cast<int>(comp.harmonics.size());
    out.directions.resize(g.mean.size(), terms);
    int t = 0;
    for (const auto& comp : g.components) {
      for (size_t i = 0; i < comp.harmonics.size(); ++i, ++t) {
        out.directions.col(t) = comp.direction;
        out.harmonic.push_back(comp.harmonics[i]);
        out.amplitude.push_back(comp.amplitude[i]);
        out.phase.push_back(comp.phase[i]);
      }
    }
    c.gaits_.push_back(std::move(out));
  }
  for (const PostureBlock& b : set.space->blocks()) {
    c.blocks_.push_back(b);
    if (b.kind == PostureBlock::Kind::kRootOrientation || b.kind == PostureBlock::Kind::kJointRotation) {
      c.references_.emplace_back(set.space->reference(b.joint));
    } else if (b.kind == PostureBlock::Kind::kChannelAngle) {
      ++c.num_angles_;
    }
  }
  for (int k = 0; k < n; ++k) {
    double sum = 0, f = 0, v = 0;
    const double* w = c.weights_.data() + static_cast<size_t>(k) * num_gaits;
    for (size_t i = 0; i < num_gaits; ++i) sum += w[i];
    for (size_t i = 0; i < num_gaits; ++i) {
      const double share = w[i] + (1 - sum) / static_cast<double>(num_gaits);
      f += share * set.gaits[i].frequency_hz;
      v += share * set.gaits[i].speed_mps;
    }
    if (!(f > 0)) return Error{"character " + std::to_string(k) + ": the blend's stride frequency is not positive"};
    c.frequency_hz_.push_back(f);
    c.stride_m_.push_back(v / f);
  }
  const Eigen::Index m = set.space->dimension();
  c.p_avg_.resize(m);
  c.p_w_.resize(m);
  c.p_.resize(m);
  return c;
}

void NaiveCrowdPose::Evaluate(std::span<const double> phases, const CrowdPoseOutput& out) {
  const size_t n = frequency_hz_.size(), num_gaits = gaits_.size(), nr = references_.size();
  assert(phases.size() == n && out.rotations.size() == n * nr * 4 && out.root_positions.size() == n * 3 &&
         out.angles.size() == n * static_cast<size_t>(num_angles_));
  for (size_t c = 0; c < n; ++c) {
    const double phase = phases[c];
    p_avg_.setZero();
    p_w_.setZero();
    double sum = 0;
    for (size_t i = 0; i < num_gaits; ++i) {
      const Gait& g = gaits_[i];
      p_ = g.mean;
      for (size_t t = 0; t < g.harmonic.size(); ++t) {
        p_.noalias() += (g.amplitude[t] * std::sin(2 * std::numbers::pi * g.harmonic[t] * phase + g.phase[t])) *
                        g.directions.col(static_cast<Eigen::Index>(t));
      }
      const double w = weights_[c * num_gaits + i];
      sum += w;
      p_avg_ += p_;
      p_w_ += w * p_;
    }
    p_ = ((1 - sum) / static_cast<double>(num_gaits)) * p_avg_ + p_w_;
    size_t r = 0, a = 0;
    for (const PostureBlock& b : blocks_) {
      switch (b.kind) {
        case PostureBlock::Kind::kRootPosition: {
          float* o = out.root_positions.data() + 3 * c;
          o[0] = static_cast<float>(p_[b.column + 1] + stride_m_[c] * phase);
          o[1] = static_cast<float>(p_[b.column + 2]);
          o[2] = static_cast<float>(p_[b.column]);
          break;
        }
        case PostureBlock::Kind::kRootOrientation:
        case PostureBlock::Kind::kJointRotation: {
          const Eigen::Vector3d v = p_.segment<3>(b.column);
          const double angle = v.norm();
          const Eigen::Quaterniond e =
              angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle)) : Eigen::Quaterniond::Identity();
          const Eigen::Quaterniond q = references_[r] * e;
          float* o = out.rotations.data() + (c * nr + r) * 4;
          o[0] = static_cast<float>(q.w());
          o[1] = static_cast<float>(q.x());
          o[2] = static_cast<float>(q.y());
          o[3] = static_cast<float>(q.z());
          ++r;
          break;
        }
        case PostureBlock::Kind::kChannelAngle:
          out.angles[c * static_cast<size_t>(num_angles_) + a++] = static_cast<float>(p_[b.column]);
          break;
      }
    }
  }
}

void NaiveCrowdPose::AdvancePhases(double dt, std::span<double> phases) const {
  assert(phases.size() == frequency_hz_.size());
  for (size_t c = 0; c < phases.size(); ++c) phases[c] += dt * frequency_hz_[c];
}

}  // namespace gaitspace::gait
