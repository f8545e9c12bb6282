#include "gaitspace/physics/nnls.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace gaitspace::physics {
namespace {

// Added to the unit diagonal of the scaled normal matrix; see the top of nnls.h.
constexpr double kJitter = 1e-12;
// Smallest pivot of the free block's factor (scaled, unit diagonal) for which the free variables
// are eliminated (options.eliminate_free): its condition number stays below about 1e6.
constexpr double kMinFreePivot = 1e-3;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

const char* TerminationName(NnlsSummary::Termination t) {
  switch (t) {
    case NnlsSummary::Termination::kConverged:
      return "converged";
    case NnlsSummary::Termination::kStalled:
      return "NOT converged (stalled: entering variables rejected)";
    case NnlsSummary::Termination::kIterationLimit:
      return "NOT converged (iteration limit)";
  }
  return "?";
}

}  // namespace

bool NnlsOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (max_iterations < 0) {
    return fail("options.max_iterations must be >= 0 (0: automatic), got " + std::to_string(max_iterations));
  }
  if (!std::isfinite(tolerance) || !(tolerance > 0) || !(tolerance < 1)) {
    return fail("options.tolerance must be in (0, 1), got " + Num(tolerance));
  }
  if (!std::isfinite(regularization) || !(regularization >= 0)) {
    return fail("options.regularization must be finite and >= 0, got " + Num(regularization));
  }
  return true;
}

std::string NnlsSummary::BriefReport() const {
  return "NNLS: " + std::string(TerminationName(termination)) + " after " + std::to_string(iterations) + " iterations" +
         (warm_started ? " (warm start)" : "") + ", " + std::to_string(num_positive) + " of " +
         std::to_string(num_bounded) + " bounded variables positive, |Ax - b| " + Num(residual_norm) + ", cost " +
         Num(cost) + ", KKT violation " + Num(kkt_violation);
}

void NnlsSolver::Reserve(int m, int n) {
  if (gram_.rows() < n) {
    gram_.resize(n, n);
    factor_.resize(n, n);
    scale_.resize(n);
    rhs_.resize(n);
    y_.resize(n);
    z_.resize(n);
    work_.resize(n);
    correction_.resize(n);
    order_.resize(n);
    passive_.resize(n);
    rejected_.resize(n);
  }
  if (residual_.size() < m) residual_.resize(m);
}

void NnlsSolver::AddToFactor(int j) {
  const int p = p_;
  // New row l of the factor: L l = G(P, j), pivot sqrt(G(j, j) + jitter - |l|^2).
  for (int k = 0; k < p; ++k) work_(k) = gram_(order_[k], j);
  factor_.topLeftCorner(p, p).triangularView<Eigen::Lower>().solveInPlace(work_.head(p));
  // The Schur complement of a PSD matrix plus jitter I is >= jitter; clamp away rounding.
  const double d2 = std::max(gram_(j, j) + kJitter - work_.head(p).squaredNorm(), kJitter);
  factor_.row(p).head(p) = work_.head(p).transpose();
  factor_(p, p) = std::sqrt(d2);
  order_[p] = j;
  passive_[j] = 1;
  ++p_;
}

void NnlsSolver::RemoveFromFactor(int k) {
  const int p = p_;
  const int q = p - 1 - k;  // rows below the removed one
  // Deleting row and column k of G = L L^T leaves, for the trailing rows, L33 L33^T + l l^T
  // with l = L(k+1.., k): shift the rows up and the columns left, then a rank-one update.
  work_.head(q) = factor_.col(k).segment(k + 1, q);
  for (int i = k + 1; i < p; ++i) {
    for (int c = 0; c < k; ++c) factor_(i - 1, c) = factor_(i, c);
    for (int c = k + 1; c <= i; ++c) factor_(i - 1, c - 1) = factor_(i, c);
  }
  // Rank-one Cholesky update of the trailing q x q block by work_ (Givens-like, stable).
  for (int c = 0; c < q; ++c) {
    double& lcc = factor_(k + c, k + c);
    const double xc = work_(c);
    const double r = std::hypot(lcc, xc);
    const double cs = r / lcc;
    const double sn = xc / lcc;
    lcc = r;
    for (int i = c + 1; i < q; ++i) {
      double& lic = factor_(k + i, k + c);
      lic = (lic + sn * work_(i)) / cs;
      work_(i) = cs * work_(i) - sn * lic;
    }
  }
  passive_[order_[k]] = 0;
  for (int i = k + 1; i < p; ++i) order_[i - 1] = order_[i];
  --p_;
}

void NnlsSolver::SolvePassive() {
  const int p = p_;
  const auto l = factor_.topLeftCorner(p, p).triangularView<Eigen::Lower>();
  for (int k = 0; k < p; ++k) work_(k) = rhs_(order_[k]);
  l.solveInPlace(work_.head(p));
  l.adjoint().solveInPlace(work_.head(p));
  // One step of iterative refinement against the matrix without jitter: the jitter's bias
  // shrinks by jitter / (eigenvalue + jitter) in every eigendirection, so it is gone where the
  // subproblem is well determined, and the (near-)null directions, which the right-hand side
  // does not excite, stay put.
  for (int k = 0; k < p; ++k) {
    double s = rhs_(order_[k]);
    for (int i = 0; i < p; ++i) s -= gram_(order_[k], order_[i]) * work_(i);
    correction_(k) = s;
  }
  l.solveInPlace(correction_.head(p));
  l.adjoint().solveInPlace(correction_.head(p));
  for (int k = 0; k < p; ++k) z_(order_[k]) = work_(k) + correction_(k);
}

bool NnlsSolver::EliminateFree(int nb, int n) {
  const int nf = n - nb;
  if (free_factor_.rows() < nf || free_t_.cols() < nb) {
    free_factor_.resize(std::max<Eigen::Index>(free_factor_.rows(), nf), std::max<Eigen::Index>(free_factor_.cols(), nf));
    free_t_.resize(std::max<Eigen::Index>(free_t_.rows(), nf), std::max<Eigen::Index>(free_t_.cols(), nb));
    free_u_.resize(std::max<Eigen::Index>(free_u_.size(), nf));
  }
  // L_FF: Cholesky factor of the free block (unit diagonal after scaling) plus the jitter.
  auto l = free_factor_.topLeftCorner(nf, nf);
  l = gram_.block(nb, nb, nf, nf);
  l.diagonal().array() += kJitter;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(l);
  if (llt.info() != Eigen::Success) return false;
  // An ill-conditioned free block would make S = G_BB - T^T T lose digits to cancellation: the
  // plain path (free variables inside the passive factor) is kept for it.
  if (l.diagonal().minCoeff() < kMinFreePivot) return false;
  const auto lower = l.triangularView<Eigen::Lower>();
  auto t = free_t_.topLeftCorner(nf, nb);
  t = gram_.block(nb, 0, nf, nb);
  lower.solveInPlace(t);
  free_u_.head(nf) = rhs_.segment(nb, nf);
  lower.solveInPlace(free_u_.head(nf));
  // Reduced problem over the bounded variables: S = G_BB - T^T T, s = rhs_B - T^T u (both
  // triangles of S, as the passive factor and the refinement read either).
  auto g = gram_.topLeftCorner(nb, nb);
  g.noalias() -= t.transpose() * t;
  rhs_.head(nb).noalias() -= t.transpose() * free_u_.head(nf);
  return true;
}

void NnlsSolver::ComputeResidual(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
                                 int n) {
  work_.head(n) = scale_.head(n).cwiseProduct(y_.head(n));
  residual_.head(b.size()) = b;
  if (b.size() > 0 && n > 0) residual_.head(b.size()).noalias() -= A * work_.head(n);
}

Status NnlsSolver::Solve(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
                         int num_bounded, Eigen::VectorXd* x, NnlsSummary* summary) {
  return Solve(A, b, num_bounded, {}, x, summary);
}

Status NnlsSolver::Solve(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
                         int num_bounded, std::span<const double> weights, Eigen::VectorXd* x, NnlsSummary* summary) {
  return Solve(A, b, num_bounded, weights, {}, x, summary);
}

// One Solve's inputs (views, valid during the call) and the per-variable terms they define.
struct NnlsSolver::Problem {
  const Eigen::Ref<const Eigen::MatrixXd>& A;
  const Eigen::Ref<const Eigen::VectorXd>& b;
  int num_bounded;
  std::span<const double> weights, targets;
  double lambda_all;  // options.regularization

  int m() const { return static_cast<int>(A.rows()); }
  int n() const { return static_cast<int>(A.cols()); }
  // t_j: where the solve's own weight on j pulls it (0 without targets).
  double Target(int j) const { return targets.empty() ? 0.0 : targets[static_cast<size_t>(j)]; }
  // w_j t_j, the target term of the normal equations (the options' weight pulls to 0).
  double Pull(int j) const {
    return targets.empty() ? 0.0 : weights[static_cast<size_t>(j)] * targets[static_cast<size_t>(j)];
  }
  // lambda_j: the options' weight on every variable plus this solve's own weight on j.
  double Lambda(int j) const { return lambda_all + (weights.empty() ? 0.0 : weights[static_cast<size_t>(j)]); }
};

Status NnlsSolver::Validate(const Problem& q) const {
  std::string why;
  if (!options_.IsValid(&why)) return Error{why};
  const int m = q.m(), n = q.n();
  if (q.b.size() != m) {
    return Error{"A is " + std::to_string(m) + " x " + std::to_string(n) + " but b has " + std::to_string(q.b.size()) +
                 " rows"};
  }
  if (q.num_bounded < 0 || q.num_bounded > n) {
    return Error{"num_bounded = " + std::to_string(q.num_bounded) + " is outside [0, " + std::to_string(n) + "]"};
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) {
      if (!std::isfinite(q.A(i, j))) {
        return Error{"A(" + std::to_string(i) + ", " + std::to_string(j) + ") is not finite: " + Num(q.A(i, j))};
      }
    }
  }
  for (int i = 0; i < m; ++i) {
    if (!std::isfinite(q.b(i))) return Error{"b(" + std::to_string(i) + ") is not finite: " + Num(q.b(i))};
  }
  if (!q.weights.empty() && q.weights.size() != static_cast<size_t>(n)) {
    return Error{"A has " + std::to_string(n) + " columns but " + std::to_string(q.weights.size()) + " weights"};
  }
  for (size_t j = 0; j < q.weights.size(); ++j) {
    if (!std::isfinite(q.weights[j]) || !(q.weights[j] >= 0)) {
      return Error{"weight " + std::to_string(j) + " must be finite and >= 0, got " + Num(q.weights[j])};
    }
  }
  if (!q.targets.empty() && (q.weights.empty() || q.targets.size() != static_cast<size_t>(n))) {
    return Error{"A has " + std::to_string(n) + " columns but " + std::to_string(q.targets.size()) +
                 " targets (targets need weights)"};
  }
  for (size_t j = 0; j < q.targets.size(); ++j) {
    if (!std::isfinite(q.targets[j])) return Error{"target " + std::to_string(j) + " is not finite: " + Num(q.targets[j])};
  }
  return Status::Ok();
}

Expected<double> NnlsSolver::FormNormalEquations(const Problem& q) {
  const int m = q.m(), n = q.n();
  // Scaled normal equations. Only the lower triangle is computed, then mirrored.
  auto gram = gram_.topLeftCorner(n, n);
  gram.setZero();
  // (Eigen's products do not accept empty operands backed by null data.)
  if (m > 0 && n > 0) gram.selfadjointView<Eigen::Lower>().rankUpdate(q.A.transpose());
  for (int j = 0; j < n; ++j) {
    const double g = gram(j, j) + q.Lambda(j);
    if (!std::isfinite(g)) return Error{"A^T A overflows at column " + std::to_string(j) + ": rescale the problem"};
    scale_(j) = g > 0 ? 1 / std::sqrt(g) : 1.0;
    gram(j, j) = g;
  }
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) {
      gram(i, j) *= scale_(i) * scale_(j);
      gram(j, i) = gram(i, j);
    }
  }
  rhs_.head(n).setZero();
  if (m > 0 && n > 0) rhs_.head(n).noalias() = q.A.transpose() * q.b;
  for (int j = 0; j < n && !q.targets.empty(); ++j) rhs_(j) += q.Pull(j);
  rhs_.head(n).array() *= scale_.head(n).array();
  // |b| of the problem with the targets as rows: [A; diag(sqrt w)] x ~ [b; sqrt(w) t].
  double b_norm2 = q.b.squaredNorm();
  for (int j = 0; j < n && !q.targets.empty(); ++j) b_norm2 += q.Pull(j) * q.Target(j);
  return std::sqrt(b_norm2);
}

bool NnlsSolver::StartPassiveSet(int num_bounded, int n, bool reduced, int max_iterations, int* iterations) {
  p_ = 0;
  y_.head(n).setZero();
  std::fill_n(passive_.begin(), n, 0);
  std::fill_n(rejected_.begin(), n, 0);
  if (!reduced) {
    for (int j = num_bounded; j < n; ++j) AddToFactor(j);
  }
  const bool warm = options_.warm_start && last_n_ == n && last_num_bounded_ == num_bounded;
  if (warm) {
    for (int j = 0; j < num_bounded; ++j) {
      if (last_passive_[j]) AddToFactor(j);
    }
  }
  // Initial subproblem. Bounded variables of y_ are 0, so stepping towards z_ stays at y_ and
  // every warm-start variable with a non-positive value is dropped at once.
  SolvePassive();
  ++*iterations;
  for (;;) {
    bool dropped = false;
    for (int k = p_ - 1; k >= 0; --k) {
      if (order_[k] < num_bounded && !(z_(order_[k]) > 0)) {
        RemoveFromFactor(k);
        dropped = true;
      }
    }
    if (!dropped) break;
    if (*iterations >= max_iterations) break;
    SolvePassive();
    ++*iterations;
  }
  bool feasible_z = true;
  for (int k = 0; k < p_; ++k) feasible_z = feasible_z && (order_[k] >= num_bounded || z_(order_[k]) > 0);
  if (feasible_z) {
    for (int k = 0; k < p_; ++k) y_(order_[k]) = z_(order_[k]);
  } else {
    // Iteration limit inside the warm-start repair: z_ is not feasible, y_ = 0 is.
    for (int k = 0; k < p_; ++k) y_(order_[k]) = 0;
  }
  return feasible_z;
}

bool NnlsSolver::StepToFeasible(int num_bounded, int max_iterations, int* iterations) {
  for (;;) {
    double alpha = 1;
    int blocking = -1;
    for (int k = 0; k < p_; ++k) {
      const int j = order_[k];
      if (j < num_bounded && !(z_(j) > 0)) {
        const double a = y_(j) / (y_(j) - z_(j));
        if (a < alpha || blocking < 0) {
          alpha = a;
          blocking = j;
        }
      }
    }
    if (blocking < 0) {
      for (int k = 0; k < p_; ++k) y_(order_[k]) = z_(order_[k]);
      return true;
    }
    alpha = std::clamp(alpha, 0.0, 1.0);
    for (int k = 0; k < p_; ++k) {
      const int j = order_[k];
      y_(j) += alpha * (z_(j) - y_(j));
    }
    y_(blocking) = 0;
    for (int k = p_ - 1; k >= 0; --k) {
      const int j = order_[k];
      if (j < num_bounded && !(y_(j) > 0)) {
        y_(j) = 0;
        RemoveFromFactor(k);
      }
    }
    if (*iterations >= max_iterations) return false;
    SolvePassive();
    ++*iterations;
  }
}

NnlsSummary::Termination NnlsSolver::ActiveSetLoop(const Problem& q, bool reduced, double threshold, int max_iterations,
                                                   int* iterations) {
  const int m = q.m(), n = q.n(), nb = q.num_bounded;
  for (;;) {
    // Scaled negative gradient w_j = D_j a_j^T r for bounded variables at zero (x_j = 0 there);
    // with the free variables eliminated, w_B = s - S y_B (the free part is optimal for y_B).
    if (reduced) {
      work_.head(nb).noalias() = gram_.topLeftCorner(nb, nb).selfadjointView<Eigen::Lower>() * y_.head(nb);
    } else {
      ComputeResidual(q.A, q.b, n);
    }
    int enter = -1;
    double best = threshold;
    for (int j = 0; j < nb; ++j) {
      if (passive_[j] || rejected_[j]) continue;
      const double w = reduced ? rhs_(j) - work_(j) : scale_(j) * (q.A.col(j).dot(residual_.head(m)) + q.Pull(j));
      if (w > best) {
        best = w;
        enter = j;
      }
    }
    if (enter < 0) {
      bool any_rejected = false;
      for (int j = 0; j < nb; ++j) any_rejected = any_rejected || rejected_[j];
      return any_rejected ? NnlsSummary::Termination::kStalled : NnlsSummary::Termination::kConverged;
    }
    if (*iterations >= max_iterations) return NnlsSummary::Termination::kIterationLimit;
    AddToFactor(enter);
    SolvePassive();
    ++*iterations;
    if (!(z_(enter) > 0)) {
      // Lawson & Hanson's anti-cycling rule: a variable that would leave at once (rounding:
      // its gradient said it should grow) is rejected until the passive set changes.
      RemoveFromFactor(p_ - 1);
      rejected_[enter] = 1;
      continue;
    }
    std::fill_n(rejected_.begin(), n, 0);
    // Inner loop: step from y_ towards z_ until z_ is feasible.
    if (!StepToFeasible(nb, max_iterations, iterations)) return NnlsSummary::Termination::kIterationLimit;
  }
}

void NnlsSolver::RecoverFree(int nb, int n) {
  // The free variables of the final iterate: y_F = L_FF^-T (u - T y_B).
  work_.head(n - nb) = free_u_.head(n - nb);
  work_.head(n - nb).noalias() -= free_t_.topLeftCorner(n - nb, nb) * y_.head(nb);
  free_factor_.topLeftCorner(n - nb, n - nb).triangularView<Eigen::Lower>().adjoint().solveInPlace(work_.head(n - nb));
  y_.segment(nb, n - nb) = work_.head(n - nb);
}

Status NnlsSolver::Report(const Problem& q, double b_norm, NnlsSummary* summary) {
  const int m = q.m(), n = q.n();
  ComputeResidual(q.A, q.b, n);
  double kkt = 0;
  for (int j = 0; j < n; ++j) {
    const double xj = scale_(j) * y_(j);
    const double g = -scale_(j) * (q.A.col(j).dot(residual_.head(m)) - q.Lambda(j) * xj + q.Pull(j));
    kkt = std::max(kkt, j < q.num_bounded && !(y_(j) > 0) ? std::max(0.0, -g) : std::abs(g));
  }
  const double residual_norm = residual_.head(m).norm();
  double penalty = 0;  // sum_j lambda_j x_j^2
  for (int j = 0; j < n; ++j) {
    const double xj = scale_(j) * y_(j);
    penalty += q.lambda_all * xj * xj;
    if (!q.weights.empty()) penalty += q.weights[static_cast<size_t>(j)] * (xj - q.Target(j)) * (xj - q.Target(j));
  }
  if (!std::isfinite(residual_norm) || !std::isfinite(penalty) || !y_.head(n).allFinite()) {
    return Error{"NNLS numerical failure: non-finite iterate after " + std::to_string(summary->iterations) +
                 " iterations"};
  }
  summary->converged = summary->termination == NnlsSummary::Termination::kConverged;
  summary->num_bounded = q.num_bounded;
  for (int j = 0; j < q.num_bounded; ++j) summary->num_positive += y_(j) > 0 ? 1 : 0;
  summary->residual_norm = residual_norm;
  summary->cost = residual_norm * residual_norm + penalty;
  summary->kkt_violation = b_norm > 0 ? kkt / b_norm : kkt;
  return Status::Ok();
}

Status NnlsSolver::Solve(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
                         int num_bounded, std::span<const double> weights, std::span<const double> targets,
                         Eigen::VectorXd* x, NnlsSummary* summary) {
  assert(x != nullptr && summary != nullptr);
  *summary = NnlsSummary{};
  const Problem q{A, b, num_bounded, weights, targets, options_.regularization};
  // 0. Check the inputs.
  if (Status st = Validate(q); !st) return st;
  const int m = q.m(), n = q.n(), nb = num_bounded;
  Reserve(m, n);
  const int max_iterations = options_.max_iterations > 0 ? options_.max_iterations : 3 * n + 10;
  // 1. The scaled normal equations, and the free variables eliminated when that is well posed.
  Expected<double> b_norm = FormNormalEquations(q);
  if (!b_norm) return std::move(b_norm).take_error();
  const double threshold = options_.tolerance * *b_norm;
  const bool reduced = options_.eliminate_free && nb > 0 && nb < n && EliminateFree(nb, n);
  // 2. The first passive set (the free variables, and the warm start's), made feasible.
  summary->warm_started = options_.warm_start && last_n_ == n && last_num_bounded_ == num_bounded;
  int iterations = 0;
  const bool feasible = StartPassiveSet(nb, n, reduced, max_iterations, &iterations);
  // 3. Lawson & Hanson's active-set iterations.
  summary->termination = feasible ? ActiveSetLoop(q, reduced, threshold, max_iterations, &iterations)
                                  : NnlsSummary::Termination::kIterationLimit;
  summary->iterations = iterations;
  summary->free_eliminated = reduced;
  // 4. The free variables back, then 5. the report on the final iterate.
  if (reduced) RecoverFree(nb, n);
  if (Status st = Report(q, *b_norm, summary); !st) return st;
  x->resize(n);
  *x = scale_.head(n).cwiseProduct(y_.head(n));
  last_passive_.resize(std::max<size_t>(last_passive_.size(), static_cast<size_t>(n)));
  for (int j = 0; j < n; ++j) last_passive_[j] = j < num_bounded && y_(j) > 0 ? 1 : 0;
  last_n_ = n;
  last_num_bounded_ = num_bounded;
  return Status::Ok();
}

}  // namespace gaitspace::physics
