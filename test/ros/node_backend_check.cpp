// rostest checker (node_backend.test): the node with backend/enable: true and GPS on the
// synthetic recording with /gps/fix (no revisit). map -> odom must be published and finite
// (near identity: no loop), ~corrected_path must hold the keyframes' base poses in the map
// frame along the odometry, ~global_map must arrive in the map frame, save_map must write the
// corrected global map and the `backend` diagnostics must count the keyframes and GPS fixes.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <mutex>

#include "pointwise_lio/SaveMap.h"
#include "synthetic_scene.hpp"
#include "test_helpers.hpp"

namespace {

using pointwise_lio::test::waitFor;

struct Received {
  std::mutex mutex;
  nav_msgs::Path path;
  std::size_t path_msgs = 0;
  std::size_t map_points = 0;
  std::string map_frame;
  std::map<std::string, std::string> diagnostics;  ///< values of the `backend` status
};

class NodeBackend : public ::testing::Test {
 protected:
  void SetUp() override {
    pnh_.param<std::string>("ns", ns_, "/pointwise_lio");
    pnh_.param("bag_duration", bag_duration_, 8.0);
    odometry_.subscribe(nh_, ns_ + "/odometry");
    subs_.push_back(nh_.subscribe<nav_msgs::Path>(ns_ + "/corrected_path", 2,
                                                  [this](const nav_msgs::Path::ConstPtr& msg) {
                                                    std::lock_guard<std::mutex> lock(rx_.mutex);
                                                    rx_.path = *msg;
                                                    ++rx_.path_msgs;
                                                  }));
    subs_.push_back(nh_.subscribe<sensor_msgs::PointCloud2>(
        ns_ + "/global_map", 2, [this](const sensor_msgs::PointCloud2::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(rx_.mutex);
          rx_.map_points = std::max<std::size_t>(rx_.map_points, msg->width * msg->height);
          rx_.map_frame = msg->header.frame_id;
        }));
    subs_.push_back(nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 10, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          for (const auto& status : msg->status) {
            if (status.name.find("backend") == std::string::npos) continue;
            std::lock_guard<std::mutex> lock(rx_.mutex);
            for (const auto& kv : status.values) rx_.diagnostics[kv.key] = kv.value;
          }
        }));
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_{"~"};
  std::string ns_;
  double bag_duration_ = 8.0;
  pointwise_lio::test::OdometryRecorder odometry_;
  Received rx_;
  std::vector<ros::Subscriber> subs_;
};

TEST_F(NodeBackend, CorrectionPathGlobalMapAndSave) {
  const pointwise_lio::test::SceneSettings scene;
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  const double t_end = scene.t0 + bag_duration_ - 0.3;
  ASSERT_TRUE(odometry_.waitUntilStamp(t_end, 60.0 + 3 * bag_duration_));

  // map -> odom from the back-end: finite, and without a loop or GPS (almost) the identity.
  geometry_msgs::TransformStamped T;
  try {
    T = tf_buffer.lookupTransform("map", "odom", ros::Time(0), ros::Duration(1.0));
  } catch (const tf2::TransformException& error) {
    FAIL() << "map -> odom does not resolve: " << error.what();
  }
  const auto& t = T.transform.translation;
  const auto& q = T.transform.rotation;
  for (double v : {t.x, t.y, t.z, q.x, q.y, q.z, q.w}) ASSERT_TRUE(std::isfinite(v));
  EXPECT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, 1e-6);
  EXPECT_LT(std::sqrt(t.x * t.x + t.y * t.y + t.z * t.z), 0.05);
  EXPECT_GT(std::abs(q.w), 0.9999);
  EXPECT_TRUE(tf_buffer.canTransform("map", "lidar_link", ros::Time(0), ros::Duration(1.0)));

  // Corrected path: keyframes every ~1 m along ~3.7 m, on the odometry (map ~ odom here).
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> l(rx_.mutex);
        return rx_.path.poses.size() >= 3;
      },
      10.0))
      << "fewer than 3 keyframe poses on " << ns_ << "/corrected_path";
  const std::vector<nav_msgs::Odometry> odometry = odometry_.messages();
  {
    std::lock_guard<std::mutex> lock(rx_.mutex);
    EXPECT_EQ(rx_.path.header.frame_id, "map");
    std::printf("corrected path: %zu poses in %zu messages\n", rx_.path.poses.size(),
                rx_.path_msgs);
    for (const geometry_msgs::PoseStamped& pose : rx_.path.poses) {
      const double stamp = pose.header.stamp.toSec();
      const auto nearest = std::min_element(odometry.begin(), odometry.end(),
                                            [&](const auto& a, const auto& b) {
                                              return std::abs(a.header.stamp.toSec() - stamp) <
                                                     std::abs(b.header.stamp.toSec() - stamp);
                                            });
      ASSERT_NE(nearest, odometry.end());
      if (std::abs(nearest->header.stamp.toSec() - stamp) > 0.02) continue;  // odometry capped
      const auto& a = pose.pose.position;
      const auto& b = nearest->pose.pose.position;
      EXPECT_LT(std::hypot(a.x - b.x, a.y - b.y, a.z - b.z), 0.05) << "keyframe at " << stamp;
    }

    // Global map (node/global_map_period 1 s in the test) and its diagnostics.
    EXPECT_GT(rx_.map_points, 1000u) << "no global map on " << ns_ << "/global_map";
    EXPECT_EQ(rx_.map_frame, "map");
    // The bag's /gps/fix: 40 messages at 5 Hz, the 3rd without fix, the 5th with a NaN latitude.
    auto value = [&](const char* key) {
      const auto it = rx_.diagnostics.find(key);
      return it == rx_.diagnostics.end() ? -1 : std::stoi(it->second);
    };
    EXPECT_GE(value("keyframes"), 3) << "no `backend` diagnostics with keyframes";
    EXPECT_GE(value("GPS messages received"), 35);
    EXPECT_EQ(value("GPS fixes refused (message)"), 1);
    EXPECT_EQ(value("GPS messages without fix"), 1);
    EXPECT_GT(value("GPS fixes used"), 10);
    std::printf("backend diagnostics: keyframes %d, GPS used %d, rejected %d, aligned %s\n",
                value("keyframes"), value("GPS fixes used"), value("GPS fixes rejected (back-end)"),
                rx_.diagnostics["GPS aligned (map <- ENU)"].c_str());
  }

  // save_map writes the corrected global map.
  const std::string dir = pointwise_lio::test::makeTempDir("pwlio_node_backend");
  pointwise_lio::SaveMap save;
  save.request.path = dir + "/global.pcd";
  ASSERT_TRUE(ros::service::call(ns_ + "/save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  EXPECT_NE(save.response.message.find("global map"), std::string::npos) << save.response.message;
  const auto pcd = pointwise_lio::test::readPcd(save.request.path);
  EXPECT_TRUE(pcd.ok) << pcd.error;
  EXPECT_GT(pcd.points, 1000);
}

}  // namespace

int main(int argc, char** argv) {
  return pointwise_lio::test::runRosTests(argc, argv, "node_backend_test", 2);
}
