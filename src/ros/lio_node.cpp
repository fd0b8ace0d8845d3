// LioNode: parameters, set-up and tear-down, input callbacks and the worker loop.
// Publishing: lio_node_publish.cpp; services and saving: lio_node_services.cpp; diagnostics and
// the input watchdog: lio_node_monitor.cpp; master-free parts: lio_node_parts.cpp.
#include "pointwise_lio/ros/lio_node.hpp"

#include <sstream>

#include "pointwise_lio/ros/backend_bridge.hpp"
#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/imu_adapter.hpp"
#include "pointwise_lio/ros/params.hpp"

namespace pointwise_lio::ros1 {
namespace {

double steadySecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

InputMonitorConfig monitorConfig(const NodeConfig& node, const InputConfig& input,
                                 const core::HealthConfig& health) {
  InputMonitorConfig config;
  config.imu_topic = input.imu_topic;
  config.lidar_topic = input.lidar_topic;
  config.imu_frame = node.imu_frame;
  config.lidar_frame = node.lidar_frame;
  config.check_frames = node.check_frames;
  config.clock_jump_back_s = health.clock_jump_back_s;
  config.imu_gap_warn_s = node.imu_gap_warn_s;
  config.imu_gap_reset_s = std::max(health.max_imu_gap_s, node.imu_gap_warn_s);
  config.imu_rate_drop = node.imu_rate_drop;
  config.clock_mismatch_s = input.clock_mismatch_s;
  return config;
}

}  // namespace

LioNode::LioNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(std::move(nh)), pnh_(std::move(pnh)) {
  if (!loadConfig()) return;
  T_base_imu_ = config_.T_base_imu();
  try {
    backend_ = makeNodeBackend(nh_, pnh_, backend_config_, config_, input_config_);
  } catch (const std::exception& error) {
    ROS_FATAL_STREAM("pointwise_lio: cannot start the back-end: " << error.what());
    return;
  }
  if (backend_) backend_->setBaseImu(T_base_imu_);
  if (input_config_.extrinsic.from_tf) {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh_);
    publish_imu_lidar_tf_ = false;  // the tree we read has it
  } else {
    pipeline_ = std::make_unique<core::Pipeline>(pipeline_config_);
  }
  cloud_adapter_ = std::make_unique<CloudAdapter>(
      input_config_.cloud, pipeline_config_.lidar.min_range_m, pipeline_config_.lidar.max_range_m);
  imu_adapter_ = std::make_unique<ImuAdapter>(input_config_.imu_input);
  clock_checker_ = std::make_unique<ClockChecker>(
      input_config_.clock_mismatch_s, input_config_.imu_topic, input_config_.lidar_topic);
  monitor_ = std::make_unique<InputMonitor>(
      monitorConfig(config_, input_config_, pipeline_config_.health));
  queue_.setLimits(config_.max_pending_imu, config_.max_pending_scans);
  path_.configure(config_.odom_frame, config_.path_max_poses, config_.path_min_spacing_m);
  trajectory_ = newTrajectorySpool();
  setUpRos();
  worker_ = std::thread([this] { workerLoop(); });
  ok_ = true;
}

LioNode::~LioNode() { shutDown(); }

bool LioNode::loadConfig() {
  try {
    ParamTree tree = paramTreeFromNodeHandle(pnh_);
    loadConfigs(tree, pipeline_config_, input_config_);
    loadParams(tree, config_, "node/");
    config_.validate();
    loadBackendConfig(tree, backend_config_);
    tree.requireNoUnknownKeys();
    std::vector<ParamEntry> entries = listParams(input_config_);
    for (auto& entry : listParams(pipeline_config_)) entries.push_back(entry);
    for (auto& entry : listParams(config_, "node/")) entries.push_back(entry);
    for (auto& entry : listParams(input_config_.extrinsic, "lidar/")) entries.push_back(entry);
    for (auto& entry : listParams(backend_config_, "backend/")) entries.push_back(entry);
    ROS_INFO_STREAM("pointwise_lio: parameters of " << pnh_.getNamespace() << ":\n"
                                                    << formatParams(entries, &tree));
    return true;
  } catch (const std::exception& error) {
    ROS_FATAL_STREAM("pointwise_lio: invalid configuration in " << pnh_.getNamespace() << ": "
                                                                << error.what());
    return false;
  }
}

void LioNode::setUpRos() {
  odometry_pub_ = pnh_.advertise<nav_msgs::Odometry>("odometry", 100);
  if (config_.publish_path) path_pub_ = pnh_.advertise<nav_msgs::Path>("path", 1, true);
  if (config_.publish_registered_scan) {
    scan_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("registered_scan", 2);
  }
  if (config_.map_publish_period_s > 0.0) {
    map_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("map", 1, true);
  }
  save_map_srv_ = pnh_.advertiseService("save_map", &LioNode::saveMapService, this);
  save_trajectory_srv_ =
      pnh_.advertiseService("save_trajectory", &LioNode::saveTrajectoryService, this);
  reset_srv_ = pnh_.advertiseService("reset", &LioNode::resetService, this);
  if (config_.publish_tf) {
    tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
    static_tf_broadcaster_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
    if (pipeline_) publishStaticTransforms();  // else once the extrinsic is read from TF
  }
  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_);
  diagnostics_->setHardwareID("pointwise_lio");
  diagnostics_->add("inputs", this, &LioNode::diagnoseInputs);
  diagnostics_->add("estimator", this, &LioNode::diagnoseEstimator);
  if (backend_) {
    diagnostics_->add("backend", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
      backend_->diagnose(status);
    });
  }
  watchdog_timer_ = nh_.createSteadyTimer(ros::WallDuration(0.5), &LioNode::watchdog, this);

  ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  imu_sub_ = nh_.subscribe(input_config_.imu_topic, config_.imu_subscriber_queue,
                           &LioNode::imuCallback, this, hints);
  subscribeCloud();
  ROS_INFO_STREAM("pointwise_lio: listening to sensor_msgs/Imu on "
                  << imu_sub_.getTopic() << " and PointCloud2 / Livox CustomMsg on "
                  << cloud_sub_.getTopic() << "; odometry on " << odometry_pub_.getTopic());
}

void LioNode::subscribeCloud() {
  cloud_sub_.shutdown();
  cloud_sub_ = nh_.subscribe(input_config_.lidar_topic, config_.lidar_subscriber_queue,
                             &LioNode::cloudCallback, this, ros::TransportHints().tcpNoDelay());
}

void LioNode::shutDown() {
  watchdog_timer_.stop();
  imu_sub_.shutdown();
  cloud_sub_.shutdown();
  if (worker_.joinable()) {
    stop_ = true;
    queue_.wakeUp();
    worker_.join();
  }
  if (ok_) saveOnShutdown();
  if (backend_) backend_->shutdown();
  save_map_srv_.shutdown();
  save_trajectory_srv_.shutdown();
  reset_srv_.shutdown();
  odometry_pub_.shutdown();
  path_pub_.shutdown();
  scan_pub_.shutdown();
  map_pub_.shutdown();
  watchdog_timer_ = ros::SteadyTimer();
  diagnostics_.reset();
  tf_broadcaster_.reset();
  static_tf_broadcaster_.reset();
  tf_listener_.reset();
  tf_buffer_.reset();
  backend_.reset();  // joins the back-end's thread
}

// ---- Input callbacks: queue only ----

void LioNode::imuCallback(const sensor_msgs::Imu::ConstPtr& msg) {
  const double now_wall = steadySecondsSince(start_time_);
  stats_.update([&](NodeStatsSnapshot& s) {
    ++s.imu_received;
    s.last_imu_wall_s = now_wall;
  });
  queue_.pushImu({msg, ros::Time::now().toSec()});
}

void LioNode::cloudCallback(const topic_tools::ShapeShifter::ConstPtr& msg) {
  const double now_wall = steadySecondsSince(start_time_);
  stats_.update([&](NodeStatsSnapshot& s) {
    ++s.clouds_received;
    s.last_cloud_wall_s = now_wall;
  });
  if (!CloudAdapter::isSupportedDatatype(msg->getDataType())) {
    stats_.update([&](NodeStatsSnapshot& s) {
      ++s.clouds_refused;
      s.last_cloud_error = "message type " + msg->getDataType() + " on the LiDAR topic";
    });
    ROS_ERROR_STREAM_THROTTLE(5.0, "pointwise_lio: " << cloud_sub_.getTopic() << " carries "
                                   << msg->getDataType()
                                   << ", not sensor_msgs/PointCloud2 or a Livox CustomMsg: "
                                      "set lidar_topic to the LiDAR's topic");
    cloud_type_wrong_ = true;
    return;
  }
  cloud_type_wrong_ = false;
  queue_.pushCloud({msg, ros::Time::now().toSec()});
}

// ---- Worker ----

void LioNode::workerLoop() {
  InputBatch batch;
  while (!stop_) {
    if (queue_.take(batch, std::chrono::milliseconds(100))) processBatch(batch, false);
    publishMapIfDue(false);
  }
  queue_.take(batch, std::chrono::milliseconds(0));
  processBatch(batch, true);  // the remaining points, for the files saved on shutdown
}

void LioNode::processBatch(InputBatch& batch, bool final_flush) {
  std::lock_guard<std::mutex> lock(pipeline_mutex_);
  if (!ensurePipeline()) {
    batch = InputBatch();  // nothing can be fused before the extrinsic is known
    return;
  }
  // In arrival order, so that the input checks compare a scan with the IMU data of its time
  // even when the worker fell behind and the batch spans seconds.
  std::size_t i = 0, c = 0;
  while (i < batch.imu.size() || c < batch.clouds.size()) {
    const bool imu_next = c == batch.clouds.size() ||
                          (i < batch.imu.size() &&
                           batch.imu[i].receive_s <= batch.clouds[c].receive_s);
    if (imu_next) feedImu(batch.imu[i++]);
    else feedCloud(batch.clouds[c++]);
  }
  try {
    const core::ProcessOutput output = final_flush ? pipeline_->flush() : pipeline_->process();
    logInitStatus();
    handleOutput(output, final_flush);
  } catch (const std::exception& error) {
    ROS_ERROR_STREAM_THROTTLE(5.0, "pointwise_lio: estimator error: " << error.what());
  }
  if (!pending_reset_.empty()) {
    resetPipeline(pending_reset_);
    pending_reset_.clear();
  }
  const core::InputCounters counters = pipeline_->inputCounters();
  const InputMonitorCounters monitor = monitor_->counters();
  const core::HealthReport health = pipeline_->health();
  stats_.update([&](NodeStatsSnapshot& s) {
    s.pipeline = counters;
    s.monitor = monitor;
    s.health = health;
  });
  batch = InputBatch();
}

void LioNode::handleOutput(const core::ProcessOutput& output, bool final_flush) {
  // Before the health events: a reset among them starts a new odom frame, and clearState()
  // resets the back-end after it has seen the poses of the old one.
  if (backend_) backend_->add(output);
  if (!final_flush) {
    publishOdometry(output.odometry);
  } else {
    for (const core::Odometry& estimate : output.odometry) {
      if (isFiniteOdometry(estimate)) trajectory_->add(toTumPose(estimate));
    }
  }
  for (const core::ScanReport& report : output.scans) {
    stats_.update([&](NodeStatsSnapshot& s) {
      ++s.scans_processed;
      s.saturated_gyro_channels += report.saturated_gyro_channels;
      s.saturated_accel_channels += report.saturated_accel_channels;
      s.last_points_used = report.points_used;
      s.last_points_fused = report.points_fused;
      s.last_cpu_ms = report.cpu_ms;
      s.max_cpu_ms = std::max(s.max_cpu_ms, report.cpu_ms);
      s.sum_cpu_ms += report.cpu_ms;
      s.map_size = report.map_size;
    });
    if (!final_flush) publishScan(report);
  }
  for (const core::HealthEvent& event : output.health_events) onHealthEvent(event);
}

void LioNode::logInitStatus() {
  const core::InitStatus& status = pipeline_->initStatus();
  const bool initialized = status.state == core::InitState::kInitialized;
  const int state = static_cast<int>(status.state);
  if (state != last_init_state_) {
    if (status.state == core::InitState::kFailed) {
      ROS_ERROR_STREAM("pointwise_lio: initialisation failed: " << status.message);
    } else {
      ROS_INFO_STREAM("pointwise_lio: " << status.message);
    }
    last_init_state_ = state;
  } else if (!initialized) {
    ROS_INFO_STREAM_THROTTLE(2.0, "pointwise_lio: initialising: " << status.message);
  }
  stats_.update([&](NodeStatsSnapshot& s) {
    s.initialized = initialized;
    s.init_failed = status.state == core::InitState::kFailed;
    s.init_message = status.message;
    s.imu_noise = pipeline_->imuNoise();
  });
}

}  // namespace pointwise_lio::ros1
