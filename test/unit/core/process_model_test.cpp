// Process model: the sparse transition against numerical differentiation, the sparse
// covariance propagation against the dense product, and exact prediction in closed-form cases.
#include <gtest/gtest.h>

#include <random>

#include "pointwise_lio/core/filter.hpp"
#include "pointwise_lio/core/so3.hpp"
#include "test_helpers.hpp"

namespace pointwise_lio::core {
namespace {

TEST(ProcessModel, TransitionMatchesNumericalJacobian) {
  std::mt19937 rng(4);
  for (double dt : {1e-4, 5e-3, 0.05}) {
    for (int i = 0; i < 20; ++i) {
      const State x = test::randomState(rng);
      const StateCovariance numerical =
          test::numericalJacobian([dt](const State& s) { return predictState(s, dt); }, x);
      const StateCovariance analytic = denseTransition(transitionBlocks(x, dt));
      EXPECT_LT((analytic - numerical).cwiseAbs().maxCoeff(), 1e-7) << "dt " << dt;
    }
  }
}

TEST(ProcessModel, SparseCovariancePropagationEqualsDenseProduct) {
  std::mt19937 rng(5);
  const State x = test::randomState(rng);
  const Eigen::Matrix<double, kStateDim, kStateDim> A =
      Eigen::Matrix<double, kStateDim, kStateDim>::Random();
  StateCovariance P = A * A.transpose();
  const TransitionBlocks F = transitionBlocks(x, 0.01);
  const StateCovariance Fd = denseTransition(F);
  ProcessNoise noise;
  StateCovariance expected = Fd * P * Fd.transpose();
  for (int i = 0; i < 3; ++i) {
    expected(idx::kOmega + i, idx::kOmega + i) += noise.omega * noise.omega * 0.01;
    expected(idx::kAcc + i, idx::kAcc + i) += noise.acc * noise.acc * 0.01;
    expected(idx::kBg + i, idx::kBg + i) += noise.bg_walk * noise.bg_walk * 0.01;
    expected(idx::kBa + i, idx::kBa + i) += noise.ba_walk * noise.ba_walk * 0.01;
  }
  propagateCovariance(F, noise, P);
  EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
}

TEST(ProcessModel, ConstantRateAndFreeFallAreExact) {
  State x;
  x.omega_imu = Eigen::Vector3d(0.3, -2.0, 5.0);
  x.v_world = Eigen::Vector3d(1.0, 2.0, 3.0);
  x.acc_imu.setZero();  // free fall: p = p0 + v t + g t^2 / 2
  State y = x;
  for (int k = 0; k < 1000; ++k) y = predictState(y, 1e-3);
  const double t = 1.0;
  const Eigen::Vector3d p_expected = x.v_world * t + 0.5 * x.gravity_world * t * t;
  EXPECT_LT((y.p_world_imu - p_expected).norm(), 1e-9);
  EXPECT_LT(so3::Log(so3::Exp(x.omega_imu * t).transpose() * y.R_world_imu).norm(), 1e-9);
}

// Batched covariance propagation: 20 steps of 25 us (one laser firing after another) with a
// 0.5 ms batch give the same mean as unbatched steps and a covariance within 1e-3 (relative,
// largest entry) of it; an IMU update flushes what is pending first.
TEST(ProcessModel, BatchedCovarianceMatchesStepwise) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 10; ++trial) {
    const State x = test::randomState(rng);
    Eigen::Matrix<double, kStateDim, kStateDim> A =
        Eigen::Matrix<double, kStateDim, kStateDim>::Random();
    const StateCovariance P0 = 1e-3 * (A * A.transpose()) + 1e-4 * StateCovariance::Identity();
    PointwiseEkf stepwise, batched;
    stepwise.reset(x, P0);
    batched.reset(x, P0);
    batched.setCovarianceBatch(5e-4);
    const ProcessNoise noise;
    for (int k = 0; k < 20; ++k) {
      stepwise.propagate(25e-6, noise);
      batched.propagate(25e-6, noise);
    }
    EXPECT_LT(boxminus(batched.state(), stepwise.state()).norm(), 1e-12);
    const double scale = stepwise.covariance().cwiseAbs().maxCoeff();
    EXPECT_LT((batched.covariance() - stepwise.covariance()).cwiseAbs().maxCoeff(), 1e-3 * scale);
    // Half a batch is pending until the IMU update.
    batched.propagate(2.5e-4, noise);
    stepwise.propagate(2.5e-4, noise);
    const ImuMeasurementModel model;
    const Eigen::Vector3d gyro = x.omega_imu + x.bg, accel = x.acc_imu + x.ba;
    batched.updateImu(gyro, accel, model);
    stepwise.updateImu(gyro, accel, model);
    EXPECT_LT((batched.covariance() - stepwise.covariance()).cwiseAbs().maxCoeff(), 1e-3 * scale);
  }
}

}  // namespace
}  // namespace pointwise_lio::core
