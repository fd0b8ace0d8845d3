// LioNode outputs: odometry, TF (REP 105), path, registered scan and local map. Called by the
// worker thread with pipeline_mutex_ held.
#include "pointwise_lio/ros/lio_node.hpp"

namespace pointwise_lio::ros1 {
namespace {

geometry_msgs::PoseStamped toPoseStamped(const nav_msgs::Odometry& odometry) {
  geometry_msgs::PoseStamped pose;
  pose.header = odometry.header;
  pose.pose = odometry.pose.pose;
  return pose;
}

}  // namespace

void LioNode::publishOdometry(const std::vector<core::Odometry>& odometry) {
  const double min_period_s =
      config_.odometry_max_rate_hz > 0.0 ? 1.0 / config_.odometry_max_rate_hz : 0.0;
  const Eigen::Isometry3d& T_base_imu = T_base_imu_;
  // map <- odom: the back-end's correction (identity without it), one value per batch.
  const Eigen::Isometry3d T_map_odom =
      backend_ ? backend_->T_map_odom() : Eigen::Isometry3d::Identity();
  for (const core::Odometry& estimate : odometry) {
    // The cap keeps every estimate at most min_period_s apart (a small tolerance lets a jittery
    // IMU at exactly the cap rate through).
    if (last_odometry_published_t_ >= 0.0 &&
        estimate.t - last_odometry_published_t_ < 0.9 * min_period_s) {
      continue;
    }
    if (estimate.t <= last_odometry_published_t_) continue;  // never publish time going back
    if (!isFiniteOdometry(estimate)) {  // never publish NaN: reset instead
      stats_.update([](NodeStatsSnapshot& s) { ++s.odometry_non_finite; });
      pending_reset_ = "the estimator produced a non-finite state at t = " +
                       std::to_string(estimate.t) + " s";
      return;
    }
    last_odometry_published_t_ = estimate.t;
    trajectory_->add(toTumPose(estimate));
    const nav_msgs::Odometry msg = toOdometryMsg(estimate, T_base_imu, config_);
    odometry_pub_.publish(msg);
    if (tf_broadcaster_) {
      const ros::Time stamp = msg.header.stamp;
      std::vector<geometry_msgs::TransformStamped> transforms;
      transforms.push_back(
          toTransformMsg(T_map_odom, config_.map_frame, config_.odom_frame, stamp));
      transforms.push_back(toTransformMsg(poseOdomBase(estimate, T_base_imu), config_.odom_frame,
                                          config_.base_frame, stamp));
      tf_broadcaster_->sendTransform(transforms);
    }
    if (config_.publish_path) path_.add(toPoseStamped(msg));
  }
}

void LioNode::publishScan(const core::ScanReport& report) {
  const ros::Time stamp(report.t_last > 0.0 ? report.t_last : report.stamp);
  if (config_.publish_registered_scan && scan_pub_.getNumSubscribers() > 0) {
    scan_pub_.publish(toCloudMsg(report.points_world, config_.odom_frame, stamp));
  }
  if (config_.publish_path && !path_.path().poses.empty()) path_pub_.publish(path_.path());
}

void LioNode::publishMapIfDue(bool force) {
  if (config_.map_publish_period_s <= 0.0) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_s = std::chrono::duration<double>(now - last_map_publish_).count();
  if (!force && since_s < config_.map_publish_period_s) return;
  if (map_pub_.getNumSubscribers() == 0) return;
  std::vector<Eigen::Vector3f> points;
  ros::Time stamp;
  {
    std::lock_guard<std::mutex> lock(pipeline_mutex_);
    if (!pipeline_ || !pipeline_->hasOdometry()) return;
    points = pipeline_->mapPoints();
    stamp = ros::Time(pipeline_->latestOdometry().t);
  }
  last_map_publish_ = now;
  map_pub_.publish(toCloudMsg(points, config_.odom_frame, stamp));
}

void LioNode::publishStaticTransforms() {
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  T_imu_lidar.linear() = pipeline_config_.lidar.R_imu_lidar();
  T_imu_lidar.translation() = pipeline_config_.lidar.p_imu_lidar();
  // Static transforms hold for all times; stamp them now (sim time may still be 0 here).
  const ros::Time stamp = ros::Time::now();
  std::vector<geometry_msgs::TransformStamped> transforms;
  if (publish_base_imu_tf_) {
    transforms.push_back(toTransformMsg(T_base_imu_, config_.base_frame, config_.imu_frame, stamp));
  }
  if (publish_imu_lidar_tf_) {
    transforms.push_back(
        toTransformMsg(T_imu_lidar, config_.imu_frame, config_.lidar_frame, stamp));
  }
  if (!transforms.empty()) static_tf_broadcaster_->sendTransform(transforms);
}

}  // namespace pointwise_lio::ros1
