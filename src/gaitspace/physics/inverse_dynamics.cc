#include "gaitspace/physics/inverse_dynamics.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "gaitspace/physics/kinematic_metrics.h"
#include "gaitspace/physics/nnls.h"

namespace gaitspace::physics {

bool InverseDynamicsOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(contact_band_m > 0 && contact_band_m <= 0.2)) return fail("contact_band_m must be in (0, 0.2]");
  if (!(max_slide_mps > 0 && max_slide_mps <= 10)) return fail("max_slide_mps must be in (0, 10]");
  if (!(friction > 0 && friction <= 10)) return fail("friction must be in (0, 10]");
  if (!(kinetic_friction >= 0 && kinetic_friction <= 10)) return fail("kinetic_friction must be in [0, 10]");
  if (!(slip_allowance_m >= 0 && slip_allowance_m <= 0.2)) return fail("slip_allowance_m must be in [0, 0.2]");
  if (!(slide_cost_s_per_m >= 0 && slide_cost_s_per_m <= 10)) return fail("slide_cost_s_per_m must be in [0, 10]");
  if (pyramid_edges != 4 && pyramid_edges != 8) return fail("pyramid_edges must be 4 or 8");
  if (frame_stride < 1) return fail("frame_stride must be >= 1");
  return true;
}

namespace {

// Per (frame, sole point), frame-major: true where the point is in a contact (consecutive
// frames within `band` of the floor) that slows to a stick somewhere (its plant, the slowest
// frame) and is within `allowance` of that plant. Such a point settles or micro-slips and holds
// static friction whatever its speed; one that leaves its plant, or never plants, is judged by
// its speed. Positions come from a kinematics pass of its own so that the plant is known before
// the frame-by-frame solve.
std::vector<char> WithinSlipAllowance(const mjModel* mi, mjData* d, const Reference& reference,
                                      const std::vector<const SolePoint*>& points, double floor_m, double band,
                                      double max_slide, double allowance) {
  const int n = reference.num_frames;
  const size_t np = points.size();
  std::vector<char> ok(static_cast<size_t>(n) * np, 0);
  if (allowance <= 0 || n == 0) return ok;
  std::vector<Eigen::Vector3d> p(static_cast<size_t>(n) * np);
  for (int t = 0; t < n; ++t) {
    mju_copy(d->qpos, reference.qpos.col(t).data(), mi->nq);
    mj_kinematics(mi, d);
    for (size_t i = 0; i < np; ++i) p[static_cast<size_t>(t) * np + i] = SolePointInWorld(d, *points[i]);
  }
  auto at = [&](int t, size_t i) -> const Eigen::Vector3d& { return p[static_cast<size_t>(t) * np + i]; };
  for (size_t i = 0; i < np; ++i) {
    for (int s = 0; s < n;) {
      if (at(s, i).z() - floor_m > band) {
        ++s;
        continue;
      }
      int e = s;
      while (e + 1 < n && at(e + 1, i).z() - floor_m <= band) ++e;
      // The plant: where the point is slowest in this contact; none if it never slows to a stick.
      int a = s;
      double slowest = 1e300;
      for (int t = s; t <= e; ++t) {
        const int t0 = std::max(0, t - 1), t1 = std::min(n - 1, t + 1);
        const double speed = t1 > t0 ? (at(t1, i) - at(t0, i)).head<2>().norm() / ((t1 - t0) * reference.dt_s) : 0.0;
        if (speed < slowest) slowest = speed, a = t;
      }
      if (slowest <= max_slide) {
        for (int t = s; t <= e; ++t) {
          if ((at(t, i) - at(a, i)).head<2>().norm() <= allowance) ok[static_cast<size_t>(t) * np + i] = 1;
        }
      }
      s = e + 1;
    }
  }
  return ok;
}

}  // namespace

Expected<InverseDynamicsResult> InverseDynamics(const Humanoid& humanoid, const mjModel* m, const Reference& reference,
                                                const InverseDynamicsOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  if (m->nq != humanoid.nq || m->nv != humanoid.nv || reference.qpos.rows() != m->nq) {
    return Error{"the model or reference does not belong to the humanoid"};
  }
  if (m->nv < 6 || m->jnt_type[0] != mjJNT_FREE) return Error{"inverse dynamics needs a free-floating root"};
  // The physics alone: no armature, damping or constraint forces.
  std::unique_ptr<mjModel, MjModelDeleter> mi(mj_copyModel(nullptr, m));
  if (!mi) return Error{"cannot copy the MuJoCo model"};
  for (int i = 0; i < mi->nv; ++i) {
    mi->dof_armature[i] = 0;
    mi->dof_damping[i] = 0;
  }
  for (int i = 0; i < mi->njnt; ++i) mi->jnt_stiffness[i] = 0;
  mi->opt.disableflags |= mjDSBL_CONSTRAINT;
  std::unique_ptr<mjData, MjDataDeleter> d(mj_makeData(mi.get()));
  if (!d) return Error{"cannot allocate MuJoCo data"};

  const int nv = m->nv;
  const double mass = humanoid.total_mass_kg;
  const double weight = mass * std::abs(m->opt.gravity[2]);
  const int edges = options.pyramid_edges;
  // Pyramid edge directions in the contact frame (floor normal +Z).
  std::vector<Eigen::Vector3d> edge_dirs;
  for (int j = 0; j < edges; ++j) {
    const double a = 2.0 * std::numbers::pi * j / edges;
    edge_dirs.push_back(Eigen::Vector3d(options.friction * std::cos(a), options.friction * std::sin(a), 1.0).normalized());
  }
  std::vector<const SolePoint*> points;
  for (const auto& sole : humanoid.soles) {
    for (const SolePoint& s : sole) points.push_back(&s);
  }
  const std::vector<char> settled = WithinSlipAllowance(mi.get(), d.get(), reference, points, humanoid.floor_height_m,
                                                        options.contact_band_m, options.max_slide_mps,
                                                        options.slip_allowance_m);

  NnlsOptions no;
  no.warm_start = false;  // the candidate set changes between frames
  NnlsSolver solver;
  solver.set_options(no);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, nv);
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>> jac_of;  // per candidate
  std::vector<std::vector<Eigen::Vector3d>> dirs_of;                              // per candidate
  std::vector<double> slide_of;                                                   // per candidate, m/s
  std::vector<double> slide_price;                                                // per column
  Eigen::MatrixXd A;
  Eigen::VectorXd x, joint_tau(nv - 6);
  InverseDynamicsResult out;
  std::vector<double> residuals;
  double tau_sq = 0, tau_peak = 0;
  double loaded_slide = 0;  // sum over frames and candidates of (f_z / m g) |v_xy| dt, m
  long tau_n = 0;
  for (int t = 0; t < reference.num_frames; t += options.frame_stride) {
    mju_copy(d->qpos, reference.qpos.col(t).data(), mi->nq);
    mju_copy(d->qvel, reference.qvel.col(t).data(), nv);
    mju_copy(d->qacc, reference.qacc.col(t).data(), nv);
    mj_inverse(mi.get(), d.get());
    const Eigen::Map<const Eigen::VectorXd> tau(d->qfrc_inverse, nv);
    if (!tau.allFinite()) return Error{"inverse dynamics is not finite at t = " + std::to_string(t * reference.dt_s) + " s"};

    // Contact candidates and their force directions (a pyramid's edges, or the one direction
    // a sliding point can push in), as columns on the root rows.
    jac_of.clear();
    dirs_of.clear();
    slide_of.clear();
    int sliding = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      const SolePoint* s = points[i];
      Eigen::Vector3d p = SolePointInWorld(d.get(), *s);
      if (p.z() - humanoid.floor_height_m > options.contact_band_m) continue;
      mj_jac(mi.get(), d.get(), jacp.data(), nullptr, p.data(), s->body_id);
      const Eigen::Vector3d v = jacp * reference.qvel.col(t);
      const double slide = v.head<2>().norm();
      if (slide <= options.max_slide_mps || settled[static_cast<size_t>(t) * points.size() + i]) {
        dirs_of.push_back(edge_dirs);
      } else if (options.kinetic_friction > 0) {
        const Eigen::Vector2d t_hat = v.head<2>() / slide;
        dirs_of.push_back(
            {Eigen::Vector3d(-options.kinetic_friction * t_hat.x(), -options.kinetic_friction * t_hat.y(), 1.0).normalized()});
        ++sliding;
      } else {
        continue;
      }
      jac_of.push_back(jacp);
      slide_of.push_back(slide);
    }
    const int k = static_cast<int>(jac_of.size());
    int columns = 0;
    for (const std::vector<Eigen::Vector3d>& dirs : dirs_of) columns += static_cast<int>(dirs.size());
    A.resize(6, columns);
    slide_price.clear();
    for (int c = 0, col = 0; c < k; ++c) {
      // A unit of load on a point sliding at s costs as much as a residual of slide_cost s.
      const double price = options.slide_cost_s_per_m * slide_of[static_cast<size_t>(c)];
      for (const Eigen::Vector3d& e : dirs_of[static_cast<size_t>(c)]) {
        A.col(col++) = jac_of[static_cast<size_t>(c)].leftCols(6).transpose() * e;
        slide_price.push_back(price * e.z() * price * e.z());
      }
    }
    const Eigen::VectorXd b = tau.head<6>();
    Eigen::VectorXd f_root = Eigen::VectorXd::Zero(6);
    Eigen::Vector3d contact_force = Eigen::Vector3d::Zero();
    joint_tau = tau.tail(nv - 6);
    if (k > 0) {
      NnlsSummary summary;
      if (Status st = solver.Solve(A, b, columns, slide_price, &x, &summary); !st) {
        return Error{"contact forces at t = " + std::to_string(t * reference.dt_s) + " s: " + st.error()};
      }
      f_root = A * x;
      for (int c = 0, col = 0; c < k; ++c) {
        Eigen::Vector3d f = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& e : dirs_of[static_cast<size_t>(c)]) f += x[col++] * e;
        contact_force += f;
        loaded_slide += std::max(0.0, f.z()) / weight * slide_of[static_cast<size_t>(c)] * reference.dt_s *
                        options.frame_stride;
        joint_tau -= jac_of[static_cast<size_t>(c)].rightCols(nv - 6).transpose() * f;
      }
    }
    const Eigen::Vector3d r_force = (b - f_root).head<3>();
    residuals.push_back(r_force.norm() / weight);
    for (int i = 0; i < nv - 6; ++i) {
      tau_sq += joint_tau[i] * joint_tau[i];
      tau_peak = std::max(tau_peak, std::abs(joint_tau[i]));
      ++tau_n;
    }
    InverseDynamicsFrame frame;
    frame.time_s = t * reference.dt_s;
    frame.contacts = k;
    frame.sliding = sliding;
    frame.residual_force = r_force;
    frame.contact_force = contact_force;
    frame.max_joint_torque_nm = joint_tau.size() ? joint_tau.cwiseAbs().maxCoeff() : 0.0;
    out.frames.push_back(frame);
  }
  double mean = 0;
  for (double r : residuals) mean += r;
  mean /= static_cast<double>(std::max<size_t>(1, residuals.size()));
  out.metrics.Set("id_residual_mean_bw", mean);
  out.metrics.Set("id_residual_p95_bw", Percentile(residuals, 0.95));
  out.metrics.Set("id_torque_rms_nm_per_kg", std::sqrt(tau_sq / static_cast<double>(std::max(1L, tau_n))) / mass);
  out.metrics.Set("id_torque_peak_nm_per_kg", tau_peak / mass);
  const double walked = WalkedDistance(reference);
  out.metrics.Set("id_loaded_slide_m_per_m", walked > 0 ? loaded_slide / walked : std::nan(""));
  return out;
}

}  // namespace gaitspace::physics
