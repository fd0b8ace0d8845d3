// The floor on a loop edge's information: a stiff ICP information becomes the floor's, a weak
// one is almost unchanged, and a direction the ICP cannot see stays unseen (a corridor).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "pointwise_lio/backend/loop_detector.hpp"

namespace pointwise_lio::backend {
namespace {

constexpr double kRot = 0.003;   // rad
constexpr double kTrans = 0.02;  // m

TEST(LoopInformation, StiffIcpIsCappedAtTheFloor) {
  const Matrix6d stiff = 1e12 * Matrix6d::Identity();
  const Matrix6d floored = floorLoopInformation(stiff, kRot, kTrans);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(floored(i, i), 1.0 / (kRot * kRot), 1e-3 / (kRot * kRot));
    EXPECT_NEAR(floored(i + 3, i + 3), 1.0 / (kTrans * kTrans), 1e-3 / (kTrans * kTrans));
  }
}

TEST(LoopInformation, MatchesTheCovarianceSumForAFullRankInformation) {
  Matrix6d A = Matrix6d::Random();
  const Matrix6d information = A * A.transpose() * 1e4 + 1e3 * Matrix6d::Identity();
  Matrix6d S = Matrix6d::Zero();
  S.diagonal() << kRot * kRot, kRot * kRot, kRot * kRot, kTrans * kTrans, kTrans * kTrans,
      kTrans * kTrans;
  const Matrix6d expected = (information.inverse() + S).inverse();
  const Matrix6d floored = floorLoopInformation(information, kRot, kTrans);
  EXPECT_LT((floored - expected).norm(), 1e-6 * expected.norm());
  // Never stiffer than the ICP said.
  const Eigen::Matrix<double, 6, 1> lambda =
      Eigen::SelfAdjointEigenSolver<Matrix6d>(information - floored).eigenvalues();
  EXPECT_GT(lambda.minCoeff(), -1e-6 * information.norm());
}

TEST(LoopInformation, UnobservedAxisStaysUnobserved) {
  Matrix6d corridor = 1e8 * Matrix6d::Identity();
  corridor(3, 3) = 0.0;  // translation along x: no information
  const Matrix6d floored = floorLoopInformation(corridor, kRot, kTrans);
  EXPECT_NEAR(floored(3, 3), 0.0, 1e-6);
  EXPECT_NEAR(floored(4, 4), 1.0 / (kTrans * kTrans), 0.01 / (kTrans * kTrans));
}

}  // namespace
}  // namespace pointwise_lio::backend
