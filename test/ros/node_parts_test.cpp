// Master-free tests of the node's parts: NodeConfig validation, the bounded input queue, the
// odometry conversion (frames, lever arm, covariance order), path bounds and cloud messages.
#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <limits>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/ros/lio_node.hpp"
#include "pointwise_lio/ros/node_config.hpp"

namespace pointwise_lio::ros1 {
namespace {

std::string validationError(const NodeConfig& config) {
  try {
    config.validate();
  } catch (const core::ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(NodeConfig, DefaultsAreValidAndErrorsNameTheParameter) {
  EXPECT_EQ(validationError(NodeConfig{}), "");
  NodeConfig config;
  config.base_imu_rotation = {1, 0, 0, 0, 1, 0, 0, 0, -1};  // det = -1
  EXPECT_NE(validationError(config).find("node/base_imu_rotation"), std::string::npos);
  config = NodeConfig{};
  config.base_imu_translation = {0.0, 0.1};
  EXPECT_NE(validationError(config).find("node/base_imu_translation"), std::string::npos);
  config = NodeConfig{};
  config.odom_frame = "/odom";
  EXPECT_NE(validationError(config).find("node/odom_frame"), std::string::npos);
  config = NodeConfig{};
  config.odometry_max_rate_hz = -1.0;
  EXPECT_NE(validationError(config).find("node/odometry_max_rate"), std::string::npos);
  config = NodeConfig{};
  config.max_pending_scans = 0;
  EXPECT_NE(validationError(config).find("node/max_pending_scans"), std::string::npos);
  config = NodeConfig{};
  config.base_frame = config.imu_frame;
  EXPECT_NE(validationError(config).find("distinct"), std::string::npos);
}

TEST(InputQueue, DropsAndCountsTheOldestWhenFull) {
  InputQueue queue;
  queue.setLimits(10, 3);
  for (int i = 0; i < 5; ++i) queue.pushCloud({nullptr, double(i)});
  for (int i = 0; i < 25; ++i) queue.pushImu({nullptr, double(i)});
  EXPECT_EQ(queue.droppedClouds(), 2u);
  EXPECT_EQ(queue.droppedImu(), 15u);
  InputBatch batch;
  ASSERT_TRUE(queue.take(batch, std::chrono::milliseconds(0)));
  ASSERT_EQ(batch.clouds.size(), 3u);
  EXPECT_EQ(batch.clouds.front().receive_s, 2.0);  // the newest three are kept, in order
  EXPECT_EQ(batch.clouds.back().receive_s, 4.0);
  ASSERT_EQ(batch.imu.size(), 10u);
  EXPECT_EQ(batch.imu.front().receive_s, 15.0);
  EXPECT_FALSE(queue.take(batch, std::chrono::milliseconds(10)));  // empty: times out
  EXPECT_TRUE(batch.empty());
}

TEST(InputQueue, WakeUpReturnsAWaitingTake) {
  InputQueue queue;
  std::thread waker([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    queue.wakeUp();
  });
  InputBatch batch;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(queue.take(batch, std::chrono::seconds(5)));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  waker.join();
}

core::Odometry sampleOdometry() {
  core::Odometry odometry;
  odometry.t = 12.5;
  odometry.q_world_imu = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  odometry.p_world_imu = {1.0, 2.0, 3.0};
  odometry.v_world = {1.0, 0.0, 0.0};
  odometry.omega_imu = {0.0, 0.0, 1.0};
  odometry.pose_covariance.setZero();
  odometry.pose_covariance.diagonal() << 0.01, 0.02, 0.03, 4.0, 5.0, 6.0;  // [rot, pos]
  odometry.twist_covariance.setZero();
  odometry.twist_covariance.diagonal() << 1.0, 2.0, 3.0, 0.1, 0.2, 0.3;    // [v_world, omega]
  return odometry;
}

TEST(OdometryMsg, IdentityExtrinsicReordersCovarianceAndRotatesTwist) {
  NodeConfig config;
  const nav_msgs::Odometry msg =
      toOdometryMsg(sampleOdometry(), Eigen::Isometry3d::Identity(), config);
  EXPECT_EQ(msg.header.frame_id, "odom");
  EXPECT_EQ(msg.child_frame_id, "base_link");
  EXPECT_DOUBLE_EQ(msg.header.stamp.toSec(), 12.5);
  EXPECT_NEAR(msg.pose.pose.position.z, 3.0, 1e-12);
  EXPECT_NEAR(msg.pose.pose.orientation.z, std::sqrt(0.5), 1e-12);
  // ROS order [x y z rx ry rz].
  EXPECT_NEAR(msg.pose.covariance[0], 4.0, 1e-12);
  EXPECT_NEAR(msg.pose.covariance[14], 6.0, 1e-12);
  EXPECT_NEAR(msg.pose.covariance[21], 0.01, 1e-12);
  EXPECT_NEAR(msg.pose.covariance[35], 0.03, 1e-12);
  // World velocity +x seen from a base yawed by 90 deg is -y; yaw rate stays on z.
  EXPECT_NEAR(msg.twist.twist.linear.x, 0.0, 1e-12);
  EXPECT_NEAR(msg.twist.twist.linear.y, -1.0, 1e-12);
  EXPECT_NEAR(msg.twist.twist.angular.z, 1.0, 1e-12);
  // Twist covariance rotated into the base frame: world x variance becomes base y variance.
  EXPECT_NEAR(msg.twist.covariance[7], 1.0, 1e-12);
  EXPECT_NEAR(msg.twist.covariance[0], 2.0, 1e-12);
}

TEST(OdometryMsg, LeverArmMovesPoseVelocityAndCovariance) {
  NodeConfig config;
  Eigen::Isometry3d T_base_imu = Eigen::Isometry3d::Identity();
  // The IMU 0.5 m ahead of and 0.2 m above the base.
  T_base_imu.translation() = Eigen::Vector3d(0.5, 0.0, 0.2);
  core::Odometry odometry = sampleOdometry();
  const nav_msgs::Odometry msg = toOdometryMsg(odometry, T_base_imu, config);
  // Base = IMU + R (-0.5, 0, -0.2); R is a 90 deg yaw: (0, -0.5, -0.2) in the world.
  EXPECT_NEAR(msg.pose.pose.position.x, 1.0, 1e-12);
  EXPECT_NEAR(msg.pose.pose.position.y, 1.5, 1e-12);
  EXPECT_NEAR(msg.pose.pose.position.z, 2.8, 1e-12);
  // v_base = v + omega x lever = (1,0,0) + (0,0,1) x (0,-0.5,-0.2) = (1.5, 0, 0) world,
  // = (0, -1.5, 0) in the yawed base frame.
  EXPECT_NEAR(msg.twist.twist.linear.x, 0.0, 1e-12);
  EXPECT_NEAR(msg.twist.twist.linear.y, -1.5, 1e-12);
  // dp_x = dtheta x lever: yaw (0.03 rad^2) with the 0.5 m lever along world -y and pitch
  // (0.02 rad^2) with the 0.2 m lever along -z add 0.03 * 0.25 + 0.02 * 0.04 to var(x).
  EXPECT_NEAR(msg.pose.covariance[0], 4.0 + 0.03 * 0.25 + 0.02 * 0.04, 1e-12);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      EXPECT_NEAR(msg.pose.covariance[r * 6 + c], msg.pose.covariance[c * 6 + r], 1e-12);
    }
  }
  // poseOdomBase composes with the inverse extrinsic.
  const Eigen::Isometry3d T_odom_base = poseOdomBase(odometry, T_base_imu);
  EXPECT_TRUE((T_odom_base * T_base_imu.translation()).isApprox(odometry.p_world_imu, 1e-12));
}

TEST(PathBuilder, SpacingAndBound) {
  PathBuilder path;
  path.configure("odom", 100, 0.1);
  geometry_msgs::PoseStamped pose;
  for (int i = 0; i < 1000; ++i) {
    pose.pose.position.x = 0.05 * i;  // every second pose is far enough
    path.add(pose);
  }
  EXPECT_LE(path.path().poses.size(), 100u);
  EXPECT_GE(path.path().poses.size(), 80u);
  EXPECT_NEAR(path.path().poses.back().pose.position.x, 0.05 * 998, 1e-9);
  EXPECT_EQ(path.path().header.frame_id, "odom");
  for (std::size_t i = 1; i < path.path().poses.size(); ++i) {
    EXPECT_GE(path.path().poses[i].pose.position.x - path.path().poses[i - 1].pose.position.x,
              0.1 - 1e-9);
  }
}

TEST(CloudMsg, HoldsThePoints) {
  const std::vector<Eigen::Vector3f> points = {{1, 2, 3}, {-4, 5.5f, 6}};
  const sensor_msgs::PointCloud2 msg = toCloudMsg(points, "odom", ros::Time(3.0));
  EXPECT_EQ(msg.width, 2u);
  EXPECT_EQ(msg.height, 1u);
  EXPECT_EQ(msg.header.frame_id, "odom");
  sensor_msgs::PointCloud2ConstIterator<float> y(msg, "y");
  EXPECT_FLOAT_EQ(*y, 2.0f);
  ++y;
  EXPECT_FLOAT_EQ(*y, 5.5f);
}

// The publishers never carry NaN: non-finite map / scan points are left out, and a non-finite
// estimate is recognised (the node resets instead of publishing it).
TEST(CloudMsg, NonFinitePointsAreLeftOut) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<Eigen::Vector3f> points = {{1, 2, 3}, {nan, 0, 0}, {0, inf, 0}, {7, 8, 9}};
  const sensor_msgs::PointCloud2 msg = toCloudMsg(points, "odom", ros::Time(3.0));
  ASSERT_EQ(msg.width, 2u);
  EXPECT_EQ(msg.data.size(), 2u * msg.point_step);
  sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x");
  EXPECT_FLOAT_EQ(*x, 1.0f);
  ++x;
  EXPECT_FLOAT_EQ(*x, 7.0f);
}

TEST(OdometryMsg, NonFiniteEstimatesAreRecognised) {
  core::Odometry good;
  good.t = 10.0;
  EXPECT_TRUE(isFiniteOdometry(good));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<core::Odometry> bad(6, good);
  bad[0].p_world_imu.y() = nan;
  bad[1].q_world_imu.coeffs().setConstant(nan);
  bad[2].v_world.z() = std::numeric_limits<double>::infinity();
  bad[3].pose_covariance(2, 3) = nan;
  bad[4].twist_covariance(5, 5) = nan;
  bad[5].q_world_imu.coeffs().setZero();
  for (const core::Odometry& o : bad) EXPECT_FALSE(isFiniteOdometry(o)) << &o - bad.data();
}

TEST(OutputPath, ExplicitPathThenOutputDirElseEmpty) {
  EXPECT_EQ(resolveOutputPath("/a/b.pcd", "/out", "map.pcd"), "/a/b.pcd");
  EXPECT_EQ(resolveOutputPath("", "/out", "map.pcd"), "/out/map.pcd");
  EXPECT_EQ(resolveOutputPath("", "", "map.pcd"), "");
}

}  // namespace
}  // namespace pointwise_lio::ros1

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
