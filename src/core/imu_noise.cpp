#include "pointwise_lio/core/imu_noise.hpp"

#include <algorithm>
#include <cmath>

namespace pointwise_lio::core {
namespace {

constexpr double kKeptFraction = 0.9;
/// E[d^2 | |d| <= q90] / sigma_d^2 for a Gaussian: 1 - 2 q phi(q) / 0.9 with q = 1.64485.
constexpr double kTrimmedVarianceRatio = 0.622989;
constexpr double kSecondDifferenceVariance = 6.0;  ///< var(d) / sigma^2 for white noise
constexpr std::size_t kMinValues = 8;

/// True when the two sample intervals around the middle sample are alike (no gap, no dropout).
bool regularTriple(double t0, double t1, double t2) {
  const double a = t1 - t0, b = t2 - t1;
  return a > 0.0 && b > 0.0 && std::abs(a - b) <= 0.2 * std::max(a, b);
}

Eigen::Matrix<double, 6, 1> stacked(const ImuSample& s, double accel_scale) {
  Eigen::Matrix<double, 6, 1> v;
  v << s.gyro_imu, s.accel_imu * accel_scale;
  return v;
}

}  // namespace

double noiseFromSecondDifferences(std::vector<double> abs_d) {
  if (abs_d.size() < kMinValues) return 0.0;
  const auto kept = static_cast<std::size_t>(kKeptFraction * static_cast<double>(abs_d.size()));
  std::nth_element(abs_d.begin(), abs_d.begin() + static_cast<std::ptrdiff_t>(kept), abs_d.end());
  double sum = 0.0;
  for (std::size_t i = 0; i < kept; ++i) sum += abs_d[i] * abs_d[i];
  const double trimmed_ms = sum / static_cast<double>(kept);
  return std::sqrt(trimmed_ms / (kTrimmedVarianceRatio * kSecondDifferenceVariance));
}

ImuNoise windowNoise(const std::vector<ImuSample>& samples, double accel_scale,
                     const ImuNoise& fallback) {
  std::array<std::vector<double>, 6> d;
  for (std::size_t k = 1; k + 1 < samples.size(); ++k) {
    if (!regularTriple(samples[k - 1].t, samples[k].t, samples[k + 1].t)) continue;
    const Eigen::Matrix<double, 6, 1> dd = stacked(samples[k + 1], accel_scale) -
                                           2.0 * stacked(samples[k], accel_scale) +
                                           stacked(samples[k - 1], accel_scale);
    for (int c = 0; c < 6; ++c) d[c].push_back(std::abs(dd[c]));
  }
  ImuNoise out = fallback;
  for (int c = 0; c < 6; ++c) {
    const double sigma = noiseFromSecondDifferences(std::move(d[c]));
    if (sigma <= 0.0) continue;
    if (c < 3) {
      out.gyro[c] = sigma;
    } else {
      out.accel[c - 3] = sigma;
    }
  }
  return out;
}

ImuNoiseEstimator::ImuNoiseEstimator(const ImuNoiseEstimatorConfig& config,
                                     const ImuNoise& prior)
    : config_(config), noise_(prior) {}

void ImuNoiseEstimator::seed(const ImuNoise& noise) {
  variance_ << noise.gyro.cwiseAbs2(), noise.accel.cwiseAbs2();
  learned_ = true;
  noise_.gyro = noise.gyro.cwiseMax(config_.gyro_floor);
  noise_.accel = noise.accel.cwiseMax(config_.accel_floor);
}

void ImuNoiseEstimator::add(const ImuSample& sample, unsigned gyro_clipped,
                            unsigned accel_clipped) {
  const unsigned clipped = gyro_clipped | (accel_clipped << 3);
  if (history_ == 2 && regularTriple(previous_[0].t, previous_[1].t, sample.t)) {
    if (!block_open_) {
      block_open_ = true;
      block_start_ = previous_[1].t;
    }
    const Eigen::Matrix<double, 6, 1> dd =
        stacked(sample, 1.0) - 2.0 * stacked(previous_[1], 1.0) + stacked(previous_[0], 1.0);
    const unsigned any_clipped = clipped | previous_clipped_[0] | previous_clipped_[1];
    for (int c = 0; c < 6; ++c) {
      if (!(any_clipped & (1u << c))) block_[c].push_back(std::abs(dd[c]));
    }
    if (sample.t - block_start_ >= config_.block_s) closeBlock();
  }
  // Keep the last two samples: previous_[0] is k-2, previous_[1] is k-1.
  if (history_ == 2) {
    previous_[0] = previous_[1];
    previous_clipped_[0] = previous_clipped_[1];
  }
  const int slot = std::min(history_, 1);
  previous_[slot] = sample;
  previous_clipped_[slot] = clipped;
  history_ = std::min(2, history_ + 1);
}

void ImuNoiseEstimator::closeBlock() {
  block_open_ = false;
  const double weight = std::min(1.0, config_.block_s / config_.window_s);
  for (int c = 0; c < 6; ++c) {
    const double sigma = noiseFromSecondDifferences(std::move(block_[c]));
    block_[c].clear();
    if (sigma <= 0.0) continue;  // too few unclipped values in this block
    variance_[c] = learned_ ? (1.0 - weight) * variance_[c] + weight * sigma * sigma
                            : sigma * sigma;
  }
  if (!learned_ && (variance_.array() > 0.0).any()) learned_ = true;
  for (int a = 0; a < 3; ++a) {
    if (variance_[a] > 0.0) noise_.gyro[a] = std::max(config_.gyro_floor, std::sqrt(variance_[a]));
    if (variance_[a + 3] > 0.0) {
      noise_.accel[a] = std::max(config_.accel_floor, std::sqrt(variance_[a + 3]));
    }
  }
}

}  // namespace pointwise_lio::core
