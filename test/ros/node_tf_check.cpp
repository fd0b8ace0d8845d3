// rostest checker (node_tf.test): the node with lidar/extrinsic_from_tf: true, whose
// lidar/extrinsic_* parameters are wrong on purpose (90 deg of yaw, no lever arm). While TF has
// no imu_link <- lidar_link it must fuse nothing, publish no odometry and say in its diagnostics
// which transform it waits for. Once this checker publishes the transform on /tf_static (while
// the recording is still at rest), the odometry must follow the ground truth, which the wrong
// parameters could not give; the node must hang imu_link under base_link itself and never
// publish imu_link -> lidar_link, which the tree it read already has.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <mutex>
#include <set>

#include "synthetic_scene.hpp"
#include "test_helpers.hpp"

namespace {

using pointwise_lio::test::waitFor;

struct Received {
  std::mutex mutex;
  std::string init_message;  ///< "initialisation" of the node's `estimator` status
  std::set<std::string> static_children_from_node;  ///< child frames the node put on /tf_static
};

class NodeTf : public ::testing::Test {
 protected:
  void SetUp() override {
    pnh_.param<std::string>("ns", ns_, "/pointwise_lio");
    pnh_.param("bag_duration", bag_duration_, 8.0);
    odometry_.subscribe(nh_, ns_ + "/odometry");
    diagnostics_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 10, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          for (const auto& status : msg->status) {
            if (status.name.find("estimator") == std::string::npos) continue;
            for (const auto& kv : status.values) {
              if (kv.key != "initialisation") continue;
              std::lock_guard<std::mutex> lock(rx_.mutex);
              rx_.init_message = kv.value;
            }
          }
        });
    // A MessageEvent callback (not a message pointer one) keeps the publisher's name.
    using TfEvent = const ros::MessageEvent<const tf2_msgs::TFMessage>&;
    const boost::function<void(TfEvent)> on_tf_static = [this](TfEvent event) {
      if (event.getPublisherName() != ns_) return;
      std::lock_guard<std::mutex> lock(rx_.mutex);
      for (const auto& T : event.getMessage()->transforms) {
        rx_.static_children_from_node.insert(T.child_frame_id);
      }
    };
    tf_static_sub_ = nh_.subscribe<tf2_msgs::TFMessage, TfEvent>("/tf_static", 10, on_tf_static);
  }

  std::string initMessage() {
    std::lock_guard<std::mutex> lock(rx_.mutex);
    return rx_.init_message;
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_{"~"};
  std::string ns_;
  double bag_duration_ = 8.0;
  pointwise_lio::test::OdometryRecorder odometry_;
  Received rx_;
  ros::Subscriber diagnostics_sub_, tf_static_sub_;
};

TEST_F(NodeTf, WaitsForTheExtrinsicThenUsesIt) {
  const pointwise_lio::test::SceneSettings scene;
  // Listening from the start: once the recording ends, sim time stops and nothing new arrives.
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);

  // Waiting: the frames are named, nothing is estimated.
  ASSERT_TRUE(waitFor(
      [&] { return initMessage().find("waiting for static TF") != std::string::npos; }, 60.0))
      << "the node did not report that it waits for the extrinsic (initialisation: '"
      << initMessage() << "')";
  const std::string waiting = initMessage();
  std::printf("while TF is missing: %s\n", waiting.c_str());
  EXPECT_NE(waiting.find("imu_link <- lidar_link"), std::string::npos) << waiting;
  EXPECT_NE(waiting.find("/tf_static"), std::string::npos) << waiting;
  EXPECT_TRUE(odometry_.messages().empty()) << "odometry published before the extrinsic was known";

  // The transform, published while the recording is still at rest (played at half speed).
  tf2_ros::StaticTransformBroadcaster broadcaster;
  geometry_msgs::TransformStamped T_imu_lidar;
  T_imu_lidar.header.stamp = ros::Time::now();
  T_imu_lidar.header.frame_id = "imu_link";
  T_imu_lidar.child_frame_id = "lidar_link";
  T_imu_lidar.transform.translation.x = scene.p_imu_lidar.x();
  T_imu_lidar.transform.translation.y = scene.p_imu_lidar.y();
  T_imu_lidar.transform.translation.z = scene.p_imu_lidar.z();
  T_imu_lidar.transform.rotation.w = 1.0;
  broadcaster.sendTransform(T_imu_lidar);
  const double t_tf = ros::Time::now().toSec();
  std::printf("T_imu_lidar published at %.2f s of the recording (rest ends at %.2f s)\n",
              t_tf - scene.t0, scene.static_s);
  ASSERT_LT(t_tf, scene.t0 + scene.static_s) << "the recording was already moving";

  const double t_end = scene.t0 + bag_duration_ - 0.3;
  ASSERT_TRUE(odometry_.waitUntilStamp(t_end, 60.0 + 4 * bag_duration_));
  const std::vector<nav_msgs::Odometry> odometry = odometry_.messages();
  const double t_first = odometry.front().header.stamp.toSec();
  std::printf("odometry: %zu messages from %.2f s to %.2f s of the recording\n", odometry.size(),
              t_first - scene.t0, odometry.back().header.stamp.toSec() - scene.t0);
  EXPECT_GT(t_first, t_tf - 0.5) << "odometry from data before the extrinsic was known";

  const auto position = pointwise_lio::test::positionError(odometry, scene);
  const double rms = position.rms_m, max_error = position.max_m;
  std::printf("odometry position error with the extrinsic from TF: rms %.3f m, max %.3f m\n", rms,
              max_error);
  // The same bounds as node.test, where the extrinsic comes from the parameters (measured here:
  // rms 0.019 m, max 0.027 m).
  EXPECT_LT(rms, 0.04);
  EXPECT_LT(max_error, 0.054);

  // TF: the node adds base_link -> imu_link, and leaves imu_link -> lidar_link to its owner.
  // No timeouts here: they count sim time, which has stopped with the recording.
  geometry_msgs::TransformStamped T_base_lidar;
  try {
    T_base_lidar = tf_buffer.lookupTransform("base_link", "lidar_link", ros::Time(0));
  } catch (const tf2::TransformException& error) {
    FAIL() << "base_link -> lidar_link does not resolve: " << error.what();
  }
  EXPECT_NEAR(T_base_lidar.transform.translation.x, scene.p_imu_lidar.x(), 1e-6);
  EXPECT_NEAR(T_base_lidar.transform.translation.z, scene.p_imu_lidar.z(), 1e-6);
  std::string error;
  EXPECT_TRUE(tf_buffer.canTransform("map", "lidar_link", ros::Time(0), &error)) << error;
  std::lock_guard<std::mutex> lock(rx_.mutex);
  EXPECT_EQ(rx_.static_children_from_node.count("imu_link"), 1u)
      << "the node did not publish base_link -> imu_link on /tf_static";
  EXPECT_EQ(rx_.static_children_from_node.count("lidar_link"), 0u)
      << "the node published a second imu_link -> lidar_link";
}

}  // namespace

int main(int argc, char** argv) {
  return pointwise_lio::test::runRosTests(argc, argv, "node_tf_test", 2);
}
