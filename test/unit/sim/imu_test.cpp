// IMU model: noise-free samples dead-reckoned at a high rate reproduce the ground truth; the
// static start reads gravity; clipping happens exactly at the range; g units; timing options.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "pointwise_lio/sim/simulator.hpp"
#include "pointwise_lio/sim/trajectory.hpp"

namespace pointwise_lio::sim {
namespace {

SimConfig imuOnly(const std::string& trajectory, double duration) {
  SimConfig c;
  c.trajectory = trajectory;
  c.scene = "warehouse";
  c.lidar_enabled = false;  // these tests look at the IMU only
  c.duration_s = duration;
  c.imu_rate_hz = 400.0;
  c.noise_free = true;
  c.gyro_range_rad_s = 1e3;
  c.accel_range_m_s2 = 1e4;
  return c;
}

Eigen::Quaterniond expq(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, w / a));
}

class DeadReckoning : public ::testing::TestWithParam<std::string> {};

TEST_P(DeadReckoning, NoiseFreeImuReproducesGroundTruth) {
  const double duration = 10.0;
  const Recording rec = simulate(imuOnly(GetParam(), duration));
  ASSERT_EQ(rec.imu.size(), rec.ground_truth.size());
  // Start from the true pose and velocity (zero: static start); midpoint integration.
  Eigen::Quaterniond q = rec.ground_truth[0].q_world_imu;
  Eigen::Vector3d p = rec.ground_truth[0].p_world_imu, v = Eigen::Vector3d::Zero();
  double worst_p = 0.0, worst_q = 0.0;
  for (size_t k = 0; k + 1 < rec.imu.size(); ++k) {
    const double dt = rec.imu[k + 1].t - rec.imu[k].t;
    const Eigen::Vector3d w = 0.5 * (rec.imu[k].gyro_imu + rec.imu[k + 1].gyro_imu);
    const Eigen::Quaterniond q_next = q * expq(w * dt);
    const Eigen::Vector3d a0 = q * rec.imu[k].accel_imu + gravityWorld();
    const Eigen::Vector3d a1 = q_next * rec.imu[k + 1].accel_imu + gravityWorld();
    p += v * dt + (2.0 * a0 + a1) / 6.0 * dt * dt;
    v += 0.5 * (a0 + a1) * dt;
    q = q_next.normalized();
    const GroundTruthPose& gt = rec.ground_truth[k + 1];
    worst_p = std::max(worst_p, (p - gt.p_world_imu).norm());
    worst_q = std::max(worst_q, Eigen::AngleAxisd(gt.q_world_imu.conjugate() * q).angle());
  }
  RecordProperty("worst_position_error_m", std::to_string(worst_p));
  std::printf("%s: worst position error %.2e m, rotation %.2e rad\n", GetParam().c_str(), worst_p,
              worst_q);
  // Second-order integration at 400 Hz over 10 s: sub-mm for smooth motion.
  EXPECT_LT(worst_p, GetParam() == "aggressive" ? 0.01 : 1e-3) << GetParam();
  EXPECT_LT(worst_q, GetParam() == "aggressive" ? 1e-3 : 1e-4) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(All, DeadReckoning, ::testing::ValuesIn(trajectoryNames()));

TEST(Imu, StaticStartReadsGravityAndNoRotation) {
  const Recording rec = simulate(imuOnly("handheld", 5.0));
  for (const core::ImuSample& s : rec.imu) {
    if (s.t - rec.config.start_time_s > 0.9) break;
    EXPECT_NEAR(s.accel_imu.norm(), 9.81, 1e-9);
    EXPECT_LT(s.gyro_imu.norm(), 1e-12);
  }
}

TEST(Imu, ClippingHappensExactlyAtTheRange) {
  SimConfig c = imuOnly("aggressive", 12.0);
  c.gyro_range_rad_s = 35.0;
  c.accel_range_m_s2 = 78.4532;
  const Recording clipped = simulate(c);
  const Recording truth = simulate(imuOnly("aggressive", 12.0));
  ASSERT_EQ(clipped.imu.size(), truth.imu.size());
  int gyro_clipped = 0, accel_clipped = 0;
  for (size_t k = 0; k < truth.imu.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      const double w = truth.imu[k].gyro_imu[i], a = truth.imu[k].accel_imu[i];
      EXPECT_EQ(clipped.imu[k].gyro_imu[i], std::clamp(w, -35.0, 35.0));
      EXPECT_EQ(clipped.imu[k].accel_imu[i], std::clamp(a, -78.4532, 78.4532));
      gyro_clipped += std::abs(w) > 35.0;
      accel_clipped += std::abs(a) > 78.4532;
    }
  }
  EXPECT_GT(gyro_clipped, 50) << "the aggressive spins must exceed a 35 rad/s gyro";
  EXPECT_GT(accel_clipped, 5) << "the aggressive shakes must exceed an 8 g accelerometer";
}

TEST(Imu, AccelInGAndNoiseStatistics) {
  SimConfig c = imuOnly("handheld", 4.0);
  c.accel_in_g = true;
  const Recording g = simulate(c);
  const Recording ms2 = simulate(imuOnly("handheld", 4.0));
  for (size_t k = 0; k < g.imu.size(); ++k) {
    EXPECT_NEAR(g.imu[k].accel_imu.x() * kStandardGravity, ms2.imu[k].accel_imu.x(), 1e-12);
  }
  // With the quiet (ideal) IMU's noise: the static part's spread matches its white noise.
  SimConfig n = imuOnly("handheld", 4.0);
  setIdeal(n);
  n.noise_free = false;
  n.duration_s = 40.0;
  n.static_start_s = 30.0;
  const Recording noisy = simulate(n);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  int count = 0;
  for (const core::ImuSample& s : noisy.imu) {
    if (s.t - n.start_time_s > 29.0) break;
    sum += s.gyro_imu;
    sum2 += s.gyro_imu.cwiseAbs2();
    ++count;
  }
  const Eigen::Vector3d mean = sum / count;
  const Eigen::Vector3d stddev = (sum2 / count - mean.cwiseAbs2()).cwiseSqrt();
  const double white = imuPreset("quiet").gyro_noise_density * std::sqrt(n.imu_rate_hz);
  EXPECT_NEAR(stddev.x(), white, 0.2 * white);
  EXPECT_NEAR(mean.x(), noisy.gyro_bias_initial.x(), 4e-4);
}

TEST(Imu, JitterAndDropouts) {
  SimConfig c = imuOnly("legged", 10.0);
  c.imu_time_jitter_s = 0.0005;
  c.imu_dropout_probability = 0.1;
  const Recording rec = simulate(c);
  const double n = rec.ground_truth.size();
  EXPECT_NEAR(rec.imu.size() / n, 0.9, 0.03);
  double max_jitter = 0.0;
  for (size_t k = 1; k < rec.imu.size(); ++k) {
    EXPECT_GT(rec.imu[k].t, rec.imu[k - 1].t);
    const double nominal = std::round((rec.imu[k].t - c.start_time_s) * c.imu_rate_hz) / c.imu_rate_hz;
    max_jitter = std::max(max_jitter, std::abs(rec.imu[k].t - c.start_time_s - nominal));
  }
  EXPECT_GT(max_jitter, 0.0005);
  EXPECT_LE(max_jitter, 0.4 / c.imu_rate_hz + 1e-9);
}

}  // namespace
}  // namespace pointwise_lio::sim
