// Per-scan preprocessing: drop invalid and out-of-range points, keep every n-th, apply the
// LiDAR-to-IMU time offset and thin spatially with a voxel grid that keeps, per voxel, the
// point nearest the voxel centre (so every kept point keeps its own time). Output sorted by time.
#pragma once

#include <vector>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/core/types.hpp"

namespace pointwise_lio::core {

struct PreprocessResult {
  std::vector<TimedPoint> points;  ///< kept points, time on the IMU clock, sorted by time
  std::size_t points_in = 0;
  std::size_t points_filtered = 0;  ///< invalid (NaN/Inf) or outside [min_range, max_range]
  std::size_t points_invalid = 0;   ///< the NaN/Inf part of points_filtered
  double t_first = 0.0;             ///< earliest valid point time (IMU clock)
  double t_last = 0.0;
};

/// Keeps, per voxel of edge `voxel_m`, the point nearest the voxel centre (voxel_m <= 0: all).
std::vector<TimedPoint> voxelDownsample(const std::vector<TimedPoint>& points, double voxel_m);

/// At most `max_points` (0: all) of `points`, spread evenly over their order.
std::vector<TimedPoint> evenSubset(std::vector<TimedPoint> points, std::size_t max_points);

PreprocessResult preprocessScan(const Scan& scan, const LidarConfig& config);

}  // namespace pointwise_lio::core
