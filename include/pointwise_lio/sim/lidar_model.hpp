// LiDAR models: the firing pattern (unit ray directions in the LiDAR frame with their time
// within the scan) and what the real driver publishes (topics, frames, message layout).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace pointwise_lio::sim {

struct LidarRay {
  Eigen::Vector3d direction_lidar = Eigen::Vector3d::UnitX();  ///< unit
  double time_in_scan_s = 0.0;  ///< s after the scan start, in [0, scan period)
  std::uint16_t ring = 0;       ///< beam / line index
  std::uint32_t column = 0;     ///< firing (column) index within the scan
};

/// The driver conventions of a model, used by the bag writer and meta.yaml.
struct LidarSpec {
  std::string name;
  std::string family;       ///< ouster | velodyne | livox | hesai
  int rings = 0;            ///< beams (Livox: lines)
  int columns = 0;          ///< firings per scan (organised clouds: width)
  bool organized = false;   ///< ouster_ros publishes height = rings, width = columns
  bool repetitive = true;   ///< false: Livox non-repetitive patterns
  double scan_period_s = 0.1;
  double min_range_m = 0.5;
  double max_range_m = 120.0;
  std::string lidar_topic, imu_topic, lidar_frame, imu_frame;
  /// Default T_imu_lidar (see docs/SIMULATOR.md for where each comes from).
  Eigen::Vector3d p_imu_lidar = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_imu_lidar = Eigen::Matrix3d::Identity();
};

class LidarModel {
 public:
  /// ouster_os1_64 | ouster_os1_128 | velodyne_vlp16 | livox_avia | livox_mid360 | hesai_xt32.
  /// columns: Ouster 512 | 1024 | 2048 (0 = the model's default). Throws std::invalid_argument.
  LidarModel(const std::string& name, int columns = 0);

  const LidarSpec& spec() const { return spec_; }
  /// The rays of scan `index` (index 0 starts the recording), ordered by time.
  void scanRays(std::int64_t index, std::vector<LidarRay>& rays) const;

 private:
  void livoxRays(std::int64_t index, std::vector<LidarRay>& rays) const;
  LidarSpec spec_;
  std::vector<LidarRay> fixed_pattern_;  ///< repetitive models: the same rays every scan
  int points_per_scan_ = 0;              ///< non-repetitive models
};

std::vector<std::string> lidarNames();

}  // namespace pointwise_lio::sim
