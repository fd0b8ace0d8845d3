// LioNode services (save_map, save_trajectory, reset) and saving on shutdown. The data is copied
// under pipeline_mutex_ and written outside it, atomically (file_io.hpp).
#include "pointwise_lio/ros/file_io.hpp"
#include "pointwise_lio/ros/imu_adapter.hpp"
#include "pointwise_lio/ros/lio_node.hpp"

namespace pointwise_lio::ros1 {
namespace {

std::string parentDirectory(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos || slash == 0) return slash == 0 ? "/" : "";
  return path.substr(0, slash);
}

template <class Write>
SaveResult writeFile(const std::string& path, const char* what, std::size_t count, Write write) {
  SaveResult result;
  result.path = path;
  if (path.empty()) {
    result.message =
        std::string("no path given and node/output_dir is not set: nowhere to save the ") + what;
    return result;
  }
  try {
    const std::string dir = parentDirectory(path);
    if (!dir.empty()) makeDirectories(dir);
    write();
    result.success = true;
    result.message = "saved " + std::to_string(count) + " " + what + " to " + path;
  } catch (const std::exception& error) {
    result.message = std::string("could not save the ") + what + ": " + error.what();
  }
  return result;
}

}  // namespace

SaveResult LioNode::saveMap(const std::string& requested_path, bool wait_for_backend) {
  const std::string path = resolveOutputPath(requested_path, config_.output_dir, "map.pcd");
  std::vector<Eigen::Vector3f> points;
  if (backend_) {  // the corrected global map, map frame
    if (!path.empty()) points = backend_->globalMap(wait_for_backend);
    return writeFile(path, "global map points (map frame)", points.size(),
                     [&] { writePcd(path, points); });
  }
  {
    std::lock_guard<std::mutex> lock(pipeline_mutex_);
    if (!path.empty() && pipeline_) points = pipeline_->mapPoints();
  }
  return writeFile(path, "map points", points.size(), [&] { writePcd(path, points); });
}

SaveResult LioNode::saveTrajectory(const std::string& requested_path) {
  const std::string path = resolveOutputPath(requested_path, config_.output_dir, "trajectory.tum");
  // Only the spool's size is taken under the lock; the copy runs outside it, while the worker
  // goes on appending beyond that size.
  std::shared_ptr<TrajectorySpool> spool;
  std::uint64_t bytes = 0;
  std::size_t lines = 0;
  {
    std::lock_guard<std::mutex> lock(pipeline_mutex_);
    spool = trajectory_;
    try {
      spool->flush();
    } catch (const std::exception& error) {
      return {false, std::string("could not save the poses: ") + error.what(), path};
    }
    bytes = spool->bytes();
    lines = spool->lines();
  }
  return writeFile(path, "poses", lines, [&] { spool->copyTo(path, bytes); });
}

bool LioNode::saveMapService(SaveMap::Request& req, SaveMap::Response& res) {
  const SaveResult result = saveMap(req.path);
  if (result.success) ROS_INFO_STREAM("pointwise_lio: " << result.message);
  else ROS_ERROR_STREAM("pointwise_lio: save_map: " << result.message);
  res.success = result.success;
  res.message = result.message;
  res.path = result.path;
  return true;
}

bool LioNode::saveTrajectoryService(SaveTrajectory::Request& req, SaveTrajectory::Response& res) {
  const SaveResult result = saveTrajectory(req.path);
  if (result.success) ROS_INFO_STREAM("pointwise_lio: " << result.message);
  else ROS_ERROR_STREAM("pointwise_lio: save_trajectory: " << result.message);
  res.success = result.success;
  res.message = result.message;
  res.path = result.path;
  return true;
}

bool LioNode::resetService(std_srvs::Trigger::Request& /*req*/, std_srvs::Trigger::Response& res) {
  std::size_t poses = 0;
  {
    std::lock_guard<std::mutex> lock(pipeline_mutex_);
    poses = trajectory_->lines();
    clearState();
  }
  res.success = true;
  res.message = "estimator, map, path and trajectory cleared (" + std::to_string(poses) +
                " poses dropped); re-initialising from the next IMU data";
  ROS_WARN_STREAM("pointwise_lio: reset: " << res.message);
  return true;
}

void LioNode::clearState(bool reset_core) {
  if (pipeline_ && reset_core) pipeline_->reset();
  // A new odom frame. A core reset (reset_core false) reached the back-end with the output
  // that reported it, and Backend::add() restarted it there with the poses after the reset.
  if (backend_ && reset_core) backend_->reset();
  trajectory_ = newTrajectorySpool();
  path_.clear();
  last_odometry_published_t_ = -1.0;
  last_init_state_ = -1;
  clock_checker_ = std::make_unique<ClockChecker>(
      input_config_.clock_mismatch_s, input_config_.imu_topic, input_config_.lidar_topic);
  monitor_->restart();
}

void LioNode::onHealthEvent(const core::HealthEvent& event) {
  const std::string text = std::string(core::toString(event.fault)) + ", " +
                           core::toString(event.action) + ": " + event.reason;
  if (event.action == core::HealthAction::kReset) {
    resetPipeline("the estimator reset itself (" + text + ")", false);
  } else {
    ROS_WARN_STREAM_THROTTLE(2.0, "pointwise_lio: estimator health: " << text);
  }
}

void LioNode::resetPipeline(const std::string& reason, bool reset_core) {
  std::string saved;
  const std::size_t number = stats_.get().resets + 1;
  if (!config_.output_dir.empty() && trajectory_->lines() > 0) {
    // Nothing is lost: the segment before the reset is kept next to the shutdown files.
    const std::string stem = config_.output_dir + "/before_reset_" + std::to_string(number);
    try {
      trajectory_->flush();
      trajectory_->copyTo(stem + "_trajectory.tum", trajectory_->bytes());
      writePcd(stem + "_map.pcd", backend_ ? backend_->globalMap(true) : pipeline_->mapPoints());
      saved = "; map and trajectory so far saved as " + stem + "_{map.pcd,trajectory.tum}";
    } catch (const std::exception& error) {
      saved = std::string("; could not save the segment before the reset: ") + error.what();
    }
  }
  clearState(reset_core);
  stats_.update([&](NodeStatsSnapshot& s) {
    ++s.resets;
    s.last_reset_reason = reason;
  });
  ROS_WARN_STREAM("pointwise_lio: reset #" << number << ": " << reason << saved
                                           << "; re-initialising from the next IMU data");
}

std::shared_ptr<TrajectorySpool> LioNode::newTrajectorySpool() const {
  if (!config_.output_dir.empty()) {
    try {
      makeDirectories(config_.output_dir);
      return std::make_shared<TrajectorySpool>(config_.output_dir);
    } catch (const std::exception& error) {
      ROS_WARN_STREAM("pointwise_lio: node/output_dir: " << error.what()
                                                         << "; spooling the trajectory to /tmp");
    }
  }
  return std::make_shared<TrajectorySpool>("");
}

void LioNode::saveOnShutdown() {
  if (saved_on_shutdown_ || config_.output_dir.empty()) return;
  saved_on_shutdown_ = true;
  for (const SaveResult& result : {saveMap("", true), saveTrajectory("")}) {
    // rosconsole may already be shut down here; stderr always works.
    std::fprintf(stderr, "[pointwise_lio] on shutdown: %s\n", result.message.c_str());
  }
}

}  // namespace pointwise_lio::ros1
