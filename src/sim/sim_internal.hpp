// Steps of simulate(), one file each.
#pragma once

#include "pointwise_lio/sim/lidar_model.hpp"
#include "pointwise_lio/sim/scene.hpp"
#include "pointwise_lio/sim/simulator.hpp"
#include "pointwise_lio/sim/trajectory.hpp"

namespace pointwise_lio::sim::detail {

/// IMU samples (noise, bias walk, clipping, units, jitter, dropouts) and the ground truth.
void simulateImu(const SimConfig& config, const Trajectory& trajectory, Recording& out);

/// LiDAR scans: every ray cast from the LiDAR pose at its own firing time. Stored in `out`,
/// or passed to `sink` when it is set.
void simulateLidar(const SimConfig& config, const Trajectory& trajectory, const Scene& scene,
                   const LidarModel& lidar, Recording& out, const ScanSink& sink);

}  // namespace pointwise_lio::sim::detail
