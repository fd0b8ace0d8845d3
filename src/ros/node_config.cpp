#include "pointwise_lio/ros/node_config.hpp"

#include <cmath>
#include <sstream>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/core/param_check.hpp"

namespace pointwise_lio::ros1 {
namespace {

template <class T>
void require(bool ok, const char* name, const T& value, const char* expected) {
  core::requireParam(ok, std::string("node/") + name, value, expected);
}

void requireFrame(const char* name, const std::string& frame) {
  const bool ok = !frame.empty() && frame.front() != '/' && frame.find(' ') == std::string::npos;
  require(ok, name, "'" + frame + "'", "a non-empty frame id without '/' prefix or spaces");
}

Eigen::Matrix3d rowMajor(const std::vector<double>& values) {
  if (values.size() != 9) return Eigen::Matrix3d::Identity();
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(values.data());
}

}  // namespace

void NodeConfig::validate() const {
  requireFrame("map_frame", map_frame);
  requireFrame("odom_frame", odom_frame);
  requireFrame("base_frame", base_frame);
  requireFrame("imu_frame", imu_frame);
  requireFrame("lidar_frame", lidar_frame);
  require(odom_frame != map_frame && odom_frame != base_frame && base_frame != imu_frame &&
              imu_frame != lidar_frame,
          "frames", odom_frame, "distinct names for map, odom, base, imu and lidar frames");
  require(base_imu_translation.size() == 3, "base_imu_translation", base_imu_translation.size(),
          "3 values [x, y, z] in m");
  for (double value : base_imu_translation) {
    require(std::isfinite(value), "base_imu_translation", value, "finite values");
  }
  require(base_imu_rotation.size() == 9, "base_imu_rotation", base_imu_rotation.size(),
          "9 values (row-major 3x3 rotation matrix)");
  const Eigen::Matrix3d R = rowMajor(base_imu_rotation);
  const double orthogonality_error = (R * R.transpose() - Eigen::Matrix3d::Identity()).norm();
  require(R.allFinite() && orthogonality_error < 1e-3 && R.determinant() > 0.0, "base_imu_rotation",
          orthogonality_error, "a proper rotation matrix (R R^T = I within 1e-3, det = +1)");
  require(std::isfinite(odometry_max_rate_hz) && odometry_max_rate_hz >= 0.0, "odometry_max_rate",
          odometry_max_rate_hz, "a finite value >= 0 Hz (0: no cap)");
  require(path_max_poses >= 1, "path_max_poses", path_max_poses, "an integer >= 1");
  require(std::isfinite(path_min_spacing_m) && path_min_spacing_m >= 0.0, "path_min_spacing",
          path_min_spacing_m, "a finite value >= 0 m");
  require(std::isfinite(map_publish_period_s) && map_publish_period_s >= 0.0, "map_publish_period",
          map_publish_period_s, "a finite value >= 0 s (0: never)");
  require(imu_subscriber_queue >= 1, "imu_subscriber_queue", imu_subscriber_queue,
          "an integer >= 1");
  require(lidar_subscriber_queue >= 1, "lidar_subscriber_queue", lidar_subscriber_queue,
          "an integer >= 1");
  require(max_pending_imu >= 10, "max_pending_imu", max_pending_imu, "an integer >= 10");
  require(max_pending_scans >= 1, "max_pending_scans", max_pending_scans, "an integer >= 1");
  require(std::isfinite(input_timeout_s) && input_timeout_s > 0.0, "input_timeout", input_timeout_s,
          "a finite value > 0 s");
  require(std::isfinite(imu_gap_warn_s) && imu_gap_warn_s > 0.0, "imu_gap_warn", imu_gap_warn_s,
          "a finite value > 0 s");
  require(std::isfinite(imu_rate_drop) && imu_rate_drop > 0.0 && imu_rate_drop < 1.0,
          "imu_rate_drop", imu_rate_drop, "a fraction in (0, 1)");
  require(std::isfinite(corrected_path_period_s) && corrected_path_period_s > 0.0,
          "corrected_path_period", corrected_path_period_s, "a finite value > 0 s");
  require(std::isfinite(global_map_period_s) && global_map_period_s >= 0.0, "global_map_period",
          global_map_period_s, "a finite value >= 0 s (0: never)");
  require(!gps_topic.empty(), "gps_topic", "\"\"", "a topic name");
}

Eigen::Isometry3d NodeConfig::T_base_imu() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rowMajor(base_imu_rotation);
  if (base_imu_translation.size() == 3) {
    T.translation() << base_imu_translation[0], base_imu_translation[1], base_imu_translation[2];
  }
  return T;
}

}  // namespace pointwise_lio::ros1
