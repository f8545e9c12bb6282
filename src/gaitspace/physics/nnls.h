// Bounded linear least squares: non-negative least squares with free (signed) variables.
//
// Problem (DESIGN §4, contact-consistent inverse dynamics and whole-body tracking), for A
// (m x n), b (m), weights lambda_j >= 0 and the first num_bounded variables bounded:
//
//   minimise |A x - b|^2 + sum_j lambda_j x_j^2   subject to x_i >= 0 for i < num_bounded,
//
// the other n - num_bounded variables free; lambda_j = options.regularization + the solve's own
// weight on variable j (none by default). The bounded variables are friction-pyramid edge
// coefficients (non-negative combinations of the edges stay inside the friction cone), the free
// ones signed residual wrench columns. Callers order their columns bounded first.
//
// Method: Lawson & Hanson, "Solving Least Squares Problems" (1974), ch. 23, algorithm NNLS,
// with free variables that start in the passive set P and never leave it (so no bound is ever
// imposed on them). Each iteration adds to P the bounded variable at zero whose (scaled)
// negative gradient is largest, solves the least-squares subproblem on P, and, while a bounded
// variable of the subproblem solution is <= 0, steps back to the boundary along the segment and
// drops the variables that reach zero. Termination: the objective decreases strictly between
// additions, so no passive set repeats in exact arithmetic; in floating point a variable that
// enters with a non-positive subproblem value is rejected until P changes (Lawson & Hanson's
// anti-cycling rule), and an iteration cap stops the rest (summary.converged is then false and x
// is the last feasible iterate).
//
// Subproblems: Cholesky factor of the Jacobi-scaled normal matrix D (A^T A + Lambda) D (Lambda =
// diag(lambda_j), D = diag(1 / sqrt(|a_j|^2 + lambda_j))) restricted to P, updated in place: a
// variable is added by one triangular solve, one is removed by shifting the factor and a rank-one
// update of the trailing block, both O(|P|^2), so an iteration costs O(m n + |P|^2) after the
// O(m n^2) normal matrix. A jitter of 1e-12 is added to the unit diagonal of the scaled matrix: it
// bounds the condition number of every factored block by about 1e12, so linearly dependent columns
// (contact edges often are; free columns may be) give a finite, near-minimum-norm subproblem
// solution instead of a breakdown. One step of iterative refinement against the matrix without
// jitter follows each solve; it shrinks the jitter's bias by jitter / (eigenvalue + jitter) in each
// eigendirection (so it vanishes where the subproblem is well determined) and leaves the null
// directions of dependent columns alone. (In exact arithmetic a column enters only with a positive
// gradient, so it is independent of the passive ones; the jitter matters for rounding and for
// dependent free columns.) Gradients are computed from the residual b - A x, not from the normal
// matrix, to avoid squaring its rounding error.
//
// Warm start: consecutive frames / control steps give similar problems. With
// options.warm_start, a solve starts from the final passive set of the previous solve on the same
// solver if that had the same n and num_bounded (else it starts cold): bounded variables whose
// subproblem value is <= 0 are dropped first, then the usual iterations run. The answer is the
// same as from a cold start (up to rounding, and exactly the same solution set when it is unique).
//
// Eliminating the free variables (options.eliminate_free): the free variables F are always in
// P, and for any y_B their optimum is affine in it, so they can be solved out first. With
// L_FF L_FF^T = G_FF + jitter I, T = L_FF^-1 G_FB and u = L_FF^-1 rhs_F, the bounded variables
// solve the reduced problem S = G_BB - T^T T, s = rhs_B - T^T u by the same iterations (the
// gradients then come from S: w_B = s - S y_B), and y_F = L_FF^-T (u - T y_B) at the end. Each
// iteration then costs O(|P_B|^2) instead of O((|F| + |P_B|)^2). A free block whose factor has
// a pivot below 1e-3 (condition above ~1e6) is not eliminated: the plain path is taken.
//
// Workspace is kept in the solver and only grows, so repeated solves of problems no larger than
// the largest seen do not allocate.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gaitspace/base/expected.h"

namespace gaitspace::physics {

struct NnlsOptions {
  // Subproblem solves allowed per Solve, >= 0; 0 picks 3 n + 10 (Lawson & Hanson's NNLS uses an
  // iteration limit of 3 n; the 10 covers the initial and warm-start solves of tiny problems).
  int max_iterations = 0;
  // In (0, 1). A bounded variable at zero enters the passive set only when its scaled negative
  // gradient (a_j^T r - lambda_j x_j) / sqrt(|a_j|^2 + lambda_j), r = b - A x, exceeds tolerance |b|;
  // the solve has converged when none does.
  double tolerance = 1e-10;
  double regularization = 0;  // lambda >= 0, Tikhonov weight on |x|^2 (all variables)
  bool warm_start = false;    // start from the previous solve's passive set (see top of file)
  // Eliminate the free variables before the active-set iterations (see top of file): the
  // iterations then factor only the bounded passive variables. The same answer up to rounding;
  // worth it when the free variables are many (the whole-body tracker's accelerations).
  bool eliminate_free = false;
  // False, with a message naming the bad field, when a field is out of range.
  bool IsValid(std::string* error) const;
};

struct NnlsSummary {
  enum class Termination {
    kConverged,       // no bounded variable at zero has a gradient beyond the tolerance
    kStalled,         // such variables exist but each entered with a non-positive value (rounding)
    kIterationLimit,  // options.max_iterations subproblem solves ran out
  };
  Termination termination = Termination::kIterationLimit;
  bool converged = false;     // termination == kConverged
  bool warm_started = false;  // the previous passive set was used
  bool free_eliminated = false;  // options.eliminate_free took effect (not ill-conditioned)
  int iterations = 0;         // subproblem solves (each one add or one removal step)
  int num_bounded = 0;        // bounded variables
  int num_positive = 0;       // bounded variables > 0 in x (the passive bounded set)
  double residual_norm = 0;   // |A x - b|
  double cost = 0;            // |A x - b|^2 + sum_j lambda_j x_j^2 (targets: lambda_j (x_j - t_j)^2)
  // Largest KKT violation, relative to |b| (0 when b = 0): over free and positive variables
  // |g_j|, over bounded variables at zero max(0, -g_j), with g_j the scaled gradient
  // (A^T (A x - b) + Lambda x)_j / sqrt(|a_j|^2 + lambda_j).
  double kkt_violation = 0;
  std::string BriefReport() const;  // one line
};

// Holds the workspace and the warm-start memory. Not thread-safe: one solver per worker.
class NnlsSolver {
 public:
  explicit NnlsSolver(const NnlsOptions& options = NnlsOptions()) : options_(options) {}

  const NnlsOptions& options() const { return options_; }
  void set_options(const NnlsOptions& options) { options_ = options; }
  // Forgets the passive set remembered for warm starts.
  void ForgetWarmStart() { last_n_ = -1; }

  // Solves the problem at the top of the file for A (m x n) and b (m), with variables
  // [0, num_bounded) bounded and [num_bounded, n) free; *x is resized to n and receives the
  // solution (x_i >= 0 exactly for bounded i), *summary the report. Not converging within the
  // iteration cap is not an error: x is then feasible and finite and summary->converged false.
  // Errors (x left unchanged): invalid options, b.size() != m, num_bounded outside [0, n], a
  // non-finite entry of A or b, A^T A overflowing, or a non-finite result.
  Status Solve(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b, int num_bounded,
               Eigen::VectorXd* x, NnlsSummary* summary);
  // The same with a Tikhonov weight of its own on each variable (`weights`: n entries, finite,
  // >= 0, added to options.regularization), e.g. a price on loading a sliding contact. Errors
  // also for a wrong count or a bad weight (named by index).
  Status Solve(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b, int num_bounded,
               std::span<const double> weights, Eigen::VectorXd* x, NnlsSummary* summary);
  // The same with each weight pulling its variable to a target instead of 0: the cost term is
  // w_j (x_j - t_j)^2 (`targets`: n finite entries, or empty for 0). Equal to appending the rows
  // sqrt(w_j) x_j ~ sqrt(w_j) t_j to A and b, without their cost in the normal matrix: the
  // whole-body tracker's diagonal tracking rows. summary.residual_norm is |A x - b| alone; cost,
  // tolerance and KKT use the problem with those rows.
  Status Solve(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b, int num_bounded,
               std::span<const double> weights, std::span<const double> targets, Eigen::VectorXd* x,
               NnlsSummary* summary);

 private:
  void Reserve(int m, int n);
  void AddToFactor(int j);       // appends variable j to the passive set
  void RemoveFromFactor(int k);  // removes the k-th passive variable (factor order)
  void SolvePassive();           // z_ on the passive set from the factor
  void ComputeResidual(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
                       int n);  // residual_ = b - A D y_
  // Replaces gram_ and rhs_ on the bounded variables [0, nb) by the reduced problem with the
  // free ones [nb, n) eliminated; false (nothing changed) if the free block is ill-conditioned.
  bool EliminateFree(int nb, int n);

  // The phases of Solve, in order.
  struct Problem;
  Status Validate(const Problem& q) const;
  // gram_, scale_ and rhs_; returns |b| of the problem with the target rows.
  Expected<double> FormNormalEquations(const Problem& q);
  // The free (unless reduced) and warm-start variables in P, then dropped until z_ is feasible;
  // false when the iteration cap came first (y_ = 0 then).
  bool StartPassiveSet(int num_bounded, int n, bool reduced, int max_iterations, int* iterations);
  // The outer loop: the most violating variable enters until none does or the cap is hit.
  NnlsSummary::Termination ActiveSetLoop(const Problem& q, bool reduced, double threshold, int max_iterations,
                                         int* iterations);
  // The inner loop: steps from y_ towards z_, dropping blocking variables, until z_ is
  // feasible (true) or the cap is hit (false).
  bool StepToFeasible(int num_bounded, int max_iterations, int* iterations);
  void RecoverFree(int nb, int n);  // y_F from y_B after EliminateFree
  // Residual, cost and KKT violation of the final iterate into *summary; an error if not finite.
  Status Report(const Problem& q, double b_norm, NnlsSummary* summary);

  NnlsOptions options_;
  // Workspace, capacity >= the largest problem seen; only the leading (n x n), n or m part is used.
  Eigen::MatrixXd gram_;        // (n x n) D (A^T A + Lambda) D, both triangles
  Eigen::MatrixXd factor_;      // (p x p) lower Cholesky factor of gram_(P, P) + jitter I, P in order_
  Eigen::VectorXd scale_;       // (n) D
  Eigen::VectorXd rhs_;         // (n) D A^T b
  Eigen::VectorXd y_;           // (n) current feasible iterate in scaled variables, x = D y
  Eigen::VectorXd z_;           // (n) subproblem solution (valid on P)
  Eigen::VectorXd work_;        // (n) scratch
  Eigen::VectorXd correction_;  // (n) iterative refinement step
  Eigen::VectorXd residual_;    // (m) b - A x
  Eigen::MatrixXd free_factor_;  // (nf x nf) L_FF, Cholesky factor of the free block + jitter I
  Eigen::MatrixXd free_t_;       // (nf x nb) T = L_FF^-1 G_FB
  Eigen::VectorXd free_u_;       // (nf) u = L_FF^-1 rhs_F
  std::vector<int> order_;      // (n) passive variables in factor order, first p_ used
  std::vector<char> passive_;   // (n) 1 when in P
  std::vector<char> rejected_;  // (n) 1 when rejected by the anti-cycling rule until P changes
  int p_ = 0;                   // |P|
  // Warm start memory: passive set at the end of the last successful solve.
  std::vector<char> last_passive_;  // (last_n_)
  int last_n_ = -1;
  int last_num_bounded_ = -1;
};

}  // namespace gaitspace::physics
