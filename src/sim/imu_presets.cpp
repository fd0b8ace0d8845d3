// IMU presets per platform, IMU mounts, and the per-sample std a model should give.
// Per-sample std at 200 Hz (white noise + vibration, rms over the axes), at rest / moving, as
// measured on each preset's own trajectory (docs/SIMULATOR.md has 100 and 400 Hz too):
//   quiet             gyro 0.0020 / 0.0020 rad/s   accel 0.020 / 0.020 m/s^2 (the old simulator)
//   handheld          0.0063 / 0.016             0.058 / 0.20   consumer MEMS, tremor, steps
//   vehicle           0.0085 / 0.025             0.125 / 0.49   engine idle, engine + road
//   drone             0.050 / 0.060              0.70 / 0.81    rotors (hovering at rest)
//   legged            0.018 / 0.040              0.18 / 0.40    damped IMU on a legged robot
//   legged_vibrating  0.069 / 0.095              0.70 / 0.95    the standing Spot
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pointwise_lio/sim/sensor_errors.hpp"

namespace pointwise_lio::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// White noise given as the per-sample std at 200 Hz.
void whiteAt200Hz(ImuErrorModel& m, double gyro_std, double accel_std) {
  m.gyro_noise_density = gyro_std / std::sqrt(200.0);
  m.accel_noise_density = accel_std / std::sqrt(200.0);
}

void vibration(ImuErrorModel& m, const char* kind, double gyro_standing, double accel_standing,
               double gyro_moving, double accel_moving, double reference_speed) {
  m.vibration = {kind, gyro_standing, accel_standing, gyro_moving, accel_moving,
                 reference_speed};
}

/// Bias, drift and calibration errors of a MEMS IMU (consumer to industrial grade).
void mems(ImuErrorModel& m, double walk_scale, double initial_scale, double drift_scale) {
  m.gyro_bias_walk = 1e-5 * walk_scale;
  m.accel_bias_walk = 1e-4 * walk_scale;
  m.gyro_bias_initial = 0.003 * initial_scale;
  m.accel_bias_initial = 0.03 * initial_scale;
  m.gyro_bias_drift = 0.001 * drift_scale;
  m.accel_bias_drift = 0.01 * drift_scale;
  m.bias_drift_time_s = 40.0;
  m.gyro_scale_error = m.accel_scale_error = 0.003;
  m.gyro_misalignment_deg = m.accel_misalignment_deg = 0.1;
}

double total(double white_std, double vibration_rms) {
  return std::sqrt(white_std * white_std + vibration_rms * vibration_rms);
}

}  // namespace

std::vector<std::string> vibrationKinds() {
  return {"none", "handheld", "legged", "rotor", "engine"};
}

std::vector<std::string> imuPresetNames() {
  return {"quiet", "handheld", "vehicle", "drone", "legged", "legged_vibrating"};
}

ImuErrorModel imuPreset(const std::string& name) {
  ImuErrorModel m;  // the defaults are the quiet IMU
  if (name == "quiet") return m;
  if (name == "handheld") {
    whiteAt200Hz(m, 0.005, 0.05);
    mems(m, 4.0, 1.7, 2.0);
    vibration(m, "handheld", 0.004, 0.03, 0.015, 0.2, 1.3);
  } else if (name == "vehicle") {
    whiteAt200Hz(m, 0.003, 0.03);
    mems(m, 2.0, 1.0, 1.0);
    vibration(m, "engine", 0.008, 0.12, 0.025, 0.5, 5.0);
  } else if (name == "drone") {
    whiteAt200Hz(m, 0.004, 0.04);
    mems(m, 4.0, 1.7, 2.0);
    vibration(m, "rotor", 0.05, 0.7, 0.06, 0.8, 5.0);
  } else if (name == "legged") {
    whiteAt200Hz(m, 0.01, 0.1);
    mems(m, 2.0, 1.0, 1.5);
    vibration(m, "legged", 0.015, 0.15, 0.04, 0.4, 1.0);
  } else if (name == "legged_vibrating") {
    whiteAt200Hz(m, 0.035, 0.35);
    mems(m, 3.0, 1.3, 2.0);
    vibration(m, "legged", 0.06, 0.6, 0.09, 0.9, 1.0);
  } else {
    throw std::invalid_argument("imu_preset: unknown name '" + name +
                                "' (auto, quiet, handheld, vehicle, drone, legged, "
                                "legged_vibrating)");
  }
  return m;
}

std::string defaultImuPreset(const std::string& trajectory) {
  if (trajectory == "legged") return "legged_vibrating";
  if (trajectory == "drone") return "drone";
  if (trajectory == "long_loop" || trajectory == "long_open") return "vehicle";
  return "handheld";  // handheld, aggressive, loop
}

double expectedGyroStd(const ImuErrorModel& m, double rate_hz, bool moving) {
  const VibrationModel& v = m.vibration;
  return total(m.gyro_noise_density * std::sqrt(rate_hz),
               moving ? v.gyro_moving_rms : v.gyro_standing_rms);
}

double expectedAccelStd(const ImuErrorModel& m, double rate_hz, bool moving) {
  const VibrationModel& v = m.vibration;
  return total(m.accel_noise_density * std::sqrt(rate_hz),
               moving ? v.accel_moving_rms : v.accel_standing_rms);
}

std::vector<std::string> imuMountNames() {
  return {"none", "upside_down", "upside_down_yaw90", "upside_down_yaw180", "upside_down_yaw270",
          "yaw90", "yaw180", "yaw270"};
}

Eigen::Vector3d imuMountRpyDeg(const std::string& mount) {
  // Named mounts: roll 180 deg turns the IMU upside down; yaw turns it about the body's z.
  const std::pair<const char*, Eigen::Vector3d> named[] = {
      {"none", {0, 0, 0}},           {"upside_down", {180, 0, 0}},
      {"upside_down_yaw90", {180, 0, 90}}, {"upside_down_yaw180", {180, 0, 180}},
      {"upside_down_yaw270", {180, 0, 270}}, {"yaw90", {0, 0, 90}},
      {"yaw180", {0, 0, 180}},       {"yaw270", {0, 0, 270}}};
  for (const auto& [name, rpy] : named) {
    if (mount == name) return rpy;
  }
  std::stringstream ss(mount);
  std::string item;
  Eigen::Vector3d rpy;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (n >= 3 || item.empty() || *end != '\0' || !std::isfinite(v)) n = 4;
    if (n >= 3) break;
    rpy[n++] = v;
  }
  if (n != 3) {
    throw std::invalid_argument("imu_mount: expected a name (none, upside_down, "
                                "upside_down_yaw90, ...) or roll,pitch,yaw in deg (got '" +
                                mount + "')");
  }
  return rpy;
}

Eigen::Matrix3d rotationFromRpyDeg(const Eigen::Vector3d& rpy_deg) {
  return (Eigen::AngleAxisd(rpy_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

LidarErrorModel LidarErrorModel::ideal() {
  LidarErrorModel m;
  m.beam_elevation_error_deg = m.beam_azimuth_error_deg = 0.0;
  m.range_scale_error = m.range_offset_m = 0.0;
  m.near_clutter_probability = m.far_outlier_probability = 0.0;
  m.vegetation_scatter_m = 0.0;
  m.movers = false;
  return m;
}

}  // namespace pointwise_lio::sim
