#include "gaitspace/gait/pca.h"

#include <Eigen/SVD>

namespace gaitspace::gait {

Expected<Pca> ComputePca(const Eigen::MatrixXd& samples, int num_components) {
  const Eigen::Index n = samples.rows(), m = samples.cols();
  if (num_components < 1 || num_components > std::min(n, m)) {
    return Error{"PCA: " + std::to_string(num_components) + " components requested from " + std::to_string(n) +
                 " samples of dimension " + std::to_string(m)};
  }
  if (!samples.allFinite()) return Error{"PCA: non-finite sample"};
  Pca pca;
  pca.mean = samples.colwise().mean().transpose();
  const Eigen::MatrixXd centred = samples.rowwise() - pca.mean.transpose();
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
  const Eigen::VectorXd var = svd.singularValues().array().square() / static_cast<double>(n);
  pca.total_variance = var.sum();
  pca.variance = var.head(num_components);
  pca.basis = svd.matrixV().leftCols(num_components);
  for (int k = 0; k < num_components; ++k) {
    Eigen::Index at;
    pca.basis.col(k).cwiseAbs().maxCoeff(&at);
    if (pca.basis(at, k) < 0) pca.basis.col(k) *= -1.0;
  }
  return pca;
}

}  // namespace gaitspace::gait
