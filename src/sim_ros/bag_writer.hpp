// Writes a Recording as a ROS 1 bag through the rosbag C++ API: IMU and LiDAR messages in
// the real drivers' layouts, in record-time order. Deterministic: the same recording gives
// the same bytes.
#pragma once

#include <string>

#include "pointwise_lio/sim/recording_files.hpp"
#include "pointwise_lio/sim/simulator.hpp"

namespace pointwise_lio::sim {

struct BagOptions {
  bool livox_custom_msg = false;  ///< Livox: CustomMsg instead of PointCloud2
  int livox_driver = 0;           ///< CustomMsg package: 1 | 2 (0: Avia 1, Mid-360 2)
  bool time_field = true;         ///< Velodyne: false writes XYZIR without "time"
  std::string compression = "none";  ///< none | bz2 | lz4
};

/// Returns what was written (message type, layout, size, time) for meta.yaml.
BagDescription writeBag(const std::string& path, const Recording& rec, const BagOptions& options);

}  // namespace pointwise_lio::sim
