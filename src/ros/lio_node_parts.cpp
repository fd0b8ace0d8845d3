// The node's master-free parts: input queue, path builder and message conversions.
#include <sensor_msgs/point_cloud2_iterator.h>

#include <algorithm>
#include <cmath>

#include "pointwise_lio/ros/lio_node.hpp"

namespace pointwise_lio::ros1 {

// ---- InputQueue ----

void InputQueue::setLimits(std::size_t max_imu, std::size_t max_clouds) {
  std::lock_guard<std::mutex> lock(mutex_);
  max_imu_ = std::max<std::size_t>(1, max_imu);
  max_clouds_ = std::max<std::size_t>(1, max_clouds);
}

void InputQueue::pushImu(PendingImu imu) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    imu_.push_back(std::move(imu));
    while (imu_.size() > max_imu_) {
      imu_.pop_front();
      ++dropped_imu_;
    }
  }
  ready_.notify_one();
}

void InputQueue::pushCloud(PendingCloud cloud) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    clouds_.push_back(std::move(cloud));
    while (clouds_.size() > max_clouds_) {
      clouds_.pop_front();
      ++dropped_clouds_;
    }
  }
  ready_.notify_one();
}

bool InputQueue::take(InputBatch& batch, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait_for(lock, timeout, [&] { return wake_ || !imu_.empty() || !clouds_.empty(); });
  wake_ = false;
  batch.imu.assign(std::make_move_iterator(imu_.begin()), std::make_move_iterator(imu_.end()));
  batch.clouds.assign(std::make_move_iterator(clouds_.begin()),
                      std::make_move_iterator(clouds_.end()));
  imu_.clear();
  clouds_.clear();
  return !batch.empty();
}

void InputQueue::wakeUp() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    wake_ = true;
  }
  ready_.notify_all();
}

std::size_t InputQueue::droppedImu() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_imu_;
}

std::size_t InputQueue::droppedClouds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_clouds_;
}

// ---- PathBuilder ----

void PathBuilder::configure(const std::string& frame, std::size_t max_poses,
                            double min_spacing_m) {
  path_.header.frame_id = frame;
  max_poses_ = std::max<std::size_t>(1, max_poses);
  min_spacing_m_ = min_spacing_m;
}

bool PathBuilder::add(const geometry_msgs::PoseStamped& pose) {
  if (!path_.poses.empty()) {
    const auto& last = path_.poses.back().pose.position;
    const double dx = pose.pose.position.x - last.x;
    const double dy = pose.pose.position.y - last.y;
    const double dz = pose.pose.position.z - last.z;
    if (dx * dx + dy * dy + dz * dz < min_spacing_m_ * min_spacing_m_) return false;
  }
  path_.poses.push_back(pose);
  if (path_.poses.size() > max_poses_) {
    // Erase in chunks so that a full path costs O(1) amortised per pose.
    const std::size_t excess = path_.poses.size() - max_poses_ + max_poses_ / 10;
    path_.poses.erase(path_.poses.begin(), path_.poses.begin() + std::min(excess, max_poses_));
  }
  path_.header.stamp = pose.header.stamp;
  return true;
}

void PathBuilder::clear() { path_.poses.clear(); }

// ---- Conversions ----

Eigen::Isometry3d poseOdomBase(const core::Odometry& odometry,
                               const Eigen::Isometry3d& T_base_imu) {
  Eigen::Isometry3d T_world_imu = Eigen::Isometry3d::Identity();
  T_world_imu.linear() = odometry.q_world_imu.normalized().toRotationMatrix();
  T_world_imu.translation() = odometry.p_world_imu;
  return T_world_imu * T_base_imu.inverse();
}

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

void copyCovariance(const Eigen::Matrix<double, 6, 6>& cov, boost::array<double, 36>& out) {
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) out[r * 6 + c] = cov(r, c);
  }
}

// Core pose covariance is [rotation error (world), position]; the base pose is
// p_base = p_imu + R p_imu_base, whose first-order error is dp - [R p_imu_base]x dtheta.
Eigen::Matrix<double, 6, 6> basePoseCovariance(const core::Odometry& odometry,
                                               const Eigen::Vector3d& lever_world) {
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();  // [dp_b; dth] <- [dth; dp]
  J.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity();
  J.block<3, 3>(0, 0) = -skew(lever_world);
  J.block<3, 3>(3, 0) = Eigen::Matrix3d::Identity();
  return J * odometry.pose_covariance * J.transpose();
}

}  // namespace

nav_msgs::Odometry toOdometryMsg(const core::Odometry& odometry,
                                 const Eigen::Isometry3d& T_base_imu, const NodeConfig& config) {
  const Eigen::Isometry3d T_odom_base = poseOdomBase(odometry, T_base_imu);
  const Eigen::Matrix3d R_world_imu = odometry.q_world_imu.normalized().toRotationMatrix();
  const Eigen::Vector3d p_imu_base = T_base_imu.inverse().translation();
  const Eigen::Matrix3d R_base_imu = T_base_imu.linear();
  const Eigen::Matrix3d R_base_world = T_odom_base.linear().transpose();

  nav_msgs::Odometry msg;
  msg.header.stamp = ros::Time(odometry.t);
  msg.header.frame_id = config.odom_frame;
  msg.child_frame_id = config.base_frame;
  const Eigen::Quaterniond q(T_odom_base.linear());
  msg.pose.pose.position.x = T_odom_base.translation().x();
  msg.pose.pose.position.y = T_odom_base.translation().y();
  msg.pose.pose.position.z = T_odom_base.translation().z();
  msg.pose.pose.orientation.x = q.x();
  msg.pose.pose.orientation.y = q.y();
  msg.pose.pose.orientation.z = q.z();
  msg.pose.pose.orientation.w = q.w();
  copyCovariance(basePoseCovariance(odometry, R_world_imu * p_imu_base), msg.pose.covariance);

  // Velocity of the base origin: v_world + omega_world x lever, expressed in the base frame.
  const Eigen::Vector3d omega_world = R_world_imu * odometry.omega_imu;
  const Eigen::Vector3d v_base_world =
      odometry.v_world + omega_world.cross(R_world_imu * p_imu_base);
  const Eigen::Vector3d v_base = R_base_world * v_base_world;
  const Eigen::Vector3d omega_base = R_base_imu * odometry.omega_imu;
  msg.twist.twist.linear.x = v_base.x();
  msg.twist.twist.linear.y = v_base.y();
  msg.twist.twist.linear.z = v_base.z();
  msg.twist.twist.angular.x = omega_base.x();
  msg.twist.twist.angular.y = omega_base.y();
  msg.twist.twist.angular.z = omega_base.z();
  Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Zero();
  G.block<3, 3>(0, 0) = R_base_world;
  G.block<3, 3>(3, 3) = R_base_imu;
  copyCovariance(G * odometry.twist_covariance * G.transpose(), msg.twist.covariance);
  return msg;
}

geometry_msgs::TransformStamped toTransformMsg(const Eigen::Isometry3d& T_parent_child,
                                               const std::string& parent,
                                               const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = parent;
  msg.child_frame_id = child;
  const Eigen::Quaterniond q(T_parent_child.linear());
  msg.transform.translation.x = T_parent_child.translation().x();
  msg.transform.translation.y = T_parent_child.translation().y();
  msg.transform.translation.z = T_parent_child.translation().z();
  msg.transform.rotation.x = q.x();
  msg.transform.rotation.y = q.y();
  msg.transform.rotation.z = q.z();
  msg.transform.rotation.w = q.w();
  return msg;
}

sensor_msgs::PointCloud2 toCloudMsg(const std::vector<Eigen::Vector3f>& points,
                                    const std::string& frame, const ros::Time& stamp) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  modifier.setPointCloud2Fields(3, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1,
                                sensor_msgs::PointField::FLOAT32, "z", 1,
                                sensor_msgs::PointField::FLOAT32);
  const std::size_t finite = static_cast<std::size_t>(std::count_if(
      points.begin(), points.end(), [](const Eigen::Vector3f& p) { return p.allFinite(); }));
  modifier.resize(finite);
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x");
  sensor_msgs::PointCloud2Iterator<float> y(msg, "y");
  sensor_msgs::PointCloud2Iterator<float> z(msg, "z");
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;  // never publish NaN
    *x = p.x();
    *y = p.y();
    *z = p.z();
    ++x;
    ++y;
    ++z;
  }
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(finite);
  msg.is_dense = true;
  return msg;
}

bool isFiniteOdometry(const core::Odometry& o) {
  return std::isfinite(o.t) && o.q_world_imu.coeffs().allFinite() &&
         o.q_world_imu.norm() > 0.5 && o.p_world_imu.allFinite() && o.v_world.allFinite() &&
         o.omega_imu.allFinite() && o.pose_covariance.allFinite() &&
         o.twist_covariance.allFinite();
}

std::string resolveOutputPath(const std::string& path, const std::string& output_dir,
                              const std::string& default_name) {
  if (!path.empty()) return path;
  if (output_dir.empty()) return "";
  return output_dir + "/" + default_name;
}

}  // namespace pointwise_lio::ros1
