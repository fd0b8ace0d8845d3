#include "pointwise_lio/core/initializer.hpp"

#include "pointwise_lio/core/so3.hpp"
#include "pointwise_lio/core/stationarity.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

namespace pointwise_lio::core {
namespace {

// Priors that are not tuning knobs: the position defines the world origin (only kept off zero
// for conditioning), gravity's magnitude is known, and omega / acc are measured directly by the
// very next IMU sample, so their prior only has to be wide enough not to fight it.
constexpr double kPositionStd = 1e-3;       ///< m
constexpr double kGyroBiasStdFloor = 1e-3;  ///< rad/s, added to the window's standard error
constexpr double kStaticOmegaStd = 0.05;    ///< rad/s
constexpr double kMovingOmegaStd = 0.5;     ///< rad/s
constexpr double kStaticAccStd = 0.2;       ///< m/s^2
constexpr double kMovingAccStd = 2.0;       ///< m/s^2

struct WindowStats {
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero();  ///< raw accel unit
};

WindowStats windowStats(const std::vector<ImuSample>& window) {
  WindowStats s;
  const double n = static_cast<double>(window.size());
  for (const ImuSample& m : window) {
    s.gyro_mean += m.gyro_imu / n;
    s.accel_mean += m.accel_imu / n;
  }
  return s;
}

double rms(const Eigen::Vector3d& v) { return std::sqrt(v.squaredNorm() / 3.0); }

std::string fmt(double value) {
  std::ostringstream o;
  o.precision(4);
  o << value;
  return o.str();
}

std::string describe(const MotionCheck& m) {
  return "rotation " + fmt(m.rotation_rad) + " of " + fmt(m.rotation_bound_rad) +
         " rad, velocity change " + fmt(m.velocity_m_s) + " of " + fmt(m.velocity_bound_m_s) +
         " m/s";
}

// Mean specific force expressed in the frame of the last sample: each reading is rotated by
// the gyro-integrated rotation from its time to the end of the window, so that the sensor's
// own rotation during a moving start does not smear the gravity direction.
Eigen::Vector3d meanForceInLastFrame(const std::vector<ImuSample>& window) {
  Eigen::Matrix3d R_last_k = Eigen::Matrix3d::Identity();
  Eigen::Vector3d sum = window.back().accel_imu;
  for (std::size_t k = window.size() - 1; k-- > 0;) {
    const double dt = window[k + 1].t - window[k].t;
    const Eigen::Vector3d w = 0.5 * (window[k].gyro_imu + window[k + 1].gyro_imu);
    R_last_k = R_last_k * so3::Exp(-w * dt);  // R_last_k = R_last_{k+1} R_{k+1}_k
    sum += R_last_k * window[k].accel_imu;
  }
  return sum / static_cast<double>(window.size());
}

// At rest f = R^T (-g_world) + ba and |g_world| is known, so |f| - |g| is the bias along the
// specific force. (The horizontal bias is not separable from the tilt: it stays in R, i.e. in
// the first map's frame.) Left in acc with ba = 0, it was a vertical acceleration of the filter
// that made the static check see motion (docs/ESTIMATOR.md, accel bias at a static start).
Eigen::Vector3d biasAlongGravity(const Eigen::Vector3d& f_imu, double gravity_m_s2) {
  return (f_imu.norm() - gravity_m_s2) * f_imu.normalized();
}

}  // namespace

bool detectAccelUnit(double mean_norm, double gravity_m_s2, std::string& unit, double& scale,
                     double tolerance) {
  // Bands of +-tolerance (40 %): wide enough for a moving start, far apart (1 g vs 9.81).
  const double lo = 1.0 - tolerance, hi = 1.0 + tolerance;
  if (mean_norm > lo && mean_norm < hi) {
    unit = "g";
    scale = gravity_m_s2;
    return true;
  }
  if (mean_norm > lo * gravity_m_s2 && mean_norm < hi * gravity_m_s2) {
    unit = "m/s^2";
    scale = 1.0;
    return true;
  }
  return false;
}

Eigen::Matrix3d gravityAlignedRotation(const Eigen::Vector3d& f_imu) {
  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(f_imu.normalized(), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
}

Initializer::Initializer(const ImuConfig& imu, const InitConfig& init) : imu_(imu), init_(init) {
  reset();
}

void Initializer::reset() {
  window_.clear();
  status_ = InitStatus{};
  status_.message = "waiting for IMU data";
}

bool Initializer::addSample(const ImuSample& raw) {
  if (initialized()) return true;
  window_.push_back(raw);
  if (status_.state == InitState::kWaitingForImu) status_.state = InitState::kCollecting;
  const double span = window_.back().t - window_.front().t;
  if (span < init_.static_duration_s ||
      window_.size() < static_cast<std::size_t>(init_.min_samples)) {
    if (status_.state != InitState::kFailed) {
      status_.message = "collecting IMU samples for initialisation (" + fmt(span) + " of " +
                        fmt(init_.static_duration_s) + " s)";
    }
    return false;
  }
  tryInitialize();
  return initialized();
}

void Initializer::fail(const std::string& why) {
  status_.state = InitState::kFailed;
  status_.message = why + "; retrying with the next samples";
  window_.clear();
}

void Initializer::tryInitialize() {
  const WindowStats s = windowStats(window_);
  std::string unit = imu_.accel_unit;
  double scale = (unit == "g") ? imu_.gravity_m_s2 : 1.0;
  const double norm = s.accel_mean.norm();
  const double tolerance = init_.accel_unit_tolerance;
  if (unit == "auto" && !detectAccelUnit(norm, imu_.gravity_m_s2, unit, scale, tolerance)) {
    return fail("accelerometer unit undetectable: mean norm " + fmt(norm) +
                " fits neither 1 g nor " + fmt(imu_.gravity_m_s2) + " m/s^2");
  }
  const double f_norm = norm * scale;
  if (std::abs(f_norm - imu_.gravity_m_s2) > tolerance * imu_.gravity_m_s2) {
    return fail("mean specific force " + fmt(f_norm) + " m/s^2 with imu/accel_unit=" + unit +
                " is far from gravity " + fmt(imu_.gravity_m_s2) + ": wrong unit?");
  }
  ImuNoise prior;
  prior.gyro.setConstant(imu_.gyro_noise_rad_s);
  prior.accel.setConstant(imu_.accel_noise_m_s2);
  noise_ = core::windowNoise(window_, scale, prior);
  StationarityConfig still;
  still.max_rotation_rad = init_.max_static_rotation_rad;
  still.max_velocity_m_s = init_.max_static_velocity_change_m_s;
  still.noise_sigmas = init_.static_noise_sigmas;
  const MotionCheck motion = checkMotion(window_, scale, noise_, still);
  const bool is_static = !force_moving_ && motion.still();
  if (!is_static && !init_.allow_moving_start) {
    return fail("start is not static (" + describe(motion) +
                ") and init/allow_moving_start is false");
  }
  const ImuSample& last = window_.back();
  state_ = State{};
  state_.gravity_world = Eigen::Vector3d(0.0, 0.0, -imu_.gravity_m_s2);
  Eigen::Matrix<double, kStateDim, 1> sigma;
  auto set = [&sigma](int block, double std_dev) { sigma.segment<3>(block).setConstant(std_dev); };
  const double n = static_cast<double>(window_.size());
  if (is_static) {
    const Eigen::Vector3d f_imu = s.accel_mean * scale;
    state_.R_world_imu = gravityAlignedRotation(f_imu);
    state_.bg = s.gyro_mean;
    state_.ba = biasAlongGravity(f_imu, imu_.gravity_m_s2);
    state_.acc_imu = f_imu - state_.ba;  // at rest: R acc + g = 0
    set(idx::kRot, init_.static_rotation_std_rad);
    set(idx::kVel, init_.static_velocity_std_m_s);
    set(idx::kBg, rms(noise_.gyro) / std::sqrt(n) + kGyroBiasStdFloor);
  } else {
    // Moving start: the rotation-compensated mean specific force still points roughly up.
    state_.R_world_imu = gravityAlignedRotation(meanForceInLastFrame(window_));
    state_.omega_imu = last.gyro_imu;
    state_.acc_imu = last.accel_imu * scale;
    set(idx::kRot, init_.moving_rotation_std_rad);
    set(idx::kVel, init_.moving_velocity_std_m_s);
    set(idx::kBg, init_.moving_gyro_bias_std_rad_s);
  }
  set(idx::kPos, kPositionStd);
  set(idx::kBa, init_.accel_bias_std_m_s2);
  set(idx::kGrav, is_static ? init_.static_gravity_std_m_s2 : init_.moving_gravity_std_m_s2);
  set(idx::kOmega, is_static ? kStaticOmegaStd : kMovingOmegaStd);
  set(idx::kAcc, is_static ? kStaticAccStd : kMovingAccStd);
  covariance_ = sigma.cwiseAbs2().asDiagonal();
  time_ = last.t;
  status_.state = InitState::kInitialized;
  status_.static_start = is_static;
  status_.accel_scale = scale;
  status_.accel_unit = unit;
  const char* kind = is_static ? "static" : (force_moving_ ? "moving (map-detected)" : "moving");
  status_.message = std::string(kind) + " start, accel unit " + unit + ", " + describe(motion) +
                    " over " + fmt(n) + " samples; noise per sample: gyro " +
                    fmt(rms(noise_.gyro)) + " rad/s, accel " + fmt(rms(noise_.accel)) + " m/s^2";
  window_.clear();
}

}  // namespace pointwise_lio::core
