// InputConfig validation, the IMU range presets and the combined loader.
#include "pointwise_lio/ros/input_config.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "pointwise_lio/core/param_check.hpp"
#include "pointwise_lio/ros/params.hpp"

namespace pointwise_lio::ros1 {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kStandardGravity = 9.80665;  // m/s^2 per g, as datasheets use it

using core::requireParam;

bool oneOf(const std::string& value, std::initializer_list<const char*> allowed) {
  return std::any_of(allowed.begin(), allowed.end(),
                     [&](const char* option) { return value == option; });
}

}  // namespace

void CloudInputConfig::validate() const {
  requireParam(!time_field.empty(), "cloud/time_field", "\"\"", "auto, none or a field name");
  requireParam(oneOf(time_unit, {"auto", "s", "ms", "us", "ns"}), "cloud/time_unit", time_unit,
               "one of: auto, s, ms, us, ns");
  requireParam(oneOf(time_reference, {"auto", "relative", "absolute"}), "cloud/time_reference",
               time_reference, "one of: auto, relative, absolute");
  requireParam(std::isfinite(scan_period_s) && scan_period_s > 0.0 && scan_period_s <= 2.0,
               "cloud/scan_period", scan_period_s, "a value in (0, 2] s");
  requireParam(oneOf(lidar_kind, {"auto", "spinning", "solid_state"}), "cloud/lidar_kind",
               lidar_kind, "one of: auto, spinning, solid_state");
  requireParam(body_box.empty() || body_box.size() == 6, "cloud/body_box", body_box.size(),
               "[] (off) or 6 values [min_x, min_y, min_z, max_x, max_y, max_z]");
  if (body_box.size() == 6) {
    for (int i = 0; i < 3; ++i) {
      requireParam(std::isfinite(body_box[i]) && std::isfinite(body_box[i + 3]) &&
                       body_box[i] < body_box[i + 3],
                   "cloud/body_box", body_box[i], "finite values with min < max on every axis");
    }
  }
  requireParam(oneOf(stamp, {"start", "end"}), "cloud/stamp", stamp, "start or end");
}

void ImuInputConfig::validate() const {
  requireParam(preset == "none" || findImuPreset(preset) != nullptr, "imu_input/preset", preset,
               "one of: none, vn100, 3dm_gx5, bmi088, ouster");
  requireParam(R_imu_msg.size() == 9, "imu_input/R_imu_msg", R_imu_msg.size(),
               "9 values (row-major 3x3 rotation matrix)");
  const Eigen::Matrix3d R =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R_imu_msg.data());
  const double error = (R * R.transpose() - Eigen::Matrix3d::Identity()).norm();
  requireParam(R.allFinite() && error < 1e-3 && R.determinant() > 0.0, "imu_input/R_imu_msg", error,
               "a proper rotation matrix (R R^T = I within 1e-3, det = +1)");
}

void InputConfig::validate() const {
  requireParam(!imu_topic.empty(), "imu_topic", "\"\"", "a topic name");
  requireParam(!lidar_topic.empty(), "lidar_topic", "\"\"", "a topic name");
  requireParam(oneOf(time_source, {"header", "receive"}), "time_source", time_source,
               "header or receive");
  requireParam(std::isfinite(clock_mismatch_s) && clock_mismatch_s > 0.0, "clock_mismatch_s",
               clock_mismatch_s, "a finite value > 0 s");
  cloud.validate();
  imu_input.validate();
}

const std::vector<ImuPreset>& imuPresets() {
  // Per-axis full scale as the datasheets state it; docs/PARAMETERS.md gives the sources.
  static const std::vector<ImuPreset> presets = {
      {"vn100", 2000.0 * kDegToRad, 16.0 * kStandardGravity,
       "VectorNav VN-100: gyro +-2000 deg/s, accel +-16 g (datasheet)"},
      {"3dm_gx5", 300.0 * kDegToRad, 8.0 * kStandardGravity,
       "MicroStrain 3DM-GX5 standard range: gyro +-300 deg/s, accel +-8 g (datasheet)"},
      {"bmi088", 2000.0 * kDegToRad, 24.0 * kStandardGravity,
       "Bosch BMI088 (Livox Avia/Horizon/HAP) largest ranges: gyro +-2000 deg/s, accel +-24 g; "
       "the range Livox firmware configures is not documented"},
      {"ouster", 250.0 * kDegToRad, 2.0 * kStandardGravity,
       "Ouster built-in ICM-20948 default: gyro +-250 deg/s, accel +-2 g (not verified against "
       "Ouster documentation; check your firmware's IMU range)"},
  };
  return presets;
}

const ImuPreset* findImuPreset(const std::string& name) {
  for (const auto& preset : imuPresets()) {
    if (preset.name == name) return &preset;
  }
  return nullptr;
}

namespace {

// lidar/extrinsic_quaternion_xyzw or lidar/extrinsic_rpy -> lidar/extrinsic_rotation.
void applyExtrinsicRotation(ParamTree& tree, core::LidarConfig& lidar) {
  ExtrinsicRotationInput alt;
  loadParams(tree, alt, "lidar/");
  const int given =
      tree.has("lidar/extrinsic_rotation") + !alt.quaternion_xyzw.empty() + !alt.rpy.empty();
  requireParam(given <= 1, "lidar/extrinsic_rotation", given,
               "only one of extrinsic_rotation, extrinsic_quaternion_xyzw, extrinsic_rpy");
  Eigen::Matrix3d R;
  if (!alt.quaternion_xyzw.empty()) {
    const auto& q = alt.quaternion_xyzw;
    requireParam(q.size() == 4, "lidar/extrinsic_quaternion_xyzw", q.size(),
                 "4 values [x, y, z, w]");
    const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    requireParam(std::isfinite(quat.norm()) && quat.norm() > 0.5 && quat.norm() < 1.5,
                 "lidar/extrinsic_quaternion_xyzw", quat.norm(), "a unit quaternion (norm near 1)");
    R = quat.normalized().toRotationMatrix();
  } else if (!alt.rpy.empty()) {
    const auto& a = alt.rpy;
    requireParam(a.size() == 3, "lidar/extrinsic_rpy", a.size(),
                 "3 values [roll, pitch, yaw] in rad");
    R = (Eigen::AngleAxisd(a[2], Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(a[1], Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(a[0], Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  } else {
    return;
  }
  lidar.extrinsic_rotation.assign(9, 0.0);
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(lidar.extrinsic_rotation.data()) = R;
}

}  // namespace

void loadConfigs(ParamTree& tree, core::PipelineConfig& pipeline, InputConfig& input) {
  loadParams(tree, pipeline);
  loadParams(tree, input);
  applyExtrinsicRotation(tree, pipeline.lidar);
  loadParams(tree, input.extrinsic, "lidar/");
  input.validate();
  // The preset fills the ranges not given explicitly; it is recorded in the tree as their
  // origin, so the start-up listing says where the values came from.
  if (const ImuPreset* preset = findImuPreset(input.imu_input.preset)) {
    const std::string origin = "imu_input/preset " + preset->name;
    if (!tree.has("imu/gyro_range")) {
      tree.setValue("imu/gyro_range", formatValue(preset->gyro_range_rad_s), origin);
      tree.read("imu/gyro_range", pipeline.imu.gyro_range_rad_s);
    }
    if (!tree.has("imu/accel_range")) {
      tree.setValue("imu/accel_range", formatValue(preset->accel_range_m_s2), origin);
      tree.read("imu/accel_range", pipeline.imu.accel_range_m_s2);
    }
  }
  pipeline.validate();
}

}  // namespace pointwise_lio::ros1
