// The ROS 1 odometry node: the standalone node (src/nodes/lio_node_main.cpp) and the nodelet
// (src/nodes/lio_nodelet.cpp) both construct this class from (nh, pnh).
//
// Data flow: the subscriber callbacks only push messages into a bounded queue (the oldest
// entry is dropped and counted when input outpaces processing); one worker thread converts
// them with the adapters, feeds core::Pipeline and publishes odometry, TF, path, registered
// scan and map. Services, diagnostics and the input watchdog run on the ROS callback thread.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <tf2_ros/transform_broadcaster.h>
#include <topic_tools/shape_shifter.h>

#include <Eigen/Geometry>
#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pointwise_lio/SaveMap.h"
#include "pointwise_lio/SaveTrajectory.h"
#include "pointwise_lio/backend/backend.hpp"
#include "pointwise_lio/core/pipeline.hpp"
#include "pointwise_lio/ros/file_io.hpp"
#include "pointwise_lio/ros/input_config.hpp"
#include "pointwise_lio/ros/input_monitor.hpp"
#include "pointwise_lio/ros/node_backend.hpp"
#include "pointwise_lio/ros/node_config.hpp"

namespace pointwise_lio::ros1 {

class CloudAdapter;
class ImuAdapter;
class ClockChecker;

// ---- Parts of the node, kept apart so that they can be unit-tested without a ROS master ----

struct PendingImu {
  sensor_msgs::Imu::ConstPtr msg;
  double receive_s = 0.0;  ///< ros::Time::now() at arrival (time_source: receive)
};
struct PendingCloud {
  topic_tools::ShapeShifter::ConstPtr msg;
  double receive_s = 0.0;
};
struct InputBatch {
  std::vector<PendingImu> imu;
  std::vector<PendingCloud> clouds;
  bool empty() const { return imu.empty() && clouds.empty(); }
};

/// Bounded, thread-safe queue between the subscriber callbacks and the worker. When a bound is
/// reached the oldest entry of that stream is dropped and counted.
class InputQueue {
 public:
  void setLimits(std::size_t max_imu, std::size_t max_clouds);
  void pushImu(PendingImu imu);
  void pushCloud(PendingCloud cloud);
  /// Moves everything queued into `batch`; waits up to `timeout` for data. False on timeout or
  /// after wakeUp() with nothing queued.
  bool take(InputBatch& batch, std::chrono::milliseconds timeout);
  void wakeUp();
  std::size_t droppedImu() const;
  std::size_t droppedClouds() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<PendingImu> imu_;
  std::deque<PendingCloud> clouds_;
  std::size_t max_imu_ = 4000;
  std::size_t max_clouds_ = 4;
  std::size_t dropped_imu_ = 0;
  std::size_t dropped_clouds_ = 0;
  bool wake_ = false;
};

/// Counters and last values for diagnostics, written by the worker and the callbacks.
struct NodeStatsSnapshot {
  std::size_t imu_received = 0;
  std::size_t clouds_received = 0;
  std::size_t imu_refused = 0;     ///< adapter refused (NaN, ...)
  std::size_t clouds_refused = 0;  ///< adapter refused (wrong type, missing x/y/z, ...)
  std::size_t scans_processed = 0;
  std::size_t saturated_gyro_channels = 0;
  std::size_t saturated_accel_channels = 0;
  std::size_t last_points_used = 0;
  std::size_t last_points_fused = 0;
  std::size_t map_size = 0;
  double last_cpu_ms = 0.0;
  double max_cpu_ms = 0.0;
  double sum_cpu_ms = 0.0;
  double last_imu_wall_s = -1.0;    ///< steady seconds since node start; < 0: never
  double last_cloud_wall_s = -1.0;
  bool initialized = false;
  bool init_failed = false;
  std::string init_message = "waiting for IMU data";
  core::ImuNoise imu_noise;          ///< per-sample noise the filter uses (learned or configured)
  std::string clock_message;       ///< clock mismatch diagnosis, "" when none
  std::string last_cloud_error;
  std::string cloud_decision;
  core::InputCounters pipeline;
  InputMonitorCounters monitor;      ///< timing and frame faults (input_monitor.hpp)
  std::size_t resets = 0;            ///< automatic resets (clock jump, IMU gap, non-finite state)
  std::string last_reset_reason;
  std::size_t odometry_non_finite = 0;  ///< estimates not published: NaN / Inf
  core::HealthReport health;            ///< the pipeline's divergence / time-anomaly report
};

class NodeStats {
 public:
  template <class F>
  void update(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    f(stats_);
  }
  NodeStatsSnapshot get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
  }

 private:
  mutable std::mutex mutex_;
  NodeStatsSnapshot stats_;
};

/// nav_msgs/Path bounded in length, a pose added once the base moved min_spacing_m.
class PathBuilder {
 public:
  void configure(const std::string& frame, std::size_t max_poses, double min_spacing_m);
  /// True when the pose was appended.
  bool add(const geometry_msgs::PoseStamped& pose);
  void clear();
  const nav_msgs::Path& path() const { return path_; }

 private:
  nav_msgs::Path path_;
  std::size_t max_poses_ = 20000;
  double min_spacing_m_ = 0.05;
};

struct SaveResult {
  bool success = false;
  std::string message;
  std::string path;
};

/// T_odom_base = T_world_imu * T_imu_base (the odom frame is the estimator's world frame).
Eigen::Isometry3d poseOdomBase(const core::Odometry& odometry, const Eigen::Isometry3d& T_base_imu);
/// Odometry of the base frame in the odom frame; twist in the base frame (nav_msgs convention);
/// covariances reordered to ROS's [x y z rx ry rz] and moved to the base frame.
nav_msgs::Odometry toOdometryMsg(const core::Odometry& odometry,
                                 const Eigen::Isometry3d& T_base_imu, const NodeConfig& config);
geometry_msgs::TransformStamped toTransformMsg(const Eigen::Isometry3d& T_parent_child,
                                               const std::string& parent,
                                               const std::string& child, const ros::Time& stamp);
/// Unorganised x y z float32 cloud; non-finite points are left out.
sensor_msgs::PointCloud2 toCloudMsg(const std::vector<Eigen::Vector3f>& points,
                                    const std::string& frame, const ros::Time& stamp);
/// True when every published field of the estimate (pose, twist, covariances) is finite.
bool isFiniteOdometry(const core::Odometry& odometry);
/// "path" or, when empty, "<output_dir>/<default_name>"; "" when neither is set.
std::string resolveOutputPath(const std::string& path, const std::string& output_dir,
                              const std::string& default_name);

// ---- The node ----

class LioNode {
 public:
  /// Loads and validates the parameters under pnh; on an invalid value it logs ROS_FATAL naming
  /// the parameter and stays inactive (ok() == false).
  LioNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  /// Stops the worker, saves map and trajectory when node/output_dir is set, shuts down every
  /// subscriber, publisher, service and TF broadcaster.
  ~LioNode();
  LioNode(const LioNode&) = delete;
  LioNode& operator=(const LioNode&) = delete;

  bool ok() const { return ok_; }

 private:
  bool loadConfig();
  void setUpRos();
  void shutDown();
  // Input (ROS callback threads).
  void imuCallback(const sensor_msgs::Imu::ConstPtr& msg);
  void cloudCallback(const topic_tools::ShapeShifter::ConstPtr& msg);
  // Worker thread.
  void workerLoop();
  void processBatch(InputBatch& batch, bool final_flush);
  void handleOutput(const core::ProcessOutput& output, bool final_flush);
  void feedImu(const PendingImu& pending);
  void feedCloud(const PendingCloud& pending);
  /// Logs a monitor verdict and resets on InputAction::kReset; false when the input is dropped.
  bool admit(const InputVerdict& verdict);
  /// Automatic reset (worker, pipeline_mutex_ held): saves the map and trajectory so far next
  /// to node/output_dir's files when it is set, clears the estimator, logs the reason.
  /// reset_core false: the pipeline reset itself (a health event); only the node's state follows.
  void resetPipeline(const std::string& reason, bool reset_core = true);
  /// Estimator (unless reset_core is false), map, path, trajectory and the input history
  /// cleared (pipeline_mutex_ held).
  void clearState(bool reset_core = true);
  /// Logs a core health event (restore, reset, rejected scan); a core reset resets the node's
  /// state too.
  void onHealthEvent(const core::HealthEvent& event);
  void logInitStatus();
  /// Builds the pipeline once the extrinsic is known (at once, unless lidar/extrinsic_from_tf:
  /// then when TF has it). False while waiting (pipeline_mutex_ held).
  bool ensurePipeline();
  /// With lidar/extrinsic_from_tf: which static transforms the node may publish without
  /// conflicting with the tree it read, and T_base_imu_ from it when connected.
  void adoptTfTree();
  // Outputs (worker thread).
  void publishOdometry(const std::vector<core::Odometry>& odometry);
  void publishScan(const core::ScanReport& report);
  void publishMapIfDue(bool force);
  void publishStaticTransforms();
  // Services and saving (callback thread; lock pipeline_mutex_).
  bool saveMapService(SaveMap::Request& req, SaveMap::Response& res);
  bool saveTrajectoryService(SaveTrajectory::Request& req, SaveTrajectory::Response& res);
  bool resetService(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  /// The local map (odom frame), or with the back-end the corrected global map (map frame);
  /// wait_for_backend: after the back-end processed everything (shutdown).
  SaveResult saveMap(const std::string& requested_path, bool wait_for_backend = false);
  SaveResult saveTrajectory(const std::string& requested_path);
  void saveOnShutdown();
  /// A new spool in node/output_dir, else in $TMPDIR or /tmp.
  std::shared_ptr<TrajectorySpool> newTrajectorySpool() const;
  // Monitoring (callback thread).
  void watchdog(const ros::SteadyTimerEvent& event);
  void subscribeCloud();
  void warnIfSilent(const char* type_name, const std::vector<std::string>& types,
                    const std::string& topic, double silent_s);
  void diagnoseInputs(diagnostic_updater::DiagnosticStatusWrapper& status);
  void diagnoseEstimator(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  bool ok_ = false;
  core::PipelineConfig pipeline_config_;
  InputConfig input_config_;
  NodeConfig config_;
  backend::BackendConfig backend_config_;

  // Worker-owned state (pipeline shared with the services under pipeline_mutex_).
  std::mutex pipeline_mutex_;
  std::unique_ptr<core::Pipeline> pipeline_;  ///< null until the extrinsic is known
  Eigen::Isometry3d T_base_imu_ = Eigen::Isometry3d::Identity();  ///< node/base_imu_* or TF
  bool publish_base_imu_tf_ = true;   ///< static base_frame -> imu_frame
  bool publish_imu_lidar_tf_ = true;  ///< static imu_frame -> lidar_frame (not when read from TF)
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;  ///< lidar/extrinsic_from_tf only
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<CloudAdapter> cloud_adapter_;
  std::unique_ptr<ImuAdapter> imu_adapter_;
  std::unique_ptr<ClockChecker> clock_checker_;
  std::unique_ptr<InputMonitor> monitor_;
  /// backend/enable: keyframes, loops, pose graph, GPS; null when off (thread-safe).
  std::unique_ptr<NodeBackend> backend_;
  std::string pending_reset_;  ///< reason of a reset requested while publishing
  int last_init_state_ = -1;  ///< core::InitState last logged
  double last_odometry_published_t_ = -1.0;
  std::chrono::steady_clock::time_point last_map_publish_{};

  InputQueue queue_;
  std::thread worker_;
  std::atomic<bool> stop_{false};
  NodeStats stats_;  ///< thread-safe counters for diagnostics
  /// Published estimates for save_trajectory, spooled to an anonymous file (pipeline_mutex_;
  /// constant memory). A reset replaces it; a save in progress keeps the old one alive.
  std::shared_ptr<TrajectorySpool> trajectory_;
  PathBuilder path_;                        ///< (pipeline_mutex_)
  bool saved_on_shutdown_ = false;
  std::chrono::steady_clock::time_point start_time_ = std::chrono::steady_clock::now();

  // Monitoring state (callback thread).
  std::map<std::string, double> last_silence_warning_s_;
  /// Set while the LiDAR topic delivers a wrong message type: roscpp binds a ShapeShifter
  /// subscription to the first publisher's type, so the watchdog subscribes again (every
  /// kResubscribePeriodS) until a supported message arrives, letting the right publisher connect.
  std::atomic<bool> cloud_type_wrong_{false};
  double last_resubscribe_s_ = 0.0;
  std::size_t diag_prev_imu_ = 0;
  std::size_t diag_prev_clouds_ = 0;
  double diag_prev_wall_s_ = 0.0;
  double last_diagnostics_s_ = 0.0;

  ros::Subscriber imu_sub_;
  ros::Subscriber cloud_sub_;
  ros::Publisher odometry_pub_;
  ros::Publisher path_pub_;
  ros::Publisher scan_pub_;
  ros::Publisher map_pub_;
  ros::ServiceServer save_map_srv_;
  ros::ServiceServer save_trajectory_srv_;
  ros::ServiceServer reset_srv_;
  ros::SteadyTimer watchdog_timer_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_tf_broadcaster_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
};

}  // namespace pointwise_lio::ros1
