#include "controllers/rollout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>

#include "controllers/forward_metrics.h"

namespace gaitspace::controllers {

namespace {

// MuJoCo 2.2.2's mju_warningText formats into one static buffer: rollouts on parallel sweep
// workers take turns and copy the text out before the next may write it.
std::string WarningText(int warning, int info) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  return mju_warningText(warning, info);
}

}  // namespace

bool RolloutOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (max_frames != 0 && max_frames < 2) return fail("RolloutOptions.max_frames must be 0 (all) or >= 2");
  if (!(fall_height_fraction > 0 && fall_height_fraction < 1)) {
    return fail("RolloutOptions.fall_height_fraction must be in (0, 1)");
  }
  if (!(fall_tilt_deg > 0 && fall_tilt_deg <= 180)) return fail("RolloutOptions.fall_tilt_deg must be in (0, 180]");
  if (tracking_stride < 1) return fail("RolloutOptions.tracking_stride must be >= 1");
  if (!(contact_band_m > 0 && std::isfinite(contact_band_m))) return fail("RolloutOptions.contact_band_m must be > 0");
  if (trace_stride < 1) return fail("RolloutOptions.trace_stride must be >= 1");
  return true;
}

void SampleReference(const mjModel* m, const physics::Reference& reference, double t, ReferenceSample* sample) {
  const int n = reference.num_frames;
  const double u = std::clamp(t / reference.dt_s, 0.0, static_cast<double>(n - 1));
  int i = static_cast<int>(std::floor(u));
  double f = u - i;
  if (i >= n - 1) {
    i = n - 1;
    f = 0;
  }
  sample->time_s = t;
  sample->qpos = reference.qpos.col(i);
  sample->qvel = reference.qvel.col(i);
  sample->qacc = reference.qacc.col(i);
  if (f > 0) {
    Eigen::VectorXd dq(m->nv);
    mj_differentiatePos(m, dq.data(), 1.0, reference.qpos.col(i).data(), reference.qpos.col(i + 1).data());
    mj_integratePos(m, sample->qpos.data(), dq.data(), f);
    sample->qvel += f * (reference.qvel.col(i + 1) - reference.qvel.col(i));
    sample->qacc += f * (reference.qacc.col(i + 1) - reference.qacc.col(i));
  }
}

namespace {

std::string At(double t) {
  std::ostringstream s;
  s << " at t = " << t << " s";
  return s.str();
}

// World up expressed in a root frame of quaternion q (w, x, y, z).
Eigen::Vector3d UpInRoot(const double* q) {
  const Eigen::Quaterniond Q(q[0], q[1], q[2], q[3]);
  return Q.normalized().conjugate() * Eigen::Vector3d::UnitZ();
}

}  // namespace

Expected<RolloutResult> Rollout(const physics::Humanoid& humanoid, const mjModel* m, const physics::Reference& reference,
                                Controller& controller, const RolloutOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  if (m->nq != humanoid.nq || m->nv != humanoid.nv || m->nbody != humanoid.nbody ||
      static_cast<int>(humanoid.dofs.size()) != m->nv) {
    return Error{"rollout: the model does not belong to the humanoid"};
  }
  if (m->nv < 6 || m->jnt_type[0] != mjJNT_FREE) return Error{"rollout: the humanoid needs a free-floating root"};
  if (reference.qpos.rows() != m->nq || reference.qvel.rows() != m->nv || reference.qacc.rows() != m->nv ||
      reference.qpos.cols() != reference.num_frames || reference.qvel.cols() != reference.num_frames ||
      reference.qacc.cols() != reference.num_frames) {
    return Error{"rollout: the reference does not belong to the humanoid's model"};
  }
  if (reference.num_frames < 2 || !(reference.dt_s > 0)) return Error{"rollout: the reference needs at least 2 frames"};

  physics::MjModelPtr mc(mj_copyModel(nullptr, m));
  if (!mc) return Error{"rollout: cannot copy the MuJoCo model"};
  physics::MjDataPtr d(mj_makeData(mc.get()));
  physics::MjDataPtr d_ref(mj_makeData(mc.get()));
  if (!d || !d_ref) return Error{"rollout: cannot allocate MuJoCo data"};
  const int nq = m->nq, nv = m->nv;
  const double h = m->opt.timestep;

  RolloutResult out;
  out.controller = std::string(controller.name());
  const int frames = options.max_frames > 0 ? std::min(options.max_frames, reference.num_frames) : reference.num_frames;
  out.duration_s = (frames - 1) * reference.dt_s;
  const long steps = static_cast<long>(std::floor(out.duration_s / h + 1e-9));

  // Initial state: the reference's first frame.
  const bool initial_finite = reference.qpos.col(0).allFinite() && reference.qvel.col(0).allFinite();
  if (initial_finite) {
    mju_copy(d->qpos, reference.qpos.col(0).data(), nq);
    mju_copy(d->qvel, reference.qvel.col(0).data(), nv);
  }
  mj_forward(mc.get(), d.get());
  if (Status st = controller.Reset(humanoid, mc.get(), d.get()); !st) return Error{"rollout: " + st.error()};
  mj_forward(mc.get(), d.get());
  Eigen::VectorXd ctrl_damping(nv);  // the controller's implicit damping (stable PD)
  for (int i = 0; i < nv; ++i) ctrl_damping[i] = i < 6 ? 0.0 : mc->dof_damping[i] - m->dof_damping[i];
  const bool has_damping = ctrl_damping.cwiseAbs().maxCoeff() > 0;

  ForwardMetricsAccumulator acc(humanoid, mc.get(), options.contact_band_m);
  ReferenceSample sample;
  ControlOutput ctrl;
  Eigen::VectorXd tau(nv);
  std::vector<int> warnings_before(mjNWARNING);
  for (int i = 0; i < mjNWARNING; ++i) warnings_before[static_cast<size_t>(i)] = d->warning[i].number;
  const double cos_tilt = std::cos(options.fall_tilt_deg * std::numbers::pi / 180.0);
  const double floor_z = humanoid.floor_height_m;
  if (!initial_finite) out.instabilities.push_back("reference not finite" + At(0));

  double fall_time = -1;
  double gap_sq = 0;
  long gap_steps = 0;
  for (long s = 0; s < steps && out.instabilities.empty(); ++s) {
    const double t = static_cast<double>(s) * h;
    mj_step1(mc.get(), d.get());
    SampleReference(mc.get(), reference, t, &sample);
    if (!sample.qpos.allFinite() || !sample.qvel.allFinite() || !sample.qacc.allFinite()) {
      out.instabilities.push_back("reference not finite" + At(t));
      break;
    }
    // Fall detection on the state at t.
    const double z = d->qpos[2] - floor_z, z_ref = sample.qpos[2] - floor_z;
    const Eigen::Vector3d u = UpInRoot(sample.qpos.data() + 3);
    const Eigen::Quaterniond Q(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]);
    const double tilt_cos = (Q.normalized() * u).z();
    if (z < options.fall_height_fraction * z_ref || tilt_cos < cos_tilt) {
      out.fell = true;
      fall_time = t;
      break;
    }
    ctrl.joint_torque.setZero(nv);
    ctrl.root_wrench.setZero();
    ctrl.planned_contacts = 0;
    ctrl.planned_contact_force.setZero();
    ctrl.planned_qacc.resize(0);
    if (Status st = controller.Compute(mc.get(), d.get(), sample, &ctrl); !st) {
      out.instabilities.push_back("controller " + out.controller + ": " + st.error() + At(t));
      break;
    }
    if (ctrl.joint_torque.size() != nv || !ctrl.joint_torque.allFinite() || !ctrl.root_wrench.allFinite()) {
      out.instabilities.push_back("controller " + out.controller + " output not finite" + At(t));
      break;
    }
    // Clamp: the applied torque, explicit part plus the controller's damping -D v, within limits.
    int saturated = 0;
    tau.setZero();
    mju_zero(d->qfrc_applied, nv);
    for (int i = 6; i < nv; ++i) {
      const double limit = humanoid.dofs[static_cast<size_t>(i)].torque_limit_nm;
      const double damping = has_damping ? -ctrl_damping[i] * d->qvel[i] : 0.0;
      double total = ctrl.joint_torque[i] + damping;
      if (std::abs(total) > limit) {
        total = std::clamp(total, -limit, limit);
        ++saturated;
      }
      tau[i] = total;
      d->qfrc_applied[i] = total - damping;
    }
    for (int i = 0; i < 6; ++i) d->qfrc_applied[i] = ctrl.root_wrench[i];
    acc.AddStep(d.get(), tau, ctrl.root_wrench, saturated);
    if (s % options.tracking_stride == 0) {
      mju_copy(d_ref->qpos, sample.qpos.data(), nq);
      mj_kinematics(mc.get(), d_ref.get());
      acc.AddTracking(d.get(), d_ref.get());
    }
    TraceRow row;
    const bool tracing = options.trace && s % options.trace_stride == 0;
    if (tracing) {
      row.time_s = t;
      row.p_WRoot = Eigen::Map<const Eigen::Vector3d>(d->qpos);
      row.p_WCom = Eigen::Map<const Eigen::Vector3d>(d->subtree_com + 3 * 1);
      row.contacts = d->ncon;
      row.assist_force = ctrl.root_wrench.head<3>();
      row.assist_torque = ctrl.root_wrench.tail<3>();
      row.max_abs_torque_nm = tau.tail(nv - 6).cwiseAbs().maxCoeff();
      row.saturated = saturated;
      for (int side = 0; side < 2; ++side) {
        double lowest = std::numeric_limits<double>::infinity();
        for (const physics::SolePoint& sp : humanoid.soles[static_cast<size_t>(side)])
          lowest = std::min(lowest, physics::SolePointInWorld(d.get(), sp).z() - floor_z);
        row.lowest_sole_m[static_cast<size_t>(side)] = lowest;
      }
    }
    mj_step2(mc.get(), d.get());
    out.steps = static_cast<int>(s + 1);
    if (ctrl.planned_qacc.size() == nv) {
      gap_sq += (Eigen::Map<const Eigen::VectorXd>(d->qacc, nv) - ctrl.planned_qacc).squaredNorm();
      ++gap_steps;
    }
    if (tracing) {
      for (int c = 0; c < d->ncon; ++c) {
        mjtNum f[6];
        mj_contactForce(mc.get(), d.get(), c, f);
        row.contact_normal_force_n += f[0];
      }
      out.trace.push_back(row);
    }
    for (int i = 0; i < mjNWARNING; ++i) {
      if (d->warning[i].number != warnings_before[static_cast<size_t>(i)]) {
        out.instabilities.push_back("MuJoCo warning: " + WarningText(i, d->warning[i].lastinfo) +
                                    At(t));
        warnings_before[static_cast<size_t>(i)] = d->warning[i].number;
      }
    }
    if (!Eigen::Map<const Eigen::VectorXd>(d->qacc, nv).allFinite()) {
      out.instabilities.push_back("qacc not finite" + At(t));
    }
  }
  out.simulated_s = out.steps * h;
  if (gap_steps > 0) out.plan_gap_rms = std::sqrt(gap_sq / static_cast<double>(gap_steps * nv));
  const double end_time = out.fell ? fall_time : out.simulated_s;
  out.metrics = acc.Finish(out.fell, end_time, reference.speed_mps);
  return out;
}

}  // namespace gaitspace::controllers
