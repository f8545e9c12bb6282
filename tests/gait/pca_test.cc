// PCA of postures (pca.h): invalid input first, then the properties of the result.
#include "gaitspace/gait/pca.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Core>

#include "non_finite.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

// Uniform samples in [-1, 1] from a fixed-seed engine (same on every standard library).
Eigen::MatrixXd RandomMatrix(int rows, int cols, unsigned seed) {
  std::mt19937 engine(seed);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = 2.0 * static_cast<double>(engine()) / 4294967295.0 - 1.0;
  }
  return m;
}

// Data of rank `rank` after mean removal: mean + A (n x rank) B^T (rank x m), with the
// columns of A mean-free and of very different scales (so the variances are well separated).
Eigen::MatrixXd LowRank(int n, int m, int rank, unsigned seed) {
  Eigen::MatrixXd a = RandomMatrix(n, rank, seed);
  a = a.rowwise() - a.colwise().mean();
  for (int k = 0; k < rank; ++k) a.col(k) *= std::pow(3.0, rank - k);
  const Eigen::MatrixXd b = RandomMatrix(m, rank, seed + 1);
  const Eigen::RowVectorXd mean = RandomMatrix(1, m, seed + 2) * 10.0;
  return (a * b.transpose()).rowwise() + mean;
}

TEST(PcaTest, RejectsComponentCountsOutsideOneToMinOfSamplesAndDimension) {
  const Eigen::MatrixXd wide = RandomMatrix(5, 8, 1);  // n = 5 < m = 8
  const Eigen::MatrixXd tall = RandomMatrix(8, 5, 2);  // n = 8 > m = 5
  for (int k : {0, -1, 6, 100}) {
    Expected<Pca> p = ComputePca(wide, k);
    ASSERT_FALSE(p.ok()) << "K = " << k;
    EXPECT_THAT(p.error(), HasSubstr("components")) << p.error();
    EXPECT_THAT(p.error(), HasSubstr(std::to_string(k))) << p.error();
  }
  for (int k : {0, 6}) {
    Expected<Pca> p = ComputePca(tall, k);
    ASSERT_FALSE(p.ok()) << "K = " << k;
    EXPECT_THAT(p.error(), HasSubstr("components")) << p.error();
  }
  // The limits themselves are fine.
  EXPECT_TRUE(ComputePca(wide, 5).ok());
  EXPECT_TRUE(ComputePca(tall, 5).ok());
  EXPECT_TRUE(ComputePca(tall, 1).ok());
  // No samples at all: min(n, m) = 0, so every K is out of range.
  EXPECT_FALSE(ComputePca(Eigen::MatrixXd(0, 4), 1).ok());
}

TEST(PcaTest, RejectsNonFiniteSamples) {
  for (double bad : {kNaN, kInf, -kInf}) {
    Eigen::MatrixXd x = RandomMatrix(10, 4, 3);
    x(7, 2) = bad;
    Expected<Pca> p = ComputePca(x, 2);
    ASSERT_FALSE(p.ok()) << bad;
    EXPECT_THAT(p.error(), HasSubstr("non-finite")) << p.error();
  }
}

TEST(PcaTest, BasisIsOrthonormalWithDecreasingVariance) {
  const Eigen::MatrixXd x = RandomMatrix(60, 9, 4);
  for (int k = 1; k <= 9; ++k) {
    Expected<Pca> p = ComputePca(x, k);
    ASSERT_TRUE(p.ok()) << p.error();
    ASSERT_EQ(p->basis.rows(), 9);
    ASSERT_EQ(p->basis.cols(), k);
    ASSERT_EQ(p->variance.size(), k);
    ASSERT_EQ(p->mean.size(), 9);
    EXPECT_LT((p->basis.transpose() * p->basis - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff(), 1e-12);
    for (int j = 0; j + 1 < k; ++j) EXPECT_GE(p->variance[j], p->variance[j + 1]) << "K " << k << " j " << j;
    EXPECT_GE(p->variance.minCoeff(), 0.0);
    EXPECT_GE(p->variance_explained(), 0.0);
    EXPECT_LE(p->variance_explained(), 1.0 + 1e-12);
    if (k < 9) {
      EXPECT_LT(p->variance_explained(), 1.0);
    }
  }
}

TEST(PcaTest, MeanVarianceAndTotalVarianceMatchTheirDefinitions) {
  const Eigen::MatrixXd x = RandomMatrix(40, 6, 5);
  Expected<Pca> p = ComputePca(x, 3);
  ASSERT_TRUE(p.ok()) << p.error();
  const Eigen::VectorXd mean = x.colwise().mean().transpose();
  EXPECT_LT((p->mean - mean).cwiseAbs().maxCoeff(), 1e-14);
  const Eigen::MatrixXd centred = x.rowwise() - mean.transpose();
  // Total variance: the per-sample variance summed over all dimensions (the trace of the
  // covariance with 1/n normalisation).
  EXPECT_NEAR(p->total_variance, centred.squaredNorm() / 40.0, 1e-12 * p->total_variance);
  // Variance along a direction: the mean squared coefficient of the samples on it.
  const Eigen::MatrixXd c = centred * p->basis;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(p->variance[k], c.col(k).squaredNorm() / 40.0, 1e-12 * p->total_variance) << k;
  }
  // No direction captures more than the first one (it maximises the variance).
  const Eigen::MatrixXd probes = RandomMatrix(6, 50, 6);
  for (int i = 0; i < probes.cols(); ++i) {
    const Eigen::VectorXd e = probes.col(i).normalized();
    EXPECT_LE((centred * e).squaredNorm() / 40.0, p->variance[0] * (1 + 1e-12));
  }
}

TEST(PcaTest, AllComponentsExplainEverything) {
  for (auto [n, m] : {std::pair{30, 7}, std::pair{5, 12}}) {
    const Eigen::MatrixXd x = RandomMatrix(n, m, 7);
    const int k = std::min(n, m);
    Expected<Pca> p = ComputePca(x, k);
    ASSERT_TRUE(p.ok()) << p.error();
    // With n <= m the centred data have rank n - 1: the last direction carries no variance.
    EXPECT_NEAR(p->variance_explained(), 1.0, 1e-12) << n << "x" << m;
    EXPECT_NEAR(p->variance.sum(), p->total_variance, 1e-12 * p->total_variance);
  }
}

TEST(PcaTest, ReconstructsRankKDataExactly) {
  for (int rank : {1, 2, 4}) {
    const Eigen::MatrixXd x = LowRank(50, 10, rank, 10u + static_cast<unsigned>(rank));
    Expected<Pca> p = ComputePca(x, rank);
    ASSERT_TRUE(p.ok()) << p.error();
    EXPECT_NEAR(p->variance_explained(), 1.0, 1e-12) << rank;
    const Eigen::MatrixXd c = (x.rowwise() - p->mean.transpose()) * p->basis;
    const Eigen::MatrixXd back = (c * p->basis.transpose()).rowwise() + p->mean.transpose();
    EXPECT_LT((back - x).cwiseAbs().maxCoeff(), 1e-10 * x.cwiseAbs().maxCoeff()) << rank;
    // One component fewer loses the smallest one.
    if (rank > 1) {
      Expected<Pca> fewer = ComputePca(x, rank - 1);
      ASSERT_TRUE(fewer.ok());
      EXPECT_LT(fewer->variance_explained(), 1.0 - 1e-6);
    }
  }
}

TEST(PcaTest, ConstantDataHaveNoVarianceAndExplainAllOfIt) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Constant(20, 4, 2.5);
  Expected<Pca> p = ComputePca(x, 2);
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_EQ(p->total_variance, 0.0);
  EXPECT_EQ(p->variance_explained(), 1.0);
  EXPECT_TRUE(p->basis.allFinite());
  EXPECT_LT((p->mean.array() - 2.5).abs().maxCoeff(), 1e-15);
}

TEST(PcaTest, SignRuleMakesTheLargestEntryOfEveryDirectionPositive) {
  const Eigen::MatrixXd x = RandomMatrix(80, 8, 8);
  Expected<Pca> p = ComputePca(x, 8);
  ASSERT_TRUE(p.ok()) << p.error();
  for (int k = 0; k < 8; ++k) {
    Eigen::Index at;
    p->basis.col(k).cwiseAbs().maxCoeff(&at);
    EXPECT_GT(p->basis(at, k), 0.0) << k;
  }
}

TEST(PcaTest, ResultIsDeterministicAndIndependentOfSampleSignAndOrder) {
  const Eigen::MatrixXd x = LowRank(70, 9, 5, 20) + 0.01 * RandomMatrix(70, 9, 21);
  Expected<Pca> a = ComputePca(x, 5);
  Expected<Pca> again = ComputePca(x, 5);
  ASSERT_TRUE(a.ok() && again.ok());
  EXPECT_EQ(a->basis, again->basis);  // bit-identical
  EXPECT_EQ(a->variance, again->variance);

  // Negated samples have the same principal directions up to sign; the sign rule picks the same.
  Expected<Pca> negated = ComputePca(-x, 5);
  ASSERT_TRUE(negated.ok());
  EXPECT_LT((negated->basis - a->basis).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((negated->variance - a->variance).cwiseAbs().maxCoeff(), 1e-12 * a->total_variance);

  // Reversed sample order: same statistics.
  Expected<Pca> reversed = ComputePca(x.colwise().reverse(), 5);
  ASSERT_TRUE(reversed.ok());
  EXPECT_LT((reversed->basis - a->basis).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((reversed->mean - a->mean).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace gaitspace::gait
