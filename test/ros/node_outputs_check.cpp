// rostest checker (node.test, nodelet.test): while rosbag plays the synthetic recording
// (make_test_bag), the odometry must arrive at least at the IMU rate and follow the ground
// truth, the TF chain map -> odom -> base_link -> imu_link -> lidar_link must resolve with the
// configured extrinsics, the local map and registered scans must be published, and the
// services must write valid files.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_listener.h>

#include <mutex>

#include "pointwise_lio/SaveMap.h"
#include "pointwise_lio/SaveTrajectory.h"
#include "synthetic_scene.hpp"
#include "test_helpers.hpp"

namespace {

using pointwise_lio::test::waitFor;

struct Received {
  std::mutex mutex;
  std::size_t map_msgs = 0;
  std::size_t map_points = 0;
  std::string map_frame;
  std::size_t scan_msgs = 0;
  std::size_t scan_points = 0;
};

class NodeOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    pnh_.param<std::string>("ns", ns_, "/pointwise_lio");
    pnh_.param("imu_rate", imu_rate_, 200.0);
    pnh_.param("bag_duration", bag_duration_, 8.0);
    odometry_.subscribe(nh_, ns_ + "/odometry");
    map_sub_ = nh_.subscribe<sensor_msgs::PointCloud2>(
        ns_ + "/map", 2, [this](const sensor_msgs::PointCloud2::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(rx_.mutex);
          ++rx_.map_msgs;
          rx_.map_points = std::max<std::size_t>(rx_.map_points, msg->width * msg->height);
          rx_.map_frame = msg->header.frame_id;
        });
    scan_sub_ = nh_.subscribe<sensor_msgs::PointCloud2>(
        ns_ + "/registered_scan", 10, [this](const sensor_msgs::PointCloud2::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(rx_.mutex);
          ++rx_.scan_msgs;
          rx_.scan_points = std::max<std::size_t>(rx_.scan_points, msg->width * msg->height);
        });
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_{"~"};
  std::string ns_;
  double imu_rate_ = 200.0;
  double bag_duration_ = 8.0;
  pointwise_lio::test::OdometryRecorder odometry_;
  Received rx_;
  ros::Subscriber map_sub_, scan_sub_;
};

void checkTransform(tf2_ros::Buffer& buffer, const std::string& parent, const std::string& child,
                    const Eigen::Vector3d& translation) {
  geometry_msgs::TransformStamped T;
  try {
    T = buffer.lookupTransform(parent, child, ros::Time(0), ros::Duration(1.0));
  } catch (const tf2::TransformException& error) {
    FAIL() << parent << " -> " << child << " does not resolve: " << error.what();
  }
  EXPECT_NEAR(T.transform.translation.x, translation.x(), 1e-6) << parent << " -> " << child;
  EXPECT_NEAR(T.transform.translation.y, translation.y(), 1e-6) << parent << " -> " << child;
  EXPECT_NEAR(T.transform.translation.z, translation.z(), 1e-6) << parent << " -> " << child;
  EXPECT_NEAR(std::abs(T.transform.rotation.w), 1.0, 1e-6) << parent << " -> " << child;
}

TEST_F(NodeOutputs, OdometryTfMapAndServices) {
  const pointwise_lio::test::SceneSettings scene;
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  const double t_end = scene.t0 + bag_duration_ - 0.3;
  ASSERT_TRUE(odometry_.waitUntilStamp(t_end, 60.0 + 3 * bag_duration_));

  // Rate: every estimate after initialisation, at least the IMU rate.
  const std::vector<nav_msgs::Odometry> odometry = odometry_.messages();
  const double t_first = odometry.front().header.stamp.toSec();
  const double t_last = odometry.back().header.stamp.toSec();
  ASSERT_GT(t_last - t_first, 0.5 * bag_duration_) << "odometry started late: " << t_first;
  const double rate = (odometry.size() - 1) / (t_last - t_first);
  std::printf("odometry: %zu messages over %.2f s of data: %.1f Hz (IMU %.0f Hz)\n",
              odometry.size(), t_last - t_first, rate, imu_rate_);
  EXPECT_GE(rate, 0.97 * imu_rate_);
  for (std::size_t i = 1; i < odometry.size(); ++i) {
    ASSERT_GT(odometry[i].header.stamp, odometry[i - 1].header.stamp) << "stamps not increasing";
  }
  EXPECT_EQ(odometry.back().header.frame_id, "odom");
  EXPECT_EQ(odometry.back().child_frame_id, "base_link");

  // Accuracy against the analytic ground truth (base_link = IMU frame in the test config).
  const auto position = pointwise_lio::test::positionError(odometry, scene);
  const double rms = position.rms_m, max_error = position.max_m;
  std::printf("odometry position error: rms %.3f m, max %.3f m\n", rms, max_error);
  // Measured through the live node (node and nodelet, at 1x and at 0.3x, machine loaded):
  // rms 0.021 m, max 0.027 m in every run (offline run_bag: rms 0.016 m, max 0.034 m); 2x.
  EXPECT_LT(rms, 0.04);
  EXPECT_LT(max_error, 0.054);
  const auto& covariance = odometry.back().pose.covariance;
  for (int i = 0; i < 6; ++i) EXPECT_GT(covariance[i * 7], 0.0) << "pose covariance diagonal " << i;

  // TF chain map -> odom -> base_link -> imu_link -> lidar_link.
  checkTransform(tf_buffer, "map", "odom", Eigen::Vector3d::Zero());
  checkTransform(tf_buffer, "base_link", "imu_link", Eigen::Vector3d::Zero());
  checkTransform(tf_buffer, "imu_link", "lidar_link", scene.p_imu_lidar);
  EXPECT_TRUE(tf_buffer.canTransform("map", "lidar_link", ros::Time(0), ros::Duration(1.0)));

  // Map and registered scans.
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(rx_.mutex); return rx_.map_msgs > 0; },
                      10.0)) << "no map on " << ns_ << "/map";
  {
    std::lock_guard<std::mutex> lock(rx_.mutex);
    EXPECT_GT(rx_.map_points, 1000u);
    EXPECT_EQ(rx_.map_frame, "odom");
    EXPECT_GT(rx_.scan_msgs, 0.5 * bag_duration_ / scene.scan_period_s);
    EXPECT_GT(rx_.scan_points, 200u);
  }

  // Services write valid files.
  const std::string dir = pointwise_lio::test::makeTempDir("pwlio_node_test");
  pointwise_lio::SaveMap save_map;
  save_map.request.path = dir + "/sub/map.pcd";
  ASSERT_TRUE(ros::service::call(ns_ + "/save_map", save_map));
  EXPECT_TRUE(save_map.response.success) << save_map.response.message;
  const auto pcd = pointwise_lio::test::readPcd(save_map.request.path);
  EXPECT_TRUE(pcd.ok) << pcd.error;
  EXPECT_GT(pcd.points, 1000);

  pointwise_lio::SaveTrajectory save_trajectory;
  save_trajectory.request.path = dir + "/trajectory.tum";
  ASSERT_TRUE(ros::service::call(ns_ + "/save_trajectory", save_trajectory));
  EXPECT_TRUE(save_trajectory.response.success) << save_trajectory.response.message;
  std::string error;
  const auto poses = pointwise_lio::test::readTum(save_trajectory.request.path, error);
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_GE(poses.size(), odometry.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& p = poses[i];
    ASSERT_NEAR(p.qx * p.qx + p.qy * p.qy + p.qz * p.qz + p.qw * p.qw, 1.0, 1e-4) << "line " << i;
    if (i > 0) {
      ASSERT_GT(p.t, poses[i - 1].t) << "line " << i;
    }
  }

  // A save without a path and without node/output_dir fails with a message, never silently.
  pointwise_lio::SaveMap no_path;
  ASSERT_TRUE(ros::service::call(ns_ + "/save_map", no_path));
  EXPECT_FALSE(no_path.response.success);
  EXPECT_NE(no_path.response.message.find("output_dir"), std::string::npos);

  std_srvs::Trigger reset;
  ASSERT_TRUE(ros::service::call(ns_ + "/reset", reset));
  EXPECT_TRUE(reset.response.success);
  ASSERT_TRUE(ros::service::call(ns_ + "/save_trajectory", save_trajectory));
  EXPECT_LT(pointwise_lio::test::readTum(save_trajectory.request.path, error).size(), 10u)
      << "reset did not clear the trajectory";
}

}  // namespace

int main(int argc, char** argv) {
  return pointwise_lio::test::runRosTests(argc, argv, "node_outputs_test", 2);
}
