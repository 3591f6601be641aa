#include "lipcart/klt.h"

#include <Eigen/Eigenvalues>
#include <string>

namespace lipcart {

Eigen::MatrixXd Klt::Project(const Eigen::MatrixXd& frames) const {
  return (frames.rowwise() - mean.transpose()) * basis;
}

Eigen::MatrixXd Klt::Reconstruct(const Eigen::MatrixXd& coefficients) const {
  return (coefficients * basis.transpose()).rowwise() + mean.transpose();
}

Result<Klt> FitKlt(const Eigen::MatrixXd& frames, int dims) {
  const Eigen::Index n = frames.rows();
  const Eigen::Index d = frames.cols();
  if (n < 2) return InvalidArgumentError("KLT needs at least 2 frames, got " + std::to_string(n));
  if (dims < 1 || dims > d) {
    return InvalidArgumentError("KLT dimension " + std::to_string(dims) + " is outside [1, " +
                                std::to_string(d) + "]");
  }
  if (!frames.allFinite()) return InvalidArgumentError("KLT input has non-finite values");

  Klt klt;
  klt.mean = frames.colwise().mean().transpose();
  const Eigen::MatrixXd centred = frames.rowwise() - klt.mean.transpose();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d, d);
  cov.selfadjointView<Eigen::Lower>().rankUpdate(centred.transpose());
  cov = cov.selfadjointView<Eigen::Lower>();
  cov /= static_cast<double>(n - 1);

  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  if (eig.info() != Eigen::Success) return InternalError("KLT eigen-decomposition failed");
  // Eigen returns ascending eigenvalues; take the largest `dims`.
  klt.basis.resize(d, dims);
  klt.variances.resize(dims);
  for (int k = 0; k < dims; ++k) {
    const Eigen::Index src = d - 1 - k;
    Eigen::VectorXd v = eig.eigenvectors().col(src);
    Eigen::Index arg = 0;
    v.cwiseAbs().maxCoeff(&arg);
    if (v(arg) < 0) v = -v;
    klt.basis.col(k) = v;
    klt.variances(k) = std::max(0.0, eig.eigenvalues()(src));
  }
  klt.total_variance = cov.trace();
  return klt;
}

}  // namespace lipcart
