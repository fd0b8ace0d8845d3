// IMU white noise learned from the data. A user knows the datasheet noise at best, and the
// vibration of a legged robot, a drone or a vehicle multiplies it; the configured imu/gyro_noise
// and imu/accel_noise are therefore only priors. The estimate comes from the IMU signal itself,
// independent of the filter: the second difference d_k = x_{k+1} - 2 x_k + x_{k-1} of white noise
// of std sigma has variance 6 sigma^2, while smooth motion contributes only x'' dt^2 (a 2 Hz gait
// of 4 m/s^2 adds 0.008 m/s^2 at 200 Hz). The largest 10 % of |d| per block are left out (shocks,
// spin-ups, saturation edges), and the trimmed mean square is corrected for the trimming.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "pointwise_lio/core/types.hpp"

namespace pointwise_lio::core {

/// Per-axis white-noise std of one IMU sample.
struct ImuNoise {
  Eigen::Vector3d gyro = Eigen::Vector3d::Constant(0.01);   ///< rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Constant(0.1);   ///< m/s^2
};

/// Settings of the online estimate (imu/ section of the config).
struct ImuNoiseEstimatorConfig {
  double block_s = 0.5;    ///< one robust estimate per block of this length
  double window_s = 5.0;   ///< blocks are averaged with this time constant (variance domain)
  double gyro_floor = 1e-4;   ///< rad/s: quantised, nearly noise-free data never reach zero
  double accel_floor = 1e-3;  ///< m/s^2
};

/// Robust white-noise std of one channel from the second differences of regularly spaced
/// samples (|d| values already computed). Returns 0 for fewer than 8 values.
double noiseFromSecondDifferences(std::vector<double> abs_d);

/// Per-axis noise of a window of samples (accel in m/s^2), e.g. the initialisation window.
/// Triples whose two intervals differ by more than 20 % (gaps, dropouts) are skipped.
ImuNoise windowNoise(const std::vector<ImuSample>& samples, double accel_scale,
                     const ImuNoise& fallback);

class ImuNoiseEstimator {
 public:
  ImuNoiseEstimator(const ImuNoiseEstimatorConfig& config, const ImuNoise& prior);
  /// One sample in SI units; `gyro_clipped` / `accel_clipped` flag saturated axes (bits 0..2),
  /// whose differences are left out.
  void add(const ImuSample& sample, unsigned gyro_clipped = 0, unsigned accel_clipped = 0);
  /// Starts the estimate from a known value (e.g. the initialisation window's).
  void seed(const ImuNoise& noise);
  /// The current estimate: the prior until the first block (or seed), floored.
  const ImuNoise& noise() const { return noise_; }
  bool learned() const { return learned_; }

 private:
  void closeBlock();

  ImuNoiseEstimatorConfig config_;
  ImuNoise noise_;
  Eigen::Matrix<double, 6, 1> variance_ = Eigen::Matrix<double, 6, 1>::Zero();
  bool learned_ = false;
  int history_ = 0;  ///< samples held in previous_ (0..2)
  std::array<ImuSample, 2> previous_;
  std::array<unsigned, 2> previous_clipped_{};
  std::array<std::vector<double>, 6> block_;  ///< |d| per channel (gyro xyz, accel xyz)
  bool block_open_ = false;
  double block_start_ = 0.0;
};

}  // namespace pointwise_lio::core
