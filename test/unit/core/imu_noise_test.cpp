// Online IMU noise: the second-difference estimate against known white noise, its insensitivity
// to smooth motion and shocks, clipped channels, quantised data, and the online estimator's
// prior / seed / convergence.
#include "pointwise_lio/core/imu_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pointwise_lio::core {
namespace {

constexpr double kTwoPi = 6.283185307179586;

/// Samples at `rate` Hz for `duration` s: gyro = omega(t) + noise, accel = f(t) + noise.
struct SignalSpec {
  double rate = 200.0;
  double duration = 10.0;
  Eigen::Vector3d gyro_sigma = Eigen::Vector3d::Constant(0.01);
  Eigen::Vector3d accel_sigma = Eigen::Vector3d::Constant(0.1);
  double motion_hz = 0.0;       ///< smooth motion: amplitude below at this frequency
  double gyro_amplitude = 0.0;  ///< rad/s
  double accel_amplitude = 0.0; ///< m/s^2
  double shock_probability = 0.0;  ///< per sample, +-40 m/s^2 / +-5 rad/s
  unsigned seed = 1;
};

std::vector<ImuSample> signal(const SignalSpec& c) {
  std::mt19937 rng(c.seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ImuSample> out;
  const int count = static_cast<int>(c.rate * c.duration);
  for (int k = 0; k < count; ++k) {
    ImuSample s;
    s.t = 100.0 + k / c.rate;
    const double phase = std::sin(kTwoPi * c.motion_hz * s.t);
    for (int a = 0; a < 3; ++a) {
      s.gyro_imu[a] = c.gyro_amplitude * phase + c.gyro_sigma[a] * n(rng);
      s.accel_imu[a] = c.accel_amplitude * phase + c.accel_sigma[a] * n(rng);
    }
    s.accel_imu.z() += 9.81;
    if (u(rng) < c.shock_probability) {
      s.accel_imu.x() += 40.0;
      s.gyro_imu.y() -= 5.0;
    }
    out.push_back(s);
  }
  return out;
}

// 10 s at 200 Hz: each estimate within 8 % (the overlapping differences are correlated), the
// mean over 20 seeds within 2 % (no bias from the trimming correction).
TEST(ImuNoise, SecondDifferencesRecoverWhiteNoise) {
  for (double sigma : {0.002, 0.07, 1.0}) {
    double sum = 0.0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      SignalSpec c;
      c.gyro_sigma.setConstant(sigma);
      c.accel_sigma.setConstant(10.0 * sigma);
      c.seed = seed;
      const ImuNoise n = windowNoise(signal(c), 1.0, ImuNoise{});
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(n.gyro[a], sigma, 0.08 * sigma) << "axis " << a << " seed " << seed;
        EXPECT_NEAR(n.accel[a], 10.0 * sigma, 0.8 * sigma) << "axis " << a << " seed " << seed;
        sum += n.gyro[a] / sigma + n.accel[a] / (10.0 * sigma);
      }
    }
    EXPECT_NEAR(sum / 120.0, 1.0, 0.02) << "sigma " << sigma;
  }
}

TEST(ImuNoise, PerAxisAndEveryRate) {
  for (double rate : {100.0, 200.0, 400.0}) {
    SignalSpec c;
    c.rate = rate;
    c.gyro_sigma = Eigen::Vector3d(0.01, 0.03, 0.1);
    c.accel_sigma = Eigen::Vector3d(0.05, 0.2, 0.9);
    const ImuNoise n = windowNoise(signal(c), 1.0, ImuNoise{});
    EXPECT_LT((n.gyro - c.gyro_sigma).cwiseQuotient(c.gyro_sigma).cwiseAbs().maxCoeff(), 0.07);
    EXPECT_LT((n.accel - c.accel_sigma).cwiseQuotient(c.accel_sigma).cwiseAbs().maxCoeff(), 0.07);
  }
}

// A 2 Hz gait of 4 m/s^2 and 0.5 rad/s is motion, not noise: the estimate of a quiet IMU moves
// by less than 20 % (the per-sample std would read 2.8 m/s^2 and 0.35 rad/s). The leak grows as
// A (2 pi f / rate)^2: 2 rad/s at 2 Hz would read 0.0032 for 0.002 rad/s.
TEST(ImuNoise, SmoothMotionIsNotNoise) {
  SignalSpec c;
  c.gyro_sigma.setConstant(0.002);
  c.accel_sigma.setConstant(0.02);
  c.motion_hz = 2.0;
  c.gyro_amplitude = 0.5;
  c.accel_amplitude = 4.0;
  const ImuNoise n = windowNoise(signal(c), 1.0, ImuNoise{});
  EXPECT_LT(n.gyro.maxCoeff(), 1.2 * 0.002);
  EXPECT_LT(n.accel.maxCoeff(), 1.2 * 0.02);
}

// Footfall shocks on 2 % of the samples: trimmed away (an untrimmed rms would read ~6 m/s^2).
TEST(ImuNoise, ShocksAreTrimmed) {
  SignalSpec c;
  c.accel_sigma.setConstant(0.3);
  c.shock_probability = 0.02;
  const ImuNoise n = windowNoise(signal(c), 1.0, ImuNoise{});
  EXPECT_LT(n.accel.x(), 1.3 * 0.3);
  EXPECT_GT(n.accel.x(), 0.9 * 0.3);
  EXPECT_NEAR(n.accel.y(), 0.3, 0.03);
}

TEST(ImuNoise, EstimatorStartsFromThePriorAndConverges) {
  SignalSpec c;
  c.gyro_sigma = Eigen::Vector3d(0.05, 0.07, 0.09);
  c.accel_sigma = Eigen::Vector3d(0.5, 0.7, 0.9);
  ImuNoise prior;
  prior.gyro.setConstant(0.01);
  prior.accel.setConstant(0.1);
  ImuNoiseEstimator e(ImuNoiseEstimatorConfig{}, prior);
  const auto samples = signal(c);
  for (std::size_t k = 0; k < 50; ++k) e.add(samples[k]);  // 0.25 s: no block closed yet
  EXPECT_FALSE(e.learned());
  EXPECT_EQ(e.noise().gyro, prior.gyro);
  for (std::size_t k = 50; k < samples.size(); ++k) e.add(samples[k]);
  ASSERT_TRUE(e.learned());
  EXPECT_LT((e.noise().gyro - c.gyro_sigma).cwiseQuotient(c.gyro_sigma).cwiseAbs().maxCoeff(),
            0.08);
  EXPECT_LT((e.noise().accel - c.accel_sigma).cwiseQuotient(c.accel_sigma).cwiseAbs().maxCoeff(),
            0.08);
}

// A noise that rises (the robot starts trotting) is followed within about the window.
TEST(ImuNoise, EstimatorFollowsAChangeWithinItsWindow) {
  SignalSpec quiet, loud;
  quiet.accel_sigma.setConstant(0.05);
  loud.accel_sigma.setConstant(0.5);
  loud.seed = 2;
  ImuNoiseEstimatorConfig config;
  config.window_s = 2.0;
  ImuNoiseEstimator e(config, ImuNoise{});
  for (const auto& s : signal(quiet)) e.add(s);
  EXPECT_NEAR(e.noise().accel.x(), 0.05, 0.005);
  auto later = signal(loud);
  for (auto& s : later) s.t += 10.0;
  for (std::size_t k = 0; k < 200 * 6; ++k) e.add(later[k]);  // 6 s = 3 windows
  EXPECT_GT(e.noise().accel.x(), 0.9 * 0.5 * std::sqrt(1.0 - std::exp(-3.0)));
}

TEST(ImuNoise, ClippedChannelsAreLeftOut) {
  SignalSpec c;
  c.gyro_sigma.setConstant(0.02);
  ImuNoiseEstimator e(ImuNoiseEstimatorConfig{}, ImuNoise{});
  for (auto s : signal(c)) {
    s.gyro_imu.x() = 35.0;  // pinned at the range: says nothing about the noise
    e.add(s, 0b001, 0);
  }
  EXPECT_EQ(e.noise().gyro.x(), ImuNoise{}.gyro.x());  // still the prior
  EXPECT_NEAR(e.noise().gyro.y(), 0.02, 0.002);
}

TEST(ImuNoise, QuantisedDataAreFloored) {
  std::vector<ImuSample> constant(400);
  for (std::size_t k = 0; k < constant.size(); ++k) {
    constant[k].t = k * 0.005;
    constant[k].accel_imu = Eigen::Vector3d(0, 0, 9.81);
  }
  ImuNoiseEstimatorConfig config;
  ImuNoiseEstimator e(config, ImuNoise{});
  e.seed(windowNoise(constant, 1.0, ImuNoise{}));
  for (const auto& s : constant) e.add(s);
  EXPECT_GE(e.noise().gyro.minCoeff(), config.gyro_floor);
  EXPECT_GE(e.noise().accel.minCoeff(), config.accel_floor);
}

TEST(ImuNoise, GapsAreNotDifferenced) {
  SignalSpec c;
  c.accel_sigma.setConstant(0.1);
  c.motion_hz = 0.5;
  c.accel_amplitude = 20.0;  // a 0.5 s gap over this motion would look like a large difference
  auto samples = signal(c);
  std::vector<ImuSample> with_gaps;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (k % 200 < 100) with_gaps.push_back(samples[k]);
  }
  const ImuNoise n = windowNoise(with_gaps, 1.0, ImuNoise{});
  EXPECT_NEAR(n.accel.x(), 0.1, 0.015);
}

}  // namespace
}  // namespace pointwise_lio::core
