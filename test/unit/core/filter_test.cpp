// Measurement models of the point-wise EKF: the point-to-plane Jacobian against numerical
// differentiation, plane fitting, IMU saturation handling and IMU-driven tracking.
#include <gtest/gtest.h>

#include <random>

#include "pointwise_lio/core/filter.hpp"
#include "pointwise_lio/core/lidar_update.hpp"
#include "pointwise_lio/core/so3.hpp"
#include "synthetic_world.hpp"
#include "test_helpers.hpp"

namespace pointwise_lio::core {
namespace {

TEST(LidarUpdate, PointToPlaneJacobianMatchesNumerical) {
  std::mt19937 rng(11);
  Extrinsic ex;
  ex.R_imu_lidar = so3::Exp(Eigen::Vector3d(0.1, -0.2, 0.3));
  ex.p_imu_lidar = Eigen::Vector3d(0.05, -0.02, 0.1);
  for (int i = 0; i < 30; ++i) {
    const State x = test::randomState(rng);
    Plane plane;
    plane.normal = test::randomVector(rng, 1.0).normalized();
    plane.d = 2.0;
    const Eigen::Vector3d p_lidar = test::randomVector(rng, 10.0);
    const PointResidual r = pointToPlane(x, ex, p_lidar, plane);
    for (int j = 0; j < 6; ++j) {
      StateVector d = StateVector::Zero();
      d[j] = 1e-6;
      const double plus = pointToPlane(boxplus(x, d), ex, p_lidar, plane).residual;
      const double minus = pointToPlane(boxplus(x, -d), ex, p_lidar, plane).residual;
      EXPECT_NEAR(r.h[j], (plus - minus) / 2e-6, 1e-6) << "column " << j;
    }
  }
}

std::vector<Neighbor> neighbors(const std::vector<Eigen::Vector3f>& points) {
  std::vector<Neighbor> out;
  for (const auto& p : points) out.push_back({p, 0.0f});
  return out;
}

TEST(LidarUpdate, PlaneFitAcceptsPlanesRejectsCornersAndLines) {
  Plane plane;
  // A tilted plane patch.
  const auto patch = neighbors({{0, 0, 1}, {0.5, 0, 1.05}, {0, 0.5, 1}, {0.5, 0.5, 1.05}, {0.2, 0.3, 1.02}});
  ASSERT_TRUE(fitPlane(patch, 5, 0.1, plane));
  EXPECT_NEAR(std::abs(plane.normal.dot(Eigen::Vector3d(-0.1, 0, 1).normalized())), 1.0, 1e-3);
  EXPECT_NEAR(plane.normal.dot(Eigen::Vector3d(0.2, 0.3, 1.02)) + plane.d, 0.0, 0.01);
  // A corner: two perpendicular faces.
  const auto corner = neighbors({{0, 0, 0}, {0.4, 0, 0}, {0, 0.4, 0}, {0, 0, 0.4}, {0, 0.4, 0.4}});
  EXPECT_FALSE(fitPlane(corner, 5, 0.1, plane));
  // Collinear points (one scan ring).
  const auto line = neighbors({{0, 0, 0}, {0.3, 0.001, 0}, {0.6, 0, 0.002}, {0.9, 0.002, 0}, {1.2, 0, 0}});
  EXPECT_FALSE(fitPlane(line, 5, 0.1, plane));
  // Too few neighbours.
  EXPECT_FALSE(fitPlane(neighbors({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), 5, 0.1, plane));
}

TEST(ImuUpdate, SaturatedChannelIsExcludedAndCounted) {
  PointwiseEkf ekf;
  StateCovariance P = StateCovariance::Identity() * 0.01;
  ekf.reset(State{}, P);
  ImuMeasurementModel model;
  model.gyro_limit = 0.99 * 35.0;
  model.accel_limit = 0.99 * 78.0;
  model.saturated_bound = false;  // the plain exclusion (the bound: next test)
  const Eigen::Vector3d gyro(35.0, 1.0, -2.0);  // x clipped at full scale
  const Eigen::Vector3d accel(0.0, 80.0, 9.81);  // y clipped
  const ImuUpdateResult r = ekf.updateImu(gyro, accel, model);
  EXPECT_EQ(r.gyro_saturated, 1);
  EXPECT_EQ(r.accel_saturated, 1);
  EXPECT_EQ(r.gyro_used, 2);
  EXPECT_EQ(r.accel_used, 2);
  // The clipped channels left their states alone; the others moved toward the readings.
  EXPECT_DOUBLE_EQ(ekf.state().omega_imu.x(), 0.0);
  EXPECT_DOUBLE_EQ(ekf.state().acc_imu.y(), 0.0);
  EXPECT_GT(ekf.state().omega_imu.y(), 0.4);  // ~half: omega and bias share the innovation
  EXPECT_GT(ekf.state().acc_imu.z(), 3.0);
  // Without the check (limits 0) every channel is used.
  PointwiseEkf all;
  all.reset(State{}, P);
  const ImuUpdateResult r2 = all.updateImu(gyro, accel, ImuMeasurementModel{});
  EXPECT_EQ(r2.gyro_used + r2.accel_used, 6);
  EXPECT_GT(all.state().omega_imu.x(), 10.0);
}

// A clipped reading still bounds the rate: a prediction inside the range is pulled to the limit
// (here from 10 to ~34.6 rad/s, omega and bias sharing it by their variances), one beyond the
// range in the reading's direction is left alone, and the masks name the saturated axes.
TEST(ImuUpdate, SaturatedReadingBoundsThePredictionFromBelow) {
  PointwiseEkf ekf;
  State x;
  x.omega_imu = Eigen::Vector3d(10.0, -40.0, 0.0);
  StateCovariance P = StateCovariance::Identity() * 1e-6;
  for (int a = 0; a < 3; ++a) P(idx::kOmega + a, idx::kOmega + a) = 100.0;  // rate unknown
  ekf.reset(x, P);
  ImuMeasurementModel model;
  model.gyro_limit = 0.99 * 35.0;
  model.gyro_noise.setConstant(0.01);
  const ImuUpdateResult r = ekf.updateImu(Eigen::Vector3d(35.0, -35.0, 0.0),
                                          Eigen::Vector3d(0.0, 0.0, 9.81), model);
  EXPECT_EQ(r.gyro_saturated, 2);
  EXPECT_EQ(r.gyro_saturated_axes, 0b011u);
  EXPECT_EQ(r.accel_saturated_axes, 0u);
  EXPECT_EQ(r.bounds_applied, 1);  // x was inside the range, y already beyond it
  EXPECT_NEAR(ekf.state().omega_imu.x() + ekf.state().bg.x(), model.gyro_limit, 0.01);
  EXPECT_DOUBLE_EQ(ekf.state().omega_imu.y(), -40.0);
  EXPECT_LT(ekf.covariance()(idx::kOmega, idx::kOmega), 1e-3);
}

// Noise-free IMU samples at 1 kHz, fused as measurements, reproduce the analytic trajectory.
TEST(ImuUpdate, NoiseFreeImuReproducesAnalyticTrajectory) {
  test::SyntheticConfig sc;
  sc.imu_rate_hz = 1000.0;
  sc.duration_s = 4.0;
  sc.static_s = 0.0;
  sc.motion_scale = 2.0;
  const std::vector<ImuSample> imu = test::makeImu(sc);
  State x0;
  x0.omega_imu = imu[0].gyro_imu;
  x0.acc_imu = imu[0].accel_imu;
  PointwiseEkf ekf;
  ekf.reset(x0, StateCovariance::Identity() * 1e-10);
  ProcessNoise noise;
  noise.omega = 10.0;
  noise.acc = 10.0;
  noise.bg_walk = noise.ba_walk = 1e-12;
  ImuMeasurementModel model;
  model.gyro_noise.setConstant(1e-4);
  model.accel_noise.setConstant(1e-3);
  for (std::size_t i = 1; i < imu.size(); ++i) {
    ekf.propagate(imu[i].t - imu[i - 1].t, noise);
    ekf.updateImu(imu[i].gyro_imu, imu[i].accel_imu, model);
  }
  const test::Pose gt = test::truePose(sc, sc.duration_s);
  EXPECT_LT((ekf.state().p_world_imu - gt.p_world_imu).norm(), 0.01);
  EXPECT_LT(so3::Log(gt.R_world_imu.transpose() * ekf.state().R_world_imu).norm(), 1e-3);
  // The covariance stays symmetric and positive.
  const StateCovariance& P = ekf.covariance();
  EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(P.diagonal().minCoeff(), 0.0);
}

}  // namespace
}  // namespace pointwise_lio::core
