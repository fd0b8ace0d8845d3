// Initialisation: static alignment and gyro bias on the real EuRoC IMU, accelerometer unit
// detection on the real x-IMU log, moving start, and clear failure reasons.
#include "pointwise_lio/core/initializer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "pointwise_lio/core/so3.hpp"
#include "real_data.hpp"
#include "synthetic_world.hpp"
#include "test_helpers.hpp"

namespace pointwise_lio::core {
namespace {

ImuSample sample(double t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel) {
  ImuSample s;
  s.t = t;
  s.gyro_imu = gyro;
  s.accel_imu = accel;
  return s;
}

TEST(Initializer, GravityAlignedRotationHasZeroYawAndMapsForceUp) {
  std::mt19937 rng(9);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d f = test::randomVector(rng, 5.0);
    const Eigen::Matrix3d R = gravityAlignedRotation(f);
    EXPECT_LT((R * f.normalized() - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.0, 1e-9);
  }
}

// EuRoC MH_01 starts at rest: the gyro bias against the ground truth's and the gravity direction
// against its attitude. Measured: 1.91e-3 rad/s on the worst axis, 0.43 deg (the horizontal
// accelerometer bias, not observable at rest, tilts it); bounds at 2x.
TEST(Initializer, StaticInitOnRealEurocImuMatchesGroundTruth) {
  PWLIO_REQUIRE_REAL_CLIP(imu_csv, "imu/euroc_mh01/imu0.csv");
  PWLIO_REQUIRE_REAL_CLIP(gt_csv, "imu/euroc_mh01/gt0.csv");
  const auto imu = test::readCsv(imu_csv);
  const auto gt = test::readCsv(gt_csv);
  ASSERT_FALSE(imu.empty() || gt.empty()) << "no rows in " << imu_csv << " or " << gt_csv;
  ImuConfig imu_config;  // accel_unit auto
  InitConfig init_config;
  init_config.static_duration_s = 1.0;
  Initializer init(imu_config, init_config);
  std::size_t i = 0;
  for (; i < imu.size() && !init.initialized(); ++i) {
    const auto& r = imu[i];
    init.addSample(sample(r[0] * 1e-9, {r[1], r[2], r[3]}, {r[4], r[5], r[6]}));
  }
  ASSERT_TRUE(init.initialized()) << init.status().message;
  EXPECT_TRUE(init.status().static_start) << init.status().message;
  EXPECT_EQ(init.status().accel_unit, "m/s^2");
  const Eigen::Vector3d bg_gt(gt[0][11], gt[0][12], gt[0][13]);
  EXPECT_LT((init.state().bg - bg_gt).cwiseAbs().maxCoeff(), 3.8e-3)
      << "estimated " << init.state().bg.transpose() << " truth " << bg_gt.transpose();
  const Eigen::Quaterniond q_gt(gt[0][4], gt[0][5], gt[0][6], gt[0][7]);
  const Eigen::Vector3d up_imu_gt = q_gt.toRotationMatrix().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_imu_est =
      init.state().R_world_imu.transpose() * Eigen::Vector3d::UnitZ();
  const double angle = std::acos(std::clamp(up_imu_gt.dot(up_imu_est), -1.0, 1.0));
  EXPECT_LT(angle, 0.86 * M_PI / 180.0) << "gravity direction error " << angle * 180 / M_PI << " deg";
  const Eigen::Vector3d ba_gt(gt[0][14], gt[0][15], gt[0][16]);
  std::printf("[figures] EuRoC MH_01 static start: gyro bias error %.5f rad/s (max axis), gravity "
              "direction %.3f deg, accel bias along gravity %.4f (truth %.4f) m/s^2\n",
              (init.state().bg - bg_gt).cwiseAbs().maxCoeff(), angle * 180 / M_PI,
              init.state().ba.dot(up_imu_est), ba_gt.dot(up_imu_gt));
}

// At rest |f| = |g|, so the accel bias component along gravity is observed by the static window
// (the horizontal one is not: it tilts the first map frame). The initial state must be at rest:
// R acc + g = 0. With ba = 0 and acc = mean f the filter started with a vertical acceleration
// of the bias (0.05 m/s^2 here): the simulated vehicle's static start then looked moving
// (test/regression/vehicle_tilt_test.cpp).
TEST(Initializer, StaticStartEstimatesTheAccelBiasAlongGravity) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Eigen::Matrix3d R_world_imu = so3::Exp(Eigen::Vector3d(0.1, -0.2, 0.7));
  const Eigen::Vector3d ba_imu(0.03, -0.02, 0.05);
  const Eigen::Vector3d f_true = R_world_imu.transpose() * Eigen::Vector3d(0.0, 0.0, 9.81);
  ImuConfig imu_config;
  imu_config.accel_unit = "m/s^2";
  Initializer init(imu_config, InitConfig{});
  for (int k = 0; k < 400 && !init.initialized(); ++k) {
    const Eigen::Vector3d n(noise(rng), noise(rng), noise(rng));
    init.addSample(sample(k * 0.005, Eigen::Vector3d::Zero(), f_true + ba_imu + n));
  }
  ASSERT_TRUE(init.initialized()) << init.status().message;
  ASSERT_TRUE(init.status().static_start) << init.status().message;
  const State& x = init.state();
  const Eigen::Vector3d up_imu = f_true.normalized();
  EXPECT_NEAR(x.ba.dot(up_imu), ba_imu.dot(up_imu), 5e-3) << "ba " << x.ba.transpose();
  EXPECT_LT((x.ba - x.ba.dot(up_imu) * up_imu).norm(), 1e-3) << "horizontal: not observable";
  EXPECT_LT((x.R_world_imu * x.acc_imu + x.gravity_world).norm(), 1e-9) << "at rest";
}

TEST(Initializer, DetectsAccelUnitOnRealXimuLog) {
  PWLIO_REQUIRE_REAL_CLIP(path, "imu/ximu/sensor_data.csv");
  const auto rows = test::readCsv(path);
  ASSERT_FALSE(rows.empty()) << "no rows in " << path;
  for (double factor : {1.0, 9.81}) {  // as logged (g), and converted to m/s^2
    Initializer init(ImuConfig{}, InitConfig{});
    for (std::size_t i = 0; i < rows.size() && !init.initialized(); ++i) {
      const auto& r = rows[i];
      const Eigen::Vector3d gyro = Eigen::Vector3d(r[1], r[2], r[3]) * M_PI / 180.0;
      init.addSample(sample(r[0], gyro, Eigen::Vector3d(r[4], r[5], r[6]) * factor));
    }
    ASSERT_TRUE(init.initialized()) << init.status().message;
    EXPECT_EQ(init.status().accel_unit, factor == 1.0 ? "g" : "m/s^2");
    EXPECT_NEAR(init.status().accel_scale, factor == 1.0 ? 9.81 : 1.0, 1e-12);
    EXPECT_NEAR((init.state().acc_imu).norm(), 9.81, 0.15);
  }
}

TEST(Initializer, WrongFixedUnitFailsWithReason) {
  ImuConfig imu_config;
  imu_config.accel_unit = "m/s^2";
  Initializer init(imu_config, InitConfig{});
  for (int i = 0; i < 300; ++i) init.addSample(sample(i * 0.005, {0, 0, 0}, {0, 0, 1.0}));
  EXPECT_FALSE(init.initialized());
  EXPECT_EQ(init.status().state, InitState::kFailed);
  EXPECT_NE(init.status().message.find("wrong unit"), std::string::npos) << init.status().message;
}

TEST(Initializer, MovingStartRefusedOrAcceptedAsConfigured) {
  test::SyntheticConfig sc;
  sc.static_s = -2.0;  // moving from the first sample
  sc.motion_scale = 3.0;
  const std::vector<ImuSample> imu = test::makeImu(sc);
  InitConfig no_moving;
  no_moving.allow_moving_start = false;
  Initializer refuse(ImuConfig{}, no_moving);
  for (std::size_t k = 0; k < 120; ++k) refuse.addSample(imu[k]);  // one 0.5 s window
  EXPECT_FALSE(refuse.initialized());
  EXPECT_NE(refuse.status().message.find("not static"), std::string::npos)
      << refuse.status().message;

  Initializer accept(ImuConfig{}, InitConfig{});
  std::size_t i = 0;
  while (i < imu.size() && !accept.addSample(imu[i])) ++i;
  ASSERT_TRUE(accept.initialized()) << accept.status().message;
  EXPECT_FALSE(accept.status().static_start);
  // Roll and pitch within the wider initial covariance (2 sigma).
  const Eigen::Matrix3d R_true = test::truePose(sc, imu[i].t - sc.t0).R_world_imu;
  const Eigen::Vector3d up_err = R_true.transpose() * Eigen::Vector3d::UnitZ() -
                                 accept.state().R_world_imu.transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(up_err.norm(), 2.0 * std::sqrt(accept.covariance()(0, 0)));
  EXPECT_GT(accept.covariance()(idx::kVel, idx::kVel), 0.5);
  // Gravity is left free (>= 0.3 m/s^2, a tilt of ~2 deg) so that the filter can align it with
  // the first map; pinned at 1e-3 the moving start drifted 4.6 m (docs/ESTIMATOR.md).
  EXPECT_GE(std::sqrt(accept.covariance()(idx::kGrav, idx::kGrav)), 0.3);
}

TEST(Initializer, DetectAccelUnitBands) {
  std::string unit;
  double scale = 0;
  EXPECT_TRUE(detectAccelUnit(1.0, 9.81, unit, scale));
  EXPECT_EQ(unit, "g");
  EXPECT_TRUE(detectAccelUnit(9.6, 9.81, unit, scale));
  EXPECT_EQ(unit, "m/s^2");
  EXPECT_FALSE(detectAccelUnit(3.0, 9.81, unit, scale));
  EXPECT_FALSE(detectAccelUnit(0.0, 9.81, unit, scale));
}

}  // namespace
}  // namespace pointwise_lio::core
