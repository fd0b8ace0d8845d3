// Steps of simulate(), one file each.
#pragma once

#include "pointwise_lio/sim/lidar_model.hpp"
#include "pointwise_lio/sim/scene.hpp"
#include "pointwise_lio/sim/simulator.hpp"
#include "pointwise_lio/sim/trajectory.hpp"

#include <functional>
#include <limits>
#include <memory>

#include "pointwise_lio/sim/random.hpp"

namespace pointwise_lio::sim::detail {

/// The large sparse "park" loop (scene_park.cpp).
Scene makePark();

/// The ground truth and the IMU samples one at a time, in time order: noise, bias walk,
/// clipping, units, jitter and dropouts, with the same draws whether stored or streamed.
class ImuGenerator {
 public:
  ImuGenerator(const SimConfig& config, const Trajectory& trajectory);
  const Eigen::Vector3d& gyroBiasInitial() const { return gyro_bias_initial_; }
  const Eigen::Vector3d& accelBiasInitial() const { return accel_bias_initial_; }
  std::int64_t count() const { return count_; }
  /// Trajectory time (s from the start) of the next pose; +inf after the last.
  double nextTime() const {
    return k_ < count_ ? k_ * dt_ : std::numeric_limits<double>::infinity();
  }
  /// The next pose and its sample; false after the last. `kept` false: the sample dropped out.
  bool next(GroundTruthPose& truth, core::ImuSample& sample, bool& kept);

 private:
  const SimConfig& config_;
  const Trajectory& trajectory_;
  Random rng_;
  double dt_;
  std::int64_t count_;
  std::int64_t k_ = 0;
  Eigen::Vector3d gyro_bias_initial_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_initial_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_gyro_ = Eigen::Vector3d::Zero(), b_accel_ = Eigen::Vector3d::Zero();
  double last_stamp_ = -1e300;
};

/// GPS fixes one at a time, in time order (none unless config.gps.enable); outages skipped.
class GpsGenerator {
 public:
  GpsGenerator(const SimConfig& config, const Trajectory& trajectory);
  ~GpsGenerator();
  /// Absolute time (IMU clock) of the next epoch; +inf after the last.
  double nextTime() const {
    return k_ < count_ ? config_.start_time_s + k_ * dt_
                       : std::numeric_limits<double>::infinity();
  }
  /// The next epoch's fix; false after the last. `kept` false: inside an outage (no fix).
  bool next(GpsSample& fix, bool& kept);

 private:
  struct Geodetic;
  bool inOutage(double t);
  const SimConfig& config_;
  const Trajectory& trajectory_;
  Random rng_;
  double dt_;
  std::int64_t count_;
  std::int64_t k_ = 0;
  double random_outage_end_ = -1.0;
  std::unique_ptr<Geodetic> geodetic_;
};

/// All GPS fixes into `out` (config.gps.enable).
void simulateGps(const SimConfig& config, const Trajectory& trajectory, Recording& out);

/// All IMU samples and the ground truth into `out`.
void simulateImu(const SimConfig& config, const Trajectory& trajectory, Recording& out);

/// Called before each scan is handed on, with its sweep end in trajectory time.
using BeforeScan = std::function<void(double sweep_end_s)>;

/// LiDAR scans: every ray cast from the LiDAR pose at its own firing time. Stored in `out`,
/// or passed to `sink` when it is set (after `before_scan`, when set).
void simulateLidar(const SimConfig& config, const Trajectory& trajectory, const Scene& scene,
                   const LidarModel& lidar, Recording& out, const ScanSink& sink,
                   const BeforeScan& before_scan = BeforeScan());

}  // namespace pointwise_lio::sim::detail
