// IMU model: exact specific force and angular rate of the IMU frame (the body's, turned by the
// mount) from the trajectory's derivatives, then
//   measured = M (exact + vibration) + b0 + walk(t) + d (1 - exp(-t / T)) + white noise,
// (M: scale factor and misalignment), per-channel clipping, unit and timing options.
#include <algorithm>
#include <cmath>

#include "sim_internal.hpp"

namespace pointwise_lio::sim::detail {
namespace {

constexpr std::uint64_t kImuStream = 1;
constexpr std::uint64_t kImuCalibrationStream = 6;
constexpr double kRampS = 2.0;  ///< the trajectories' ramp to full speed after the static start

/// Three draws in a fixed order (function arguments have no evaluation order).
Eigen::Vector3d normal3(Random& rng) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = rng.normal();
  return v;
}

Eigen::Vector3d clip(const Eigen::Vector3d& v, double range) {
  if (range <= 0.0) return v;
  return v.cwiseMax(-range).cwiseMin(range);
}

/// I + scale errors on the diagonal + misalignment (cross-axis sensitivity) off it.
Eigen::Matrix3d errorMatrix(Random& rng, double scale_std, double misalignment_deg) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  const double misalignment = misalignment_deg * 3.14159265358979323846 / 180.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) M(i, j) += (i == j ? scale_std : misalignment) * rng.normal();
  }
  return M;
}

/// Exact measurements: every error of the model zero.
ImuErrorModel exactModel() {
  ImuErrorModel m;
  m.gyro_noise_density = m.accel_noise_density = 0.0;
  m.gyro_bias_walk = m.accel_bias_walk = 0.0;
  m.gyro_bias_initial = m.accel_bias_initial = 0.0;
  m.vibration = VibrationModel();
  return m;
}

}  // namespace

double ErrorStats::rmsStd() const {
  if (n_ < 2) return 0.0;
  const Eigen::Vector3d mean = sum_ / static_cast<double>(n_);
  const Eigen::Vector3d var = (sum2_ / static_cast<double>(n_) - mean.cwiseAbs2()).cwiseMax(0.0);
  return std::sqrt(var.mean());
}

ImuTruth drawImuTruth(const SimConfig& config) {
  ImuTruth t;
  t.model = resolveImuModel(config, &t.preset);
  if (config.noise_free) t.model = exactModel();
  t.mount = config.imu_mount;
  t.mount_rpy_deg = imuMountRpyDeg(config.imu_mount);
  t.R_body_imu = rotationFromRpyDeg(t.mount_rpy_deg);
  Random rng(config.seed, kImuCalibrationStream);
  const ImuErrorModel& m = t.model;
  t.gyro_error_matrix = errorMatrix(rng, m.gyro_scale_error, m.gyro_misalignment_deg);
  t.accel_error_matrix = errorMatrix(rng, m.accel_scale_error, m.accel_misalignment_deg);
  t.gyro_bias_drift = m.gyro_bias_drift * normal3(rng);
  t.accel_bias_drift = m.accel_bias_drift * normal3(rng);
  return t;
}

ImuGenerator::ImuGenerator(const SimConfig& config, const Trajectory& trajectory)
    : config_(config),
      trajectory_(trajectory),
      truth_(drawImuTruth(config)),
      model_(truth_.model),
      rng_(config.seed, kImuStream),
      vibration_(truth_.model.vibration, config.seed, 1.0 / config.imu_rate_hz),
      dt_(1.0 / config.imu_rate_hz),
      count_(static_cast<std::int64_t>(std::floor(config.duration_s * config.imu_rate_hz + 1e-9)) +
             1) {
  b_gyro_ = model_.gyro_bias_initial * normal3(rng_);
  b_accel_ = model_.accel_bias_initial * normal3(rng_);
  gyro_bias_initial_ = b_gyro_;
  accel_bias_initial_ = b_accel_;
}

ImuTruth ImuGenerator::truth() const {
  ImuTruth t = truth_;
  t.standing_gyro_std = standing_gyro_.rmsStd();
  t.standing_accel_std = standing_accel_.rmsStd();
  t.moving_gyro_std = moving_gyro_.rmsStd();
  t.moving_accel_std = moving_accel_.rmsStd();
  t.standing_samples = standing_gyro_.count();
  t.moving_samples = moving_gyro_.count();
  return t;
}

void ImuGenerator::addErrors(double t, const TrajectorySample& body,
                             const Eigen::Vector3d& omega_imu, const Eigen::Vector3d& f_imu,
                             Eigen::Vector3d& gyro, Eigen::Vector3d& accel) {
  Eigen::Vector3d vib_gyro, vib_accel;  // body frame
  vibration_.next(t, body.v_world.norm(), f_imu.norm() / kStandardGravity, vib_gyro, vib_accel);
  const Eigen::Matrix3d R_imu_body = truth_.R_body_imu.transpose();
  const double drift = 1.0 - std::exp(-t / model_.bias_drift_time_s);
  const double sqrt_rate = std::sqrt(config_.imu_rate_hz);
  accel = truth_.accel_error_matrix * (f_imu + R_imu_body * vib_accel) + b_accel_ +
          drift * truth_.accel_bias_drift + model_.accel_noise_density * sqrt_rate * normal3(rng_);
  gyro = truth_.gyro_error_matrix * (omega_imu + R_imu_body * vib_gyro) + b_gyro_ +
         drift * truth_.gyro_bias_drift + model_.gyro_noise_density * sqrt_rate * normal3(rng_);
  b_accel_ += model_.accel_bias_walk * std::sqrt(dt_) * normal3(rng_);
  b_gyro_ += model_.gyro_bias_walk * std::sqrt(dt_) * normal3(rng_);
  // Measured spread of the error at rest and at full speed (meta.yaml truth).
  if (!config_.moving_start && t < config_.static_start_s) {
    standing_gyro_.add(gyro - omega_imu);
    standing_accel_.add(accel - f_imu);
  } else if (t >= (config_.moving_start ? 0.0 : config_.static_start_s + kRampS)) {
    moving_gyro_.add(gyro - omega_imu);
    moving_accel_.add(accel - f_imu);
  }
}

bool ImuGenerator::next(GroundTruthPose& pose, core::ImuSample& sample, bool& kept) {
  if (k_ >= count_) return false;
  const SimConfig& config = config_;
  const double t = k_ * dt_;
  ++k_;
  // The trajectory moves the body; the IMU frame is the body's turned by the mount.
  const TrajectorySample body = trajectory_.evaluate(t);
  const Eigen::Quaterniond q_body_imu(truth_.R_body_imu);
  pose.t = config.start_time_s + t;
  pose.q_world_imu = body.q_world_imu * q_body_imu;
  pose.p_world_imu = body.p_world_imu;

  // f_imu = R_world_imu^T (a_world - g_world); omega_imu = R_body_imu^T omega_body.
  const Eigen::Vector3d f_imu = pose.q_world_imu.conjugate() * (body.a_world - gravityWorld());
  const Eigen::Vector3d omega_imu = truth_.R_body_imu.transpose() * body.omega_imu;
  Eigen::Vector3d accel = f_imu, gyro = omega_imu;
  if (!config.noise_free) addErrors(t, body, omega_imu, f_imu, gyro, accel);
  // Timing options draw from the same stream only when enabled (default output unchanged).
  double stamp = pose.t;
  if (config.imu_time_jitter_s > 0.0) {
    const double jitter =
        std::clamp(config.imu_time_jitter_s * rng_.normal(), -0.4 * dt_, 0.4 * dt_);
    stamp = std::max(pose.t + jitter, last_stamp_ + 1e-6);
  }
  kept = !(config.imu_dropout_probability > 0.0 &&
           rng_.uniform() < config.imu_dropout_probability);
  if (!kept) return true;
  sample.t = stamp;
  sample.gyro_imu = clip(gyro, config.gyro_range_rad_s);
  sample.accel_imu = clip(accel, config.accel_range_m_s2);
  if (config.accel_in_g) sample.accel_imu /= kStandardGravity;
  last_stamp_ = stamp;
  return true;
}

void simulateImu(const SimConfig& config, const Trajectory& trajectory, Recording& out) {
  ImuGenerator imu(config, trajectory);
  out.gyro_bias_initial = imu.gyroBiasInitial();
  out.accel_bias_initial = imu.accelBiasInitial();
  out.imu.reserve(imu.count());
  out.ground_truth.reserve(imu.count());
  GroundTruthPose pose;
  core::ImuSample sample;
  bool kept = false;
  while (imu.next(pose, sample, kept)) {
    out.ground_truth.push_back(pose);
    if (kept) out.imu.push_back(sample);
  }
  out.imu_count = out.imu.size();
  out.imu_truth = imu.truth();
}

}  // namespace pointwise_lio::sim::detail
