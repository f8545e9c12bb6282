#include "controllers/forward_metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>


namespace gaitspace::controllers {

namespace {


int NumSolePoints(const physics::Humanoid& h) { return static_cast<int>(h.soles[0].size() + h.soles[1].size()); }

}  // namespace

ForwardMetricsAccumulator::ForwardMetricsAccumulator(const physics::Humanoid& humanoid, const mjModel* m,
                                                     double contact_band_m)
    : humanoid_(humanoid), m_(m), band_(contact_band_m) {
  weight_ = humanoid.total_mass_kg * std::abs(m->opt.gravity[2]);
  sole_prev_.resize(3, NumSolePoints(humanoid));
  slip_ = Eigen::VectorXd::Zero(NumSolePoints(humanoid));
  err_.resize(m->nv);
}

void ForwardMetricsAccumulator::AddStep(const mjData* d, const Eigen::VectorXd& tau,
                                        const Eigen::Matrix<double, 6, 1>& root_wrench, int saturated) {
  const int nv = m_->nv;
  const double h = m_->opt.timestep;
  assist_force_bw_.push_back(root_wrench.head<3>().norm() / weight_);
  assist_torque_sq_ += root_wrench.tail<3>().squaredNorm();
  for (int i = 6; i < nv; ++i) {
    tau_sq_ += tau[i] * tau[i];
    const double limit = humanoid_.dofs[static_cast<size_t>(i)].torque_limit_nm;
    if (limit > 0) peak_ratio_ = std::max(peak_ratio_, std::abs(tau[i]) / limit);
    positive_work_ += h * std::max(0.0, tau[i] * d->qvel[i]);
  }
  tau_samples_ += nv - 6;
  saturated_ += saturated;
  // Sole points (positions of the current state; xpos/xmat are current after mj_step1).
  int k = 0;
  for (const auto& sole : humanoid_.soles) {
    for (const physics::SolePoint& s : sole) {
      const Eigen::Vector3d p = physics::SolePointInWorld(d, s);
      if (steps_ > 0) {
        const double z0 = sole_prev_(2, k) - humanoid_.floor_height_m, z1 = p.z() - humanoid_.floor_height_m;
        if (z0 <= band_ && z1 <= band_) slip_[k] += (p.head<2>() - sole_prev_.col(k).head<2>()).norm();
      }
      sole_prev_.col(k) = p;
      ++k;
    }
  }
  const Eigen::Vector2d root(d->qpos[0], d->qpos[1]);
  if (steps_ == 0) root_start_ = root;
  root_last_ = root;
  ++steps_;
}

void ForwardMetricsAccumulator::AddTracking(const mjData* d, const mjData* d_ref) {
  mj_differentiatePos(m_, err_.data(), 1.0, d->qpos, d_ref->qpos);
  for (const physics::HumanoidJoint& j : humanoid_.joints) {
    if (j.kind == physics::JointKind::kBall) {
      angle_sq_ += err_.segment<3>(j.dof_address).squaredNorm();
      ++angle_n_;
    } else if (j.kind == physics::JointKind::kHinge) {
      for (int i = 0; i < j.num_dofs; ++i) {
        angle_sq_ += err_[j.dof_address + i] * err_[j.dof_address + i];
        ++angle_n_;
      }
    }
  }
  for (int b = 1; b < m_->nbody; ++b) {
    const Eigen::Map<const Eigen::Vector3d> x(d->xpos + 3 * b), xr(d_ref->xpos + 3 * b);
    pos_sq_ += (x - xr).squaredNorm();
    ++pos_n_;
  }
}

physics::MetricSet ForwardMetricsAccumulator::Finish(bool fell, double simulated_s, double reference_speed_mps) const {
  physics::MetricSet out;
  const double mass = humanoid_.total_mass_kg;
  const double steps = static_cast<double>(std::max(1L, steps_));
  double mean = 0;
  for (double f : assist_force_bw_) mean += f;
  out.Set("fell", fell ? 1.0 : 0.0);
  out.Set("fall_time_s", simulated_s);
  out.Set("assist_force_mean_bw", steps_ > 0 ? mean / steps : 0.0);
  out.Set("assist_force_p95_bw", physics::Percentile(assist_force_bw_, 0.95));
  out.Set("assist_torque_rms_nm_per_kg", std::sqrt(assist_torque_sq_ / steps) / mass);
  const double walked = reference_speed_mps * simulated_s;
  out.Set("foot_slip_m_per_m", slip_.size() > 0 && walked > 0 ? slip_.mean() / walked : 0.0);
  out.Set("torque_rms_nm_per_kg", std::sqrt(tau_sq_ / static_cast<double>(std::max(1L, tau_samples_))) / mass);
  out.Set("torque_peak_ratio", peak_ratio_);
  out.Set("saturation_frac", static_cast<double>(saturated_) / static_cast<double>(std::max(1L, tau_samples_)));
  out.Set("tracking_error_deg",
          std::sqrt(angle_sq_ / static_cast<double>(std::max(1L, angle_n_))) * 180.0 / std::numbers::pi);
  out.Set("tracking_error_m", std::sqrt(pos_sq_ / static_cast<double>(std::max(1L, pos_n_))));
  const double distance = std::max(0.01, (root_last_ - root_start_).norm());
  out.Set("cost_of_transport", steps_ > 0 ? positive_work_ / (weight_ * distance) : 0.0);
  return out;
}

bool ForwardOptions::IsValid(std::string* error) const {
  if (FindController(controller) == nullptr) {
    if (error) *error = "unknown controller '" + controller + "'";
    return false;
  }
  return whole_body.IsValid(error) && balance.IsValid(error) && pd.IsValid(error) && root_assist.IsValid(error) && rollout.IsValid(error);
}

Expected<ForwardResult> RunForward(const physics::Humanoid& humanoid, const mjModel* m,
                                   const physics::Reference& reference, const ForwardOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  const std::unique_ptr<Controller> c = FindController(options.controller)->make(options);
  return Rollout(humanoid, m, reference, *c, options.rollout);
}

}  // namespace gaitspace::controllers
