// Bounded least squares (nnls.h): invalid options and inputs first, then problems with known
// answers, then properties (KKT conditions, agreement with brute-force enumeration of active
// sets, warm start, determinism) and contact-like problems from DESIGN §4.
#include "gaitspace/physics/nnls.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/QR>

#include "non_finite.h"

namespace gaitspace::physics {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Uniform samples in [-1, 1] from a fixed-seed engine (same on every standard library).
class Rng {
 public:
  explicit Rng(unsigned seed) : engine_(seed) {}
  double Uniform() { return 2.0 * static_cast<double>(engine_()) / 4294967295.0 - 1.0; }
  int Int(int lo, int hi) { return lo + static_cast<int>(engine_() % static_cast<unsigned>(hi - lo + 1)); }
  Eigen::MatrixXd Matrix(int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int j = 0; j < cols; ++j) {
      for (int i = 0; i < rows; ++i) m(i, j) = Uniform();
    }
    return m;
  }
  Eigen::VectorXd Vector(int n) { return Matrix(n, 1); }

 private:
  std::mt19937 engine_;
};

// m x n with orthonormal columns (m >= n).
Eigen::MatrixXd Orthonormal(int m, int n, Rng& rng) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(rng.Matrix(m, n));
  return qr.householderQ() * Eigen::MatrixXd::Identity(m, n);
}

struct Problem {
  Eigen::MatrixXd a;  // (m x n)
  Eigen::VectorXd b;  // (m)
  int num_bounded = 0;
  double lambda = 0;
};

// Random problems of several kinds: Gaussian-like, rank deficient, duplicated and opposed
// columns (as friction-pyramid edges are), wide, badly scaled columns; b either a noisy
// combination with some zero weights (active bounds likely) or arbitrary.
Problem RandomProblem(Rng& rng, int max_m, int max_n, int kind) {
  Problem p;
  const int m = rng.Int(1, max_m);
  const int n = rng.Int(1, max_n);
  p.num_bounded = rng.Int(0, n);
  if (kind == 1 && std::min(m, n) > 1) {
    const int r = rng.Int(1, std::min(m, n) - 1);
    p.a = rng.Matrix(m, r) * rng.Matrix(r, n);
  } else {
    p.a = rng.Matrix(m, n);
  }
  if (kind == 2 && n > 1) {
    for (int k = 0; k < 1 + n / 4; ++k) {
      const int from = rng.Int(0, n - 1);
      const int to = rng.Int(0, n - 1);
      p.a.col(to) = (k % 2 ? -1.0 : 1.0) * p.a.col(from);
    }
  }
  if (kind == 3) {
    for (int j = 0; j < n; ++j) p.a.col(j) *= std::pow(10.0, 3 * rng.Uniform());
  }
  if (kind == 4) {  // a single nonzero column
    p.a.setZero();
    p.a.col(rng.Int(0, n - 1)) = rng.Vector(m);
  }
  if (rng.Uniform() > 0) {
    Eigen::VectorXd x = rng.Vector(n);
    p.b = p.a * x + 0.1 * rng.Vector(m);
  } else {
    p.b = rng.Vector(m);
  }
  p.lambda = rng.Uniform() > 0.6 ? 0.01 * (1 + rng.Uniform()) : 0.0;
  return p;
}

double Cost(const Problem& p, const Eigen::VectorXd& x) {
  return (p.a * x - p.b).squaredNorm() + p.lambda * x.squaredNorm();
}

// KKT conditions of the problem, with the gradient of each variable scaled by its column norm
// and compared with tol |b|.
testing::AssertionResult SatisfiesKkt(const Problem& p, const Eigen::VectorXd& x, double tol) {
  const int n = static_cast<int>(p.a.cols());
  if (x.size() != n) return testing::AssertionFailure() << "x has size " << x.size() << ", want " << n;
  if (!x.allFinite()) return testing::AssertionFailure() << "x is not finite";
  const Eigen::VectorXd g = p.a.transpose() * (p.a * x - p.b) + p.lambda * x;
  const double limit = tol * std::max(p.b.norm(), 1e-300);
  for (int j = 0; j < n; ++j) {
    const double col = std::sqrt(p.a.col(j).squaredNorm() + p.lambda);
    const double gj = col > 0 ? g(j) / col : g(j);
    if (j < p.num_bounded && x(j) < 0) return testing::AssertionFailure() << "x(" << j << ") = " << x(j) << " < 0";
    if (j < p.num_bounded && x(j) == 0) {
      if (gj < -limit) return testing::AssertionFailure() << "active x(" << j << ") has gradient " << gj;
    } else if (std::abs(gj) > limit) {
      return testing::AssertionFailure() << (j < p.num_bounded ? "positive" : "free") << " x(" << j << ") = " << x(j)
                                         << " has gradient " << gj << " (limit " << limit << ")";
    }
  }
  return testing::AssertionSuccess();
}

// Minimum cost over every choice of bounded support S: least squares on S and the free
// columns (minimum norm, so rank deficiency is fine), kept when feasible. The optimum has a
// support among them, so this is the optimal cost. Tikhonov by augmented rows.
struct BruteForce {
  double cost = kInf;
  Eigen::VectorXd x;
};

// |A x - b|^2 + lambda |x|^2 is the plain problem for [A; sqrt(lambda) I], [b; 0].
std::pair<Eigen::MatrixXd, Eigen::VectorXd> Augmented(const Problem& p) {
  const Eigen::Index m = p.a.rows(), n = p.a.cols();
  Eigen::MatrixXd a(m + n, n);
  a << p.a, std::sqrt(p.lambda) * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m + n);
  b.head(m) = p.b;
  return {a, b};
}

BruteForce SolveByEnumeration(const Problem& p) {
  const int n = static_cast<int>(p.a.cols());
  const auto [a, b] = Augmented(p);
  BruteForce best;
  for (unsigned mask = 0; mask < (1u << p.num_bounded); ++mask) {
    std::vector<int> cols;
    for (int j = 0; j < n; ++j) {
      if (j >= p.num_bounded || (mask >> j) & 1u) cols.push_back(j);
    }
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    if (!cols.empty()) {
      Eigen::MatrixXd sub(a.rows(), static_cast<int>(cols.size()));
      for (size_t k = 0; k < cols.size(); ++k) sub.col(static_cast<int>(k)) = a.col(cols[k]);
      const Eigen::VectorXd z = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(sub).solve(b);
      for (size_t k = 0; k < cols.size(); ++k) x(cols[k]) = z(static_cast<int>(k));
    }
    bool feasible = true;
    for (int j = 0; j < p.num_bounded; ++j) feasible = feasible && x(j) >= 0;
    if (!feasible) continue;
    const double cost = (a * x - b).squaredNorm();
    if (cost < best.cost) best = {cost, x};
  }
  return best;
}

NnlsOptions WithLambda(double lambda) {
  NnlsOptions options;
  options.regularization = lambda;
  return options;
}

// ---------------------------------------------------------------------------------------------
// Invalid options and inputs.

TEST(NnlsOptionsTest, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(NnlsOptions().IsValid(&why)) << why;
  EXPECT_TRUE(NnlsOptions().IsValid(nullptr));
}

TEST(NnlsOptionsTest, RejectsEachOutOfRangeFieldByName) {
  struct Case {
    NnlsOptions options;
    std::string field;
  };
  std::vector<Case> cases;
  auto add = [&](auto set, const std::string& field) {
    NnlsOptions o;
    set(o);
    cases.push_back({o, field});
  };
  add([](NnlsOptions& o) { o.max_iterations = -1; }, "max_iterations");
  for (double t : {0.0, -1e-9, 1.0, 2.0, kNaN, kInf}) {
    add([t](NnlsOptions& o) { o.tolerance = t; }, "tolerance");
  }
  for (double r : {-1e-12, kNaN, kInf, -kInf}) {
    add([r](NnlsOptions& o) { o.regularization = r; }, "regularization");
  }
  for (const Case& c : cases) {
    std::string why;
    EXPECT_FALSE(c.options.IsValid(&why)) << c.field;
    EXPECT_THAT(why, HasSubstr(c.field)) << why;
    EXPECT_FALSE(c.options.IsValid(nullptr));
    // Solve checks the options first and leaves x alone.
    NnlsSolver solver(c.options);
    Eigen::VectorXd x = Eigen::VectorXd::Constant(2, 7.0);
    NnlsSummary summary;
    const Status status = solver.Solve(Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Ones(2), 2, &x, &summary);
    EXPECT_FALSE(status.ok());
    EXPECT_THAT(status.error(), HasSubstr(c.field)) << status.error();
    EXPECT_EQ(x, Eigen::VectorXd::Constant(2, 7.0));
  }
}

TEST(NnlsSolverTest, RejectsInconsistentOrNonFiniteInputAndLeavesXAlone) {
  Rng rng(1);
  const Eigen::MatrixXd a = rng.Matrix(5, 3);
  const Eigen::VectorXd b = rng.Vector(5);
  struct Case {
    Eigen::MatrixXd a;
    Eigen::VectorXd b;
    int num_bounded;
    std::string expect;
  };
  Eigen::MatrixXd a_nan = a, a_inf = a, a_huge = a;
  a_nan(2, 1) = kNaN;
  a_inf(4, 2) = -kInf;
  a_huge.col(0).setConstant(1e200);  // finite, but A^T A overflows
  Eigen::VectorXd b_inf = b;
  b_inf(3) = kInf;
  const std::vector<Case> cases = {
      {a, rng.Vector(4), 3, "b has 4 rows"},
      {a, b, -1, "num_bounded = -1"},
      {a, b, 4, "num_bounded = 4"},
      {a_nan, b, 3, "A(2, 1)"},
      {a_inf, b, 3, "A(4, 2)"},
      {a, b_inf, 3, "b(3)"},
      {a_huge, b, 3, "overflow"},
  };
  NnlsSolver solver;
  for (const Case& c : cases) {
    Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 7.0);
    NnlsSummary summary;
    const Status status = solver.Solve(c.a, c.b, c.num_bounded, &x, &summary);
    ASSERT_FALSE(status.ok()) << c.expect;
    EXPECT_THAT(status.error(), HasSubstr(c.expect)) << status.error();
    EXPECT_THAT(status.error(), Not(HasSubstr("\n")));
    EXPECT_EQ(x, Eigen::VectorXd::Constant(3, 7.0));
  }
}

// ---------------------------------------------------------------------------------------------
// Known answers.

TEST(NnlsSolverTest, FeasibleUnconstrainedOptimumIsReturnedWithEveryVariablePositive) {
  Rng rng(2);
  const Eigen::MatrixXd a = rng.Matrix(20, 8);
  const Eigen::VectorXd x_true = rng.Vector(8).cwiseAbs().array() + 0.1;
  const Eigen::VectorXd b = a * x_true;
  NnlsSolver solver;
  Eigen::VectorXd x;
  NnlsSummary summary;
  ASSERT_TRUE(solver.Solve(a, b, 8, &x, &summary).ok());
  EXPECT_TRUE(summary.converged) << summary.BriefReport();
  EXPECT_EQ(summary.num_positive, 8);
  EXPECT_LT((x - x_true).norm(), 1e-10 * x_true.norm());
  EXPECT_LT(summary.residual_norm, 1e-10 * b.norm());
}

TEST(NnlsSolverTest, OrthonormalColumnsGiveTheClippedProjection) {
  // With Q^T Q = I the problem separates: x_j = max(q_j^T b, 0) / (1 + lambda) for bounded j
  // and q_j^T b / (1 + lambda) for free j.
  Rng rng(3);
  for (double lambda : {0.0, 0.5}) {
    for (int num_bounded : {0, 3, 6}) {
      const Eigen::MatrixXd q = Orthonormal(9, 6, rng);
      const Eigen::VectorXd b = rng.Vector(9);
      const Eigen::VectorXd proj = q.transpose() * b;
      Eigen::VectorXd expected = proj / (1 + lambda);
      for (int j = 0; j < num_bounded; ++j) expected(j) = std::max(expected(j), 0.0);
      NnlsSolver solver(WithLambda(lambda));
      Eigen::VectorXd x;
      NnlsSummary summary;
      ASSERT_TRUE(solver.Solve(q, b, num_bounded, &x, &summary).ok());
      EXPECT_TRUE(summary.converged) << summary.BriefReport();
      EXPECT_LT((x - expected).norm(), 1e-12) << "lambda " << lambda << " bounded " << num_bounded;
      for (int j = 0; j < num_bounded; ++j) {
        if (expected(j) == 0) {
          EXPECT_EQ(x(j), 0.0);  // exactly on the bound
        }
      }
    }
  }
}

TEST(NnlsSolverTest, SingleActiveBound) {
  // b = Q (1, -2, 3, 0.5): only the second variable wants to be negative.
  Rng rng(4);
  const Eigen::MatrixXd q = Orthonormal(7, 4, rng);
  const Eigen::Vector4d c(1, -2, 3, 0.5);
  NnlsSolver solver;
  Eigen::VectorXd x;
  NnlsSummary summary;
  ASSERT_TRUE(solver.Solve(q, q * c, 4, &x, &summary).ok());
  EXPECT_TRUE(summary.converged);
  EXPECT_EQ(summary.num_positive, 3);
  EXPECT_EQ(x(1), 0.0);
  EXPECT_LT((x - Eigen::Vector4d(1, 0, 3, 0.5)).norm(), 1e-12);
  EXPECT_NEAR(summary.residual_norm, 2.0, 1e-12);
  EXPECT_THAT(summary.BriefReport(), HasSubstr("converged"));
}

TEST(NnlsSolverTest, ZeroRightHandSideAndEmptyProblems) {
  Rng rng(5);
  NnlsSolver solver;
  Eigen::VectorXd x;
  NnlsSummary summary;
  ASSERT_TRUE(solver.Solve(rng.Matrix(6, 5), Eigen::VectorXd::Zero(6), 3, &x, &summary).ok());
  EXPECT_TRUE(summary.converged);
  EXPECT_EQ(x, Eigen::VectorXd::Zero(5));
  // No variables: x is empty, the residual is b.
  const Eigen::VectorXd b = rng.Vector(4);
  ASSERT_TRUE(solver.Solve(Eigen::MatrixXd(4, 0), b, 0, &x, &summary).ok());
  EXPECT_EQ(x.size(), 0);
  EXPECT_TRUE(summary.converged);
  EXPECT_DOUBLE_EQ(summary.residual_norm, b.norm());
  // No rows: nothing to fit, x = 0.
  ASSERT_TRUE(solver.Solve(Eigen::MatrixXd(0, 3), Eigen::VectorXd(0), 1, &x, &summary).ok());
  EXPECT_EQ(x, Eigen::VectorXd::Zero(3));
  EXPECT_TRUE(summary.converged);
}

TEST(NnlsSolverTest, TikhonovEqualsAugmentedRows) {
  // |A x - b|^2 + lambda |x|^2 is the plain problem for [A; sqrt(lambda) I], [b; 0].
  Rng rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    Problem p = RandomProblem(rng, 12, 10, trial % 5);
    p.lambda = 0.3;
    const auto [a, b] = Augmented(p);
    NnlsSolver tikhonov(WithLambda(p.lambda)), plain;
    Eigen::VectorXd x1, x2;
    NnlsSummary s1, s2;
    ASSERT_TRUE(tikhonov.Solve(p.a, p.b, p.num_bounded, &x1, &s1).ok());
    ASSERT_TRUE(plain.Solve(a, b, p.num_bounded, &x2, &s2).ok());
    EXPECT_LT((x1 - x2).norm(), 1e-9 * (1 + x2.norm())) << "trial " << trial;
    EXPECT_NEAR(s1.cost, s2.cost, 1e-10 * (1 + s2.cost));
  }
}

TEST(NnlsSolverTest, WeightsAndTargetsEqualAugmentedRows) {
  // |A x - b|^2 + lambda |x|^2 + sum_j w_j (x_j - t_j)^2 is the plain problem for
  // [A; sqrt(lambda) I; diag(sqrt w)], [b; 0; sqrt(w) t], with and without the elimination;
  // every 4th trial has no targets (t = 0, the weights-only overload).
  Rng rng(19);
  for (int trial = 0; trial < 40; ++trial) {
    Problem p = RandomProblem(rng, 12, 10, trial % 5);
    p.lambda = trial % 2 ? 0.3 : 0.0;
    const int m = static_cast<int>(p.a.rows());
    const int n = static_cast<int>(p.a.cols());
    std::vector<double> w(static_cast<size_t>(n)), t(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) {
      w[static_cast<size_t>(j)] = j % 3 == 0 ? 0.0 : 2.0 * std::abs(rng.Vector(1)(0));
      t[static_cast<size_t>(j)] = trial % 4 == 0 ? 0.0 : rng.Vector(1)(0);
    }
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m + 2 * n, n);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(m + 2 * n);
    a.topRows(m) = p.a;
    b.head(m) = p.b;
    for (int j = 0; j < n; ++j) {
      a(m + j, j) = std::sqrt(p.lambda);
      a(m + n + j, j) = std::sqrt(w[static_cast<size_t>(j)]);
      b(m + n + j) = std::sqrt(w[static_cast<size_t>(j)]) * t[static_cast<size_t>(j)];
    }
    NnlsSolver plain;
    Eigen::VectorXd x_rows;
    NnlsSummary s_rows;
    ASSERT_TRUE(plain.Solve(a, b, p.num_bounded, &x_rows, &s_rows).ok());
    for (const bool eliminate : {false, true}) {
      NnlsOptions o = WithLambda(p.lambda);
      o.eliminate_free = eliminate;
      NnlsSolver solver(o);
      Eigen::VectorXd x;
      NnlsSummary s;
      ASSERT_TRUE((trial % 4 == 0 ? solver.Solve(p.a, p.b, p.num_bounded, w, &x, &s)
                                  : solver.Solve(p.a, p.b, p.num_bounded, w, t, &x, &s))
                      .ok());
      if (Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(a).rank() == n) {  // one minimiser
        EXPECT_LT((x - x_rows).norm(), 1e-8 * (1 + x_rows.norm())) << "trial " << trial << " eliminate " << eliminate;
      }
      EXPECT_NEAR(s.cost, s_rows.cost, 1e-9 * (1 + s_rows.cost)) << "trial " << trial;
      EXPECT_NEAR(s.residual_norm, (p.a * x - p.b).norm(), 1e-9 * (1 + s.residual_norm));
      EXPECT_LT(s.kkt_violation, 1e-8) << "trial " << trial << ": " << s.BriefReport();
      EXPECT_TRUE(s.converged);
    }
  }
  NnlsSolver solver;
  Eigen::VectorXd x;
  NnlsSummary s;
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::VectorXd b = Eigen::VectorXd::Zero(2);
  const std::vector<double> w = {1, 1}, short_t = {1}, bad_t = {1, kNaN};
  EXPECT_THAT(solver.Solve(a, b, 0, w, short_t, &x, &s).error(), HasSubstr("1 targets"));
  EXPECT_THAT(solver.Solve(a, b, 0, w, bad_t, &x, &s).error(), HasSubstr("target 1"));
  EXPECT_THAT(solver.Solve(a, b, 0, {}, w, &x, &s).error(), HasSubstr("targets need weights"));
}

TEST(NnlsSolverTest, AWeightShiftsLoadToTheCheaperOfTwoEqualColumns) {
  // Two identical columns explain b equally; a price on the first moves it all to the second.
  const Eigen::MatrixXd a = (Eigen::MatrixXd(2, 2) << 1, 1, 2, 2).finished();
  const Eigen::VectorXd b = (Eigen::VectorXd(2) << 1, 2).finished();
  const std::vector<double> w = {1e-3, 0.0};
  NnlsSolver solver;
  Eigen::VectorXd x;
  NnlsSummary summary;
  ASSERT_TRUE(solver.Solve(a, b, 2, w, &x, &summary).ok());
  EXPECT_EQ(x(0), 0.0);
  EXPECT_NEAR(x(1), 1.0, 1e-9);
}

TEST(NnlsSolverTest, RejectsAWrongWeightCountOrABadWeightByIndex) {
  Rng rng(17);
  const Eigen::MatrixXd a = rng.Matrix(5, 3);
  const Eigen::VectorXd b = rng.Vector(5);
  struct Case {
    std::vector<double> w;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{1.0, 2.0}, "3 columns but 2 weights"},
      {{1.0, -1.0, 0.0}, "weight 1"},
      {{0.0, 0.0, kNaN}, "weight 2"},
  };
  NnlsSolver solver;
  for (const Case& c : cases) {
    Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 7.0);
    NnlsSummary summary;
    const Status status = solver.Solve(a, b, 3, c.w, &x, &summary);
    ASSERT_FALSE(status.ok()) << c.expect;
    EXPECT_THAT(status.error(), HasSubstr(c.expect)) << status.error();
    EXPECT_EQ(x, Eigen::VectorXd::Constant(3, 7.0));
  }
}

// ---------------------------------------------------------------------------------------------
// Properties on random problems.

TEST(NnlsSolverTest, KktConditionsHoldOnRandomProblemsIncludingRankDeficientAndDuplicated) {
  Rng rng(7);
  NnlsSolver solver;  // reused across sizes: the workspace must adapt
  int with_active = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int kind = trial % 5;
    const Problem p = RandomProblem(rng, trial % 2 ? 70 : 12, trial % 2 ? 70 : 12, kind);
    solver.set_options(WithLambda(p.lambda));
    Eigen::VectorXd x;
    NnlsSummary summary;
    ASSERT_TRUE(solver.Solve(p.a, p.b, p.num_bounded, &x, &summary).ok());
    ASSERT_TRUE(summary.converged) << "trial " << trial << ": " << summary.BriefReport();
    ASSERT_TRUE(SatisfiesKkt(p, x, 1e-8)) << "trial " << trial << " kind " << kind << " " << p.a.rows() << " x "
                                          << p.a.cols() << ", " << summary.BriefReport();
    EXPECT_LE(summary.kkt_violation, 1e-8);
    EXPECT_NEAR(summary.cost, Cost(p, x), 1e-12 * (1 + summary.cost));
    EXPECT_NEAR(summary.residual_norm, (p.a * x - p.b).norm(), 1e-12 * (1 + summary.residual_norm));
    with_active += summary.num_positive < p.num_bounded ? 1 : 0;
  }
  EXPECT_GT(with_active, 300);  // the bounds do bind in many of them
}

// options.eliminate_free: the free variables solved out first give the same optimum (cost, and
// x where the problem has one minimiser), with the KKT conditions held, on every kind of random
// problem; rank-deficient or duplicated free columns take the plain path.
TEST(NnlsSolverTest, EliminatingTheFreeVariablesGivesTheSameOptimum) {
  Rng rng(18);
  NnlsSolver plain, eliminated;
  int compared_x = 0, taken = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int kind = trial % 5;
    const Problem p = RandomProblem(rng, trial % 2 ? 70 : 12, trial % 2 ? 70 : 12, kind);
    NnlsOptions o = WithLambda(p.lambda);
    plain.set_options(o);
    o.eliminate_free = true;
    eliminated.set_options(o);
    Eigen::VectorXd x1, x2;
    NnlsSummary s1, s2;
    ASSERT_TRUE(plain.Solve(p.a, p.b, p.num_bounded, &x1, &s1).ok());
    ASSERT_TRUE(eliminated.Solve(p.a, p.b, p.num_bounded, &x2, &s2).ok());
    ASSERT_TRUE(s2.converged) << "trial " << trial << ": " << s2.BriefReport();
    ASSERT_TRUE(SatisfiesKkt(p, x2, 1e-8)) << "trial " << trial << " kind " << kind << ", " << s2.BriefReport();
    EXPECT_NEAR(s2.cost, s1.cost, 1e-9 * (1 + s1.cost)) << "trial " << trial;
    EXPECT_FALSE(s1.free_eliminated);
    taken += s2.free_eliminated;
    // One minimiser: full column rank or Tikhonov.
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(p.a);
    if (p.lambda > 0 || qr.rank() == p.a.cols()) {
      EXPECT_LT((x2 - x1).norm(), 1e-6 * (1 + x1.norm())) << "trial " << trial << " kind " << kind;
      ++compared_x;
    }
  }
  EXPECT_GT(compared_x, 300);
  EXPECT_GT(taken, 300);
  std::printf("[ measured ] free variables eliminated in %d of 1000 problems\n", taken);
}

TEST(NnlsSolverTest, AgreesWithBruteForceEnumerationOfActiveSets) {
  Rng rng(8);
  NnlsSolver solver;
  for (int trial = 0; trial < 300; ++trial) {
    const Problem p = RandomProblem(rng, 12, 10, trial % 5);
    solver.set_options(WithLambda(p.lambda));
    Eigen::VectorXd x;
    NnlsSummary summary;
    ASSERT_TRUE(solver.Solve(p.a, p.b, p.num_bounded, &x, &summary).ok());
    const BruteForce best = SolveByEnumeration(p);
    ASSERT_TRUE(std::isfinite(best.cost));
    const double scale = 1 + p.b.squaredNorm();
    EXPECT_NEAR(Cost(p, x), best.cost, 1e-10 * scale) << "trial " << trial;
    // The optimal fitted values A x are unique even when x is not (strict convexity in A x).
    EXPECT_LT((p.a * x - p.a * best.x).norm(), 1e-6 * std::sqrt(scale)) << "trial " << trial;
  }
}

TEST(NnlsSolverTest, WarmStartGivesTheSameAnswerInNoMoreIterations) {
  Rng rng(9);
  // Identical problem solved again: the remembered passive set is the answer.
  for (int trial = 0; trial < 100; ++trial) {
    const Problem p = RandomProblem(rng, 40, 40, trial % 5);
    NnlsOptions options = WithLambda(p.lambda);
    NnlsSolver cold(options);
    options.warm_start = true;
    NnlsSolver warm(options);
    Eigen::VectorXd x_cold, x_first, x_warm;
    NnlsSummary s_cold, s_first, s_warm;
    ASSERT_TRUE(cold.Solve(p.a, p.b, p.num_bounded, &x_cold, &s_cold).ok());
    ASSERT_TRUE(warm.Solve(p.a, p.b, p.num_bounded, &x_first, &s_first).ok());
    EXPECT_FALSE(s_first.warm_started);  // nothing remembered yet
    ASSERT_TRUE(warm.Solve(p.a, p.b, p.num_bounded, &x_warm, &s_warm).ok());
    EXPECT_TRUE(s_warm.warm_started);
    EXPECT_TRUE(s_warm.converged);
    EXPECT_LE(s_warm.iterations, s_cold.iterations);
    EXPECT_NEAR(s_warm.cost, s_cold.cost, 1e-12 * (1 + s_cold.cost));
    EXPECT_TRUE(SatisfiesKkt(p, x_warm, 1e-8));
  }
  // A slowly changing sequence, like consecutive frames: same answers, fewer iterations in total.
  Problem base = RandomProblem(rng, 40, 40, 0);
  base.lambda = 0;
  const Eigen::MatrixXd da = 0.01 * rng.Matrix(static_cast<int>(base.a.rows()), static_cast<int>(base.a.cols()));
  const Eigen::VectorXd db = 0.01 * rng.Vector(static_cast<int>(base.b.size()));
  NnlsOptions options;
  NnlsSolver cold(options);
  options.warm_start = true;
  NnlsSolver warm(options);
  int cold_total = 0, warm_total = 0;
  for (int step = 0; step < 50; ++step) {
    const double t = std::sin(0.1 * step);
    Problem p = base;
    p.a += t * da;
    p.b += t * db;
    Eigen::VectorXd x_cold, x_warm;
    NnlsSummary s_cold, s_warm;
    ASSERT_TRUE(cold.Solve(p.a, p.b, p.num_bounded, &x_cold, &s_cold).ok());
    ASSERT_TRUE(warm.Solve(p.a, p.b, p.num_bounded, &x_warm, &s_warm).ok());
    EXPECT_NEAR(s_warm.cost, s_cold.cost, 1e-12 * (1 + s_cold.cost)) << "step " << step;
    EXPECT_TRUE(SatisfiesKkt(p, x_warm, 1e-8)) << "step " << step;
    cold_total += s_cold.iterations;
    warm_total += s_warm.iterations;
  }
  EXPECT_LT(warm_total, cold_total);
  // A different size starts cold.
  Eigen::VectorXd x;
  NnlsSummary summary;
  ASSERT_TRUE(warm.Solve(base.a.leftCols(5), base.b, 5, &x, &summary).ok());
  EXPECT_FALSE(summary.warm_started);
}

TEST(NnlsSolverTest, ResultsAreBitIdenticalAcrossRunsAndSolvers) {
  Rng rng(10);
  std::vector<Problem> problems;
  for (int k = 0; k < 100; ++k) problems.push_back(RandomProblem(rng, 70, 70, k % 5));
  NnlsSolver first, second;
  auto run = [&](NnlsSolver& solver, std::vector<Eigen::VectorXd>& xs, std::vector<int>& its) {
    for (const Problem& p : problems) {
      solver.set_options(WithLambda(p.lambda));
      Eigen::VectorXd x;
      NnlsSummary summary;
      ASSERT_TRUE(solver.Solve(p.a, p.b, p.num_bounded, &x, &summary).ok());
      xs.push_back(x);
      its.push_back(summary.iterations);
    }
  };
  std::vector<Eigen::VectorXd> x1, x2, x3;
  std::vector<int> i1, i2, i3;
  run(first, x1, i1);
  run(second, x2, i2);
  run(first, x3, i3);  // a used solver's workspace does not leak into results
  for (size_t k = 0; k < problems.size(); ++k) {
    ASSERT_EQ(x1[k].size(), x2[k].size());
    EXPECT_EQ(std::memcmp(x1[k].data(), x2[k].data(), sizeof(double) * x1[k].size()), 0) << k;
    EXPECT_EQ(std::memcmp(x1[k].data(), x3[k].data(), sizeof(double) * x1[k].size()), 0) << k;
    EXPECT_EQ(i1[k], i2[k]);
    EXPECT_EQ(i1[k], i3[k]);
  }
}

TEST(NnlsSolverTest, IterationLimitIsReportedWithAFeasibleIterate) {
  Rng rng(11);
  const Eigen::MatrixXd a = rng.Matrix(30, 20);
  const Eigen::VectorXd b = a * (rng.Vector(20).cwiseAbs().array() + 0.1).matrix();  // all 20 must enter
  NnlsOptions options;
  options.max_iterations = 5;
  NnlsSolver solver(options);
  Eigen::VectorXd x;
  NnlsSummary summary;
  ASSERT_TRUE(solver.Solve(a, b, 20, &x, &summary).ok());
  EXPECT_FALSE(summary.converged);
  EXPECT_EQ(summary.termination, NnlsSummary::Termination::kIterationLimit);
  EXPECT_EQ(summary.iterations, 5);
  EXPECT_THAT(summary.BriefReport(), HasSubstr("NOT converged"));
  EXPECT_TRUE(x.allFinite());
  EXPECT_GE(x.minCoeff(), 0.0);
  EXPECT_LT(summary.residual_norm, b.norm());  // it made progress from x = 0
}

// ---------------------------------------------------------------------------------------------
// Contact-like problems (DESIGN §4): root wrench rows (force, moment about the centre of mass),
// columns = friction-pyramid edges at sole points, optionally six signed residual columns.

constexpr double kMass = 70;  // kg, DESIGN §4 default total mass
constexpr double kGravity = 9.81;
constexpr double kFriction = 1.0;  // DESIGN §4

// Columns [d; (p - c) x d] for the 4 pyramid edges n +- mu t of each point (6 x 4 k).
Eigen::MatrixXd PyramidWrenchColumns(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& com) {
  const Eigen::Vector3d edges[4] = {{kFriction, 0, 1}, {-kFriction, 0, 1}, {0, kFriction, 1}, {0, -kFriction, 1}};
  Eigen::MatrixXd a(6, 4 * static_cast<int>(points.size()));
  for (size_t k = 0; k < points.size(); ++k) {
    for (int e = 0; e < 4; ++e) {
      const Eigen::Vector3d d = edges[e];
      a.col(4 * static_cast<int>(k) + e) << d, (points[k] - com).cross(d);
    }
  }
  return a;
}

// Four sole corners on the floor (z = 0), a 20 cm x 10 cm rectangle around the origin.
std::vector<Eigen::Vector3d> SoleCorners() {
  return {{0.1, 0.05, 0}, {0.1, -0.05, 0}, {-0.1, 0.05, 0}, {-0.1, -0.05, 0}};
}

// The wrench the contacts must supply to hold a static body: its weight, upwards, no moment.
Eigen::VectorXd StaticWrench() {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(6);
  b(2) = kMass * kGravity;
  return b;
}

// Checks that x (4 edges per point) gives forces inside the friction cone at every point.
void ExpectInsideFrictionCones(const Eigen::VectorXd& x, int num_points) {
  const Eigen::Vector3d edges[4] = {{kFriction, 0, 1}, {-kFriction, 0, 1}, {0, kFriction, 1}, {0, -kFriction, 1}};
  for (int k = 0; k < num_points; ++k) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (int e = 0; e < 4; ++e) f += x(4 * k + e) * edges[e];
    EXPECT_GE(f.z(), 0.0);
    EXPECT_LE(f.head<2>().norm(), kFriction * f.z() * (1 + 1e-12) + 1e-9) << "point " << k;
  }
}

double VerticalForce(const Eigen::VectorXd& x, int num_points) {
  double fz = 0;
  for (int j = 0; j < 4 * num_points; ++j) fz += x(j);  // every edge has a unit normal component
  return fz;
}

TEST(NnlsContactTest, StaticBodyOnFourPointsIsFullyExplainedByContacts) {
  const double weight = kMass * kGravity;
  for (const Eigen::Vector3d& com : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.07, -0.03, 0.9)}) {
    const Eigen::MatrixXd a = PyramidWrenchColumns(SoleCorners(), com);
    NnlsSolver solver;
    Eigen::VectorXd x;
    NnlsSummary summary;
    ASSERT_TRUE(solver.Solve(a, StaticWrench(), 16, &x, &summary).ok());
    EXPECT_TRUE(summary.converged) << summary.BriefReport();
    EXPECT_LT(summary.residual_norm, 1e-9 * weight);
    EXPECT_NEAR(VerticalForce(x, 4), weight, 1e-9 * weight);
    EXPECT_GE(x.minCoeff(), 0.0);
    ExpectInsideFrictionCones(x, 4);
  }
}

TEST(NnlsContactTest, CentreOfMassOutsideTheSupportPolygonLeavesAResidual) {
  // Point forces can only push: no combination balances the moment of a body leaning out.
  const Eigen::MatrixXd a = PyramidWrenchColumns(SoleCorners(), Eigen::Vector3d(0.3, 0, 1));
  NnlsSolver solver;
  Eigen::VectorXd x;
  NnlsSummary summary;
  ASSERT_TRUE(solver.Solve(a, StaticWrench(), 16, &x, &summary).ok());
  EXPECT_TRUE(summary.converged);
  EXPECT_GT(summary.residual_norm, 0.01 * kMass * kGravity);
  ExpectInsideFrictionCones(x, 4);
}

TEST(NnlsContactTest, ContactsCannotPull) {
  Eigen::VectorXd b = -StaticWrench();  // asks the floor for a downward force
  const Eigen::MatrixXd a = PyramidWrenchColumns(SoleCorners(), Eigen::Vector3d(0, 0, 1));
  NnlsSolver solver;
  Eigen::VectorXd x;
  NnlsSummary summary;
  ASSERT_TRUE(solver.Solve(a, b, 16, &x, &summary).ok());
  EXPECT_EQ(x, Eigen::VectorXd::Zero(16));
  EXPECT_DOUBLE_EQ(summary.residual_norm, kMass * kGravity);
}

// Contacts plus six signed residual columns whose size is penalised by extra rows w I:
// minimise |C f + r - b|^2 + w^2 |r|^2, f >= 0, r free.
struct ResidualProblem {
  Eigen::MatrixXd a;  // (12 x (4 k + 6))
  Eigen::VectorXd b;  // (12)
};
ResidualProblem WithResidualColumns(const Eigen::MatrixXd& contacts, double w) {
  const int nc = static_cast<int>(contacts.cols());
  ResidualProblem p;
  p.a = Eigen::MatrixXd::Zero(12, nc + 6);
  p.a.topLeftCorner(6, nc) = contacts;
  p.a.block(0, nc, 6, 6).setIdentity();
  p.a.block(6, nc, 6, 6) = w * Eigen::MatrixXd::Identity(6, 6);
  p.b = Eigen::VectorXd::Zero(12);
  p.b.head(6) = StaticWrench();
  return p;
}

TEST(NnlsContactTest, ResidualColumnsStayZeroWhenContactsSuffice) {
  const double weight = kMass * kGravity;
  const double w = 1e-3;
  const ResidualProblem p = WithResidualColumns(PyramidWrenchColumns(SoleCorners(), Eigen::Vector3d(0, 0, 1)), w);
  NnlsSolver solver;
  Eigen::VectorXd x;
  NnlsSummary summary;
  ASSERT_TRUE(solver.Solve(p.a, p.b, 16, &x, &summary).ok());
  EXPECT_TRUE(summary.converged) << summary.BriefReport();
  // Only the penalty w^2 |r|^2 tells r from the contacts: rounding is amplified by about 1 / w^2.
  EXPECT_LT(x.tail(6).norm(), 1e-12 / (w * w) * weight);
  EXPECT_NEAR(VerticalForce(x, 4), weight, 1e-9 * weight);
  EXPECT_LT(summary.residual_norm, 1e-9 * weight);
  ExpectInsideFrictionCones(x, 4);
}

TEST(NnlsContactTest, FloatingBodyPutsItsWholeWeightIntoTheResidual) {
  // Every contact point excluded, either by dropping its columns or by zeroing them (points
  // off the floor). The residual r solves (1 + w^2) r = b: the weight, up to w^2.
  const double w = 1e-3;
  const double weight = kMass * kGravity;
  const ResidualProblem dropped = WithResidualColumns(Eigen::MatrixXd(6, 0), w);
  const ResidualProblem zeroed = WithResidualColumns(Eigen::MatrixXd::Zero(6, 16), w);
  for (const auto& [p, nb] : {std::pair{dropped, 0}, std::pair{zeroed, 16}}) {
    NnlsSolver solver;
    Eigen::VectorXd x;
    NnlsSummary summary;
    ASSERT_TRUE(solver.Solve(p.a, p.b, nb, &x, &summary).ok());
    EXPECT_TRUE(summary.converged) << summary.BriefReport();
    EXPECT_EQ(summary.num_positive, 0);
    const Eigen::VectorXd r = x.tail(6);
    EXPECT_NEAR(r(2), weight / (1 + w * w), 1e-12 * weight);
    EXPECT_NEAR(r(2), weight, 1e-5 * weight);
    EXPECT_LT((r - StaticWrench() / (1 + w * w)).norm(), 1e-12 * weight);
    if (nb > 0) {
      EXPECT_EQ(x.head(nb), Eigen::VectorXd::Zero(nb));
    }
  }
}

}  // namespace
}  // namespace gaitspace::physics
