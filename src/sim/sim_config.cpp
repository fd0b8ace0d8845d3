// SimConfig: validation (errors name the option), the ideal configuration and the IMU model a
// configuration resolves to.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pointwise_lio/sim/simulator.hpp"
#include "pointwise_lio/sim/trajectory.hpp"

namespace pointwise_lio::sim {
namespace {

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok) {
    throw std::invalid_argument(field + ": " + rule + " (got " + std::to_string(value) + ")");
  }
}

void requireNonNegative(std::initializer_list<std::pair<const char*, double>> fields) {
  for (auto [name, v] : fields) require(std::isfinite(v) && v >= 0.0, name, "must be >= 0", v);
}

void requireProbability(const char* name, double p) {
  require(p >= 0.0 && p < 1.0, name, "must be in [0, 1)", p);
}

void validateGps(const GpsSimConfig& g) {
  require(g.rate_hz >= 0.1 && g.rate_hz <= 50.0, "gps_rate", "must be in [0.1, 50] Hz", g.rate_hz);
  require(std::isfinite(g.horizontal_noise_m) && g.horizontal_noise_m >= 0.0, "gps_noise",
          "horizontal std must be >= 0 m", g.horizontal_noise_m);
  require(std::isfinite(g.vertical_noise_m) && g.vertical_noise_m >= 0.0, "gps_noise",
          "vertical std must be >= 0 m", g.vertical_noise_m);
  for (const auto& [start, end] : g.outages) {
    require(std::isfinite(start) && std::isfinite(end) && end >= start, "gps_outage",
            "each outage needs start <= end (s)", end - start);
  }
  require(g.outage_rate_per_s >= 0.0 && g.outage_rate_per_s <= 1.0, "gps_outage_rate",
          "must be in [0, 1] per s", g.outage_rate_per_s);
  require(g.outage_duration_s > 0.0, "gps_outage_duration", "must be > 0 s",
          g.outage_duration_s);
  require(std::abs(g.origin_latitude_deg) <= 89.0, "gps_origin", "latitude must be in [-89, 89]",
          g.origin_latitude_deg);
  require(std::abs(g.origin_longitude_deg) <= 180.0, "gps_origin",
          "longitude must be in [-180, 180]", g.origin_longitude_deg);
  require(std::isfinite(g.yaw_enu_world_rad), "gps_yaw", "must be finite", g.yaw_enu_world_rad);
  require(g.lever_arm_imu.allFinite(), "gps_lever_arm", "must be finite", 0.0);
}

void validateImuModel(const ImuErrorModel& m) {
  requireNonNegative({{"gyro_noise_density", m.gyro_noise_density},
                      {"accel_noise_density", m.accel_noise_density},
                      {"gyro_bias_walk", m.gyro_bias_walk},
                      {"accel_bias_walk", m.accel_bias_walk},
                      {"gyro_bias_initial", m.gyro_bias_initial},
                      {"accel_bias_initial", m.accel_bias_initial},
                      {"gyro_bias_drift", m.gyro_bias_drift},
                      {"accel_bias_drift", m.accel_bias_drift},
                      {"gyro_scale_error", m.gyro_scale_error},
                      {"accel_scale_error", m.accel_scale_error},
                      {"gyro_misalignment", m.gyro_misalignment_deg},
                      {"accel_misalignment", m.accel_misalignment_deg}});
  require(m.bias_drift_time_s > 0.0, "bias_drift_time", "must be > 0 s", m.bias_drift_time_s);
  require(m.gyro_scale_error < 0.1, "gyro_scale_error", "must be < 0.1 (10 %)",
          m.gyro_scale_error);
  require(m.accel_scale_error < 0.1, "accel_scale_error", "must be < 0.1 (10 %)",
          m.accel_scale_error);
  const VibrationModel& v = m.vibration;
  const std::vector<std::string> kinds = vibrationKinds();
  if (std::find(kinds.begin(), kinds.end(), v.kind) == kinds.end()) {
    throw std::invalid_argument("vibration: unknown kind '" + v.kind +
                                "' (none, handheld, legged, rotor, engine)");
  }
  const double rms_sum = v.gyro_standing_rms + v.gyro_moving_rms + v.accel_standing_rms +
                        v.accel_moving_rms;
  if (v.kind == "none" && rms_sum > 0.0) {
    throw std::invalid_argument("vibration: kind none with a nonzero rms; give a kind "
                                "(handheld, legged, rotor, engine)");
  }
  requireNonNegative({{"vibration_gyro", v.gyro_standing_rms},
                      {"vibration_accel", v.accel_standing_rms}});
  require(v.gyro_moving_rms >= v.gyro_standing_rms, "vibration_gyro",
          "moving rms must be >= standing rms (rad/s)", v.gyro_moving_rms);
  require(v.accel_moving_rms >= v.accel_standing_rms, "vibration_accel",
          "moving rms must be >= standing rms (m/s^2)", v.accel_moving_rms);
  require(v.reference_speed_m_s > 0.0, "vibration_speed", "must be > 0 m/s",
          v.reference_speed_m_s);
}

void validateLidarErrors(const LidarErrorModel& l) {
  requireNonNegative({{"range_noise", l.range_noise_m},
                      {"beam_error", l.beam_elevation_error_deg},
                      {"beam_error", l.beam_azimuth_error_deg},
                      {"range_offset", l.range_offset_m},
                      {"vegetation_scatter", l.vegetation_scatter_m}});
  require(std::abs(l.range_scale_error) < 0.05, "range_scale_error", "must be within +-0.05",
          l.range_scale_error);
  requireProbability("dropout", l.dropout_probability);
  requireProbability("clutter", l.near_clutter_probability);
  requireProbability("outliers", l.far_outlier_probability);
}

/// A name out of `names`, else an error naming the field and listing them.
void requireName(const char* field, const std::string& name,
                 const std::vector<std::string>& names) {
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument(std::string(field) + ": unknown name '" + name + "' (" + list + ")");
}

}  // namespace

void validate(const SimConfig& c) {
  requireName("scene", c.scene, sceneNames());
  requireName("trajectory", c.trajectory, trajectoryNames());
  requireName("lidar", c.lidar, lidarNames());
  require(std::isfinite(c.duration_s) && c.duration_s > 0.0 && c.duration_s <= 3600.0,
          "duration", "must be in (0, 3600] s", c.duration_s);
  require(c.moving_start || c.duration_s >= c.static_start_s + 0.5, "duration",
          "must exceed the static start by at least 0.5 s", c.duration_s);
  require(c.static_start_s >= 0.0, "static_start", "must be >= 0 s", c.static_start_s);
  require(c.imu_rate_hz >= 100.0 && c.imu_rate_hz <= 400.0, "imu_rate", "must be in [100, 400] Hz",
          c.imu_rate_hz);
  require(c.gyro_range_rad_s > 0.0, "gyro_range", "must be > 0 rad/s", c.gyro_range_rad_s);
  require(c.accel_range_m_s2 > 0.0, "accel_range", "must be > 0 m/s^2", c.accel_range_m_s2);
  validateImuModel(resolveImuModel(c));
  imuMountRpyDeg(c.imu_mount);  // throws naming imu_mount
  requireNonNegative({{"imu_jitter", c.imu_time_jitter_s}});
  requireProbability("imu_dropout", c.imu_dropout_probability);
  validateLidarErrors(c.lidar_errors);
  require(std::isfinite(c.extrinsic_rotation_error_deg) && c.extrinsic_rotation_error_deg >= 0.0 &&
              c.extrinsic_rotation_error_deg <= 30.0,
          "extrinsic_error", "rotation must be in [0, 30] deg", c.extrinsic_rotation_error_deg);
  require(std::isfinite(c.extrinsic_translation_error_m) &&
              c.extrinsic_translation_error_m >= 0.0 && c.extrinsic_translation_error_m <= 1.0,
          "extrinsic_error", "translation must be in [0, 1] m", c.extrinsic_translation_error_m);
  require(std::abs(c.lidar_time_offset_s) < 1.0, "time_offset", "must be within +-1 s",
          c.lidar_time_offset_s);
  require(std::abs(c.q_imu_lidar.norm() - 1.0) < 1e-6, "extrinsic",
          "the quaternion must have unit norm",
          c.q_imu_lidar.norm());
  require(c.start_time_s >= 1.0, "start_time", "must be >= 1 s (ROS time 0 means unset)",
          c.start_time_s);
  if (c.gps.enable) validateGps(c.gps);
}

void setIdeal(SimConfig& c) {
  c.imu_preset = "quiet";
  c.imu_model.reset();
  c.lidar_errors = LidarErrorModel::ideal();
  c.extrinsic_rotation_error_deg = 0.0;
  c.extrinsic_translation_error_m = 0.0;
  c.lidar_time_offset_s = 0.0;
}

ImuErrorModel resolveImuModel(const SimConfig& c, std::string* preset_name) {
  if (c.imu_model) {
    if (preset_name) *preset_name = "custom";
    return *c.imu_model;
  }
  const std::string name = c.imu_preset == "auto" ? defaultImuPreset(c.trajectory) : c.imu_preset;
  if (preset_name) *preset_name = name;
  return imuPreset(name);
}

}  // namespace pointwise_lio::sim
