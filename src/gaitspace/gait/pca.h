// Principal component analysis of postures (DESIGN §3), by a thin SVD of the mean-removed
// samples (Eigen BDCSVD).
#pragma once

#include <Eigen/Core>

#include "gaitspace/base/expected.h"

namespace gaitspace::gait {

struct Pca {
  Eigen::VectorXd mean;        // (m) mean sample
  Eigen::MatrixXd basis;       // (m x K) orthonormal principal directions, by decreasing variance
  Eigen::VectorXd variance;    // (K) variance along each direction (per sample)
  double total_variance = 0;   // sum of variances over all m directions
  double variance_explained() const { return total_variance > 0 ? variance.sum() / total_variance : 1.0; }
};

// samples: (n x m), one sample per row. Each direction's sign makes its largest-magnitude
// entry positive, so results are deterministic. Errors: K < 1, K > min(n, m), non-finite data.
Expected<Pca> ComputePca(const Eigen::MatrixXd& samples, int num_components);

}  // namespace gaitspace::gait
