// SO(3) maps, right Jacobians and boxplus/boxminus against definitions and numerical
// derivatives.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "pointwise_lio/core/so3.hpp"
#include "pointwise_lio/core/state.hpp"
#include "test_helpers.hpp"

namespace pointwise_lio::core {
namespace {

TEST(So3, HatIsCrossProduct) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((so3::hat(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(So3, ExpLogRoundTripIncludingNearPiAndZero) {
  std::mt19937 rng(1);
  for (int i = 0; i < 500; ++i) {
    Eigen::Vector3d phi = test::randomVector(rng, 1.0);
    // Angles: tiny, moderate (up to 3 rad), and just below pi.
    const double angle = (i % 3 == 0) ? 1e-9 : (i % 3 == 1) ? 0.006 * i : 3.14;
    phi = phi.normalized() * angle;
    const Eigen::Matrix3d R = so3::Exp(phi);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((so3::Log(R) - phi).norm(), 1e-9 * std::max(1.0, phi.norm())) << phi.transpose();
  }
}

TEST(So3, RightJacobianMatchesNumericalDerivative) {
  std::mt19937 rng(2);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d phi = test::randomVector(rng, i < 5 ? 1e-8 : 1.0);
    Eigen::Matrix3d numerical;
    const double eps = 1e-6;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d d = Eigen::Vector3d::Unit(j) * eps;
      const Eigen::Vector3d plus = so3::Log(so3::Exp(phi).transpose() * so3::Exp(phi + d));
      const Eigen::Vector3d minus = so3::Log(so3::Exp(phi).transpose() * so3::Exp(phi - d));
      numerical.col(j) = (plus - minus) / (2 * eps);
    }
    EXPECT_LT((so3::rightJacobian(phi) - numerical).norm(), 1e-7);
    EXPECT_LT((so3::rightJacobianInverse(phi) * so3::rightJacobian(phi) -
               Eigen::Matrix3d::Identity()).norm(), 1e-9);
  }
}

TEST(State, BoxplusBoxminusRoundTrips) {
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const State x = test::randomState(rng);
    StateVector dx;
    for (int k = 0; k < kStateDim; ++k) dx[k] = std::normal_distribution<double>(0, 0.5)(rng);
    const State y = boxplus(x, dx);
    EXPECT_LT((boxminus(y, x) - dx).norm(), 1e-9);
    // y [-] x then x [+] that gives y back.
    const State z = test::randomState(rng);
    const State back = boxplus(x, boxminus(z, x));
    EXPECT_LT(boxminus(back, z).norm(), 1e-9);
    EXPECT_LT(boxminus(x, x).norm(), 1e-15);
  }
}

}  // namespace
}  // namespace pointwise_lio::core
