// The KLT (PCA) that reduces a D-dimensional face frame (D = 3 x markers) to K coefficients:
//   c = basis^T (x - mean),   x ~ mean + basis c.
#pragma once

#include <Eigen/Core>

#include "lipcart/status.h"

namespace lipcart {

struct Klt {
  Eigen::VectorXd mean;       // D
  Eigen::MatrixXd basis;      // D x K, orthonormal columns, by decreasing variance
  Eigen::VectorXd variances;  // K, variance along each basis vector (mm^2)
  double total_variance = 0;  // trace of the full covariance (mm^2)

  int input_dims() const { return static_cast<int>(mean.size()); }
  int dims() const { return static_cast<int>(basis.cols()); }
  double VarianceExplained() const {
    return total_variance > 0 ? variances.sum() / total_variance : 1.0;
  }

  // rows are frames: frames x D -> frames x K, and back.
  Eigen::MatrixXd Project(const Eigen::MatrixXd& frames) const;
  Eigen::MatrixXd Reconstruct(const Eigen::MatrixXd& coefficients) const;
};

// Fits the KLT to the rows of `frames` (N x D). Fails when N < 2, dims < 1 or dims > D, or
// the data are not finite. The sign of each basis vector is fixed so that its largest
// component is positive, which makes the result deterministic.
Result<Klt> FitKlt(const Eigen::MatrixXd& frames, int dims);

}  // namespace lipcart
