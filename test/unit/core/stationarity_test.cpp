// Stationarity: a vibrating, noisy IMU that stands is still; walking, trotting and turning are
// not, whatever the noise.
#include "pointwise_lio/core/stationarity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pointwise_lio::core {
namespace {

constexpr double kTwoPi = 6.283185307179586;

struct Platform {
  double rate = 200.0;
  double gyro_sigma = 0.002;       ///< white, rad/s per sample
  double accel_sigma = 0.02;       ///< white, m/s^2 per sample
  double vibration_hz = 0.0;       ///< narrowband vibration (standing robot: motors, fans)
  double vibration_accel = 0.0;    ///< m/s^2 amplitude
  double vibration_gyro = 0.0;     ///< rad/s amplitude
  double gait_hz = 0.0;            ///< body bounce and sway of walking
  double gait_accel = 0.0;         ///< m/s^2 amplitude, vertical
  double gait_gyro = 0.0;          ///< rad/s amplitude, roll
};

std::vector<ImuSample> window(const Platform& p, unsigned seed, double duration = 0.5) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> phase0(0.0, kTwoPi);
  const double pv = phase0(rng), pg = phase0(rng);
  std::vector<ImuSample> out;
  for (int k = 0; k <= static_cast<int>(duration * p.rate); ++k) {
    ImuSample s;
    s.t = k / p.rate;
    const double vib = std::sin(kTwoPi * p.vibration_hz * s.t + pv);
    const double gait = std::sin(kTwoPi * p.gait_hz * s.t + pg);
    s.gyro_imu = Eigen::Vector3d(0.004, -0.002, 0.001);  // bias
    s.gyro_imu.x() += p.gait_gyro * gait + p.vibration_gyro * vib;
    s.accel_imu = Eigen::Vector3d(0.1, -0.05, 9.81);
    s.accel_imu.z() += p.gait_accel * gait + p.vibration_accel * vib;
    for (int a = 0; a < 3; ++a) {
      s.gyro_imu[a] += p.gyro_sigma * n(rng);
      s.accel_imu[a] += p.accel_sigma * n(rng);
    }
    out.push_back(s);
  }
  return out;
}

int stillCount(const Platform& p, int trials) {
  int still = 0;
  for (int i = 0; i < trials; ++i) {
    const auto w = window(p, 100 + i);
    if (checkMotion(w, 1.0, windowNoise(w, 1.0, ImuNoise{}), StationarityConfig{}).still()) {
      ++still;
    }
  }
  return still;
}

TEST(Stationarity, QuietImuAtRestIsStill) { EXPECT_EQ(stillCount(Platform{}, 200), 200); }

// The standing legged robot (0.07 rad/s, 0.7 m/s^2 per sample at 200 Hz), a 400 Hz
// IMU of 0.1 / 1.0, and motor vibration of 3 m/s^2 / 0.3 rad/s at 27 Hz: all still.
TEST(Stationarity, VibratingRobotThatStandsIsStill) {
  Platform legged;
  legged.gyro_sigma = 0.07;
  legged.accel_sigma = 0.7;
  EXPECT_GE(stillCount(legged, 200), 198);
  Platform fast = legged;
  fast.rate = 400.0;
  fast.gyro_sigma = 0.1;
  fast.accel_sigma = 1.0;
  EXPECT_GE(stillCount(fast, 200), 198);
  Platform motors;
  motors.vibration_hz = 27.0;
  motors.vibration_accel = 3.0;
  motors.vibration_gyro = 0.3;
  EXPECT_GE(stillCount(motors, 200), 198);
}

// Walking (1.9 Hz, 1.5 m/s^2 bounce, 0.3 rad/s sway) and trotting (2 Hz, 3 m/s^2) are motion,
// with a quiet IMU and with a vibrating one.
TEST(Stationarity, WalkingAndTrottingAreMotion) {
  Platform walk;
  walk.gait_hz = 1.9;
  walk.gait_accel = 1.5;
  walk.gait_gyro = 0.3;
  EXPECT_EQ(stillCount(walk, 100), 0);
  Platform trot;
  trot.gait_hz = 2.0;
  trot.gait_accel = 3.0;
  trot.gait_gyro = 0.2;
  trot.gyro_sigma = 0.07;
  trot.accel_sigma = 0.7;
  EXPECT_EQ(stillCount(trot, 100), 0);
}

TEST(Stationarity, ReportsWhatTheWindowIntegratesTo) {
  Platform turn;
  turn.gait_hz = 1.0;
  turn.gait_gyro = 0.5;  // sway of +-0.08 rad
  const auto w = window(turn, 1);
  const MotionCheck m = checkMotion(w, 1.0, windowNoise(w, 1.0, ImuNoise{}), StationarityConfig{});
  EXPECT_GT(m.rotation_rad, 0.03);
  EXPECT_FALSE(m.still());
  EXPECT_LT(m.velocity_m_s, m.velocity_bound_m_s);
}

}  // namespace
}  // namespace pointwise_lio::core
