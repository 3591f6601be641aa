#include "lipcart/klt.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <random>

namespace lipcart {
namespace {

// Data = mean + planted orthonormal basis * coefficients with decreasing spread.
TEST(Klt, RecoversAPlantedBasis) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int d = 12, k = 3, n = 4000;
  Eigen::MatrixXd random(d, k);
  for (int i = 0; i < d * k; ++i) random.data()[i] = normal(rng);
  const Eigen::MatrixXd planted = Eigen::HouseholderQR<Eigen::MatrixXd>(random).householderQ() *
                                  Eigen::MatrixXd::Identity(d, k);
  const Eigen::Vector3d spread(10.0, 5.0, 2.0);
  Eigen::VectorXd mean = Eigen::VectorXd::LinSpaced(d, -3, 3);
  Eigen::MatrixXd frames(n, d);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d c(normal(rng) * spread(0), normal(rng) * spread(1), normal(rng) * spread(2));
    frames.row(i) = (mean + planted * c).transpose();
  }
  auto klt = FitKlt(frames, k);
  ASSERT_TRUE(klt.ok()) << klt.status().ToString();
  for (int j = 0; j < k; ++j) {
    // Same direction up to sign.
    EXPECT_NEAR(std::abs(klt->basis.col(j).dot(planted.col(j))), 1.0, 2e-3) << "component " << j;
    EXPECT_NEAR(klt->variances(j), spread(j) * spread(j), 0.1 * spread(j) * spread(j));
  }
  EXPECT_NEAR(klt->VarianceExplained(), 1.0, 1e-9);
  EXPECT_TRUE((klt->mean - mean).cwiseAbs().maxCoeff() < 0.5);
  // Rank-3 data reconstructs exactly from 3 dims.
  const Eigen::MatrixXd back = klt->Reconstruct(klt->Project(frames));
  EXPECT_LT((back - frames).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Klt, BasisIsOrthonormalAndOrderedByVariance) {
  Eigen::MatrixXd frames = Eigen::MatrixXd::Random(500, 9);
  frames.col(2) *= 5;
  auto klt = FitKlt(frames, 4);
  ASSERT_TRUE(klt.ok());
  EXPECT_LT((klt->basis.transpose() * klt->basis - Eigen::MatrixXd::Identity(4, 4)).norm(), 1e-10);
  for (int j = 1; j < 4; ++j) EXPECT_GE(klt->variances(j - 1), klt->variances(j));
  EXPECT_LT(klt->VarianceExplained(), 1.0);
}

TEST(Klt, RejectsTooManyDimsTooFewFramesAndNonFiniteData) {
  Eigen::MatrixXd frames = Eigen::MatrixXd::Random(10, 3);
  EXPECT_EQ(FitKlt(frames, 4).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(FitKlt(frames, 0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(FitKlt(frames.topRows(1), 1).status().code(), StatusCode::kInvalidArgument);
  frames(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(FitKlt(frames, 2).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace lipcart
