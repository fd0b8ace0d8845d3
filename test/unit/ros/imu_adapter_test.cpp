// IMU adapter (rotation, refusals with reasons, stamp override) and the clock checker.
#include "pointwise_lio/ros/imu_adapter.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pointwise_lio::ros1 {
namespace {

sensor_msgs::Imu imuMsg(double t, Eigen::Vector3d gyro, Eigen::Vector3d accel) {
  sensor_msgs::Imu msg;
  msg.header.stamp.fromSec(t);
  msg.angular_velocity.x = gyro.x();
  msg.angular_velocity.y = gyro.y();
  msg.angular_velocity.z = gyro.z();
  msg.linear_acceleration.x = accel.x();
  msg.linear_acceleration.y = accel.y();
  msg.linear_acceleration.z = accel.z();
  msg.orientation_covariance[0] = -1;
  return msg;
}

TEST(ImuAdapter, IdentityKeepsValuesAndStamp) {
  ImuAdapter adapter(ImuInputConfig{});
  const auto r = adapter.convert(imuMsg(1622.5, {0.1, -0.2, 0.3}, {0.0, 0.1, 9.8}));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(r.sample.t, 1622.5);
  EXPECT_EQ(r.sample.gyro_imu, Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_EQ(r.sample.accel_imu, Eigen::Vector3d(0.0, 0.1, 9.8));
}

TEST(ImuAdapter, RotationIntoTheImuFrame) {
  ImuInputConfig config;
  config.R_imu_msg = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // 90 deg about z
  ImuAdapter adapter(config);
  const auto r = adapter.convert(imuMsg(1.0, {1.0, 0.0, 0.0}, {0.0, 2.0, 9.8}));
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.sample.gyro_imu.isApprox(Eigen::Vector3d(0.0, 1.0, 0.0)));
  EXPECT_TRUE(r.sample.accel_imu.isApprox(Eigen::Vector3d(-2.0, 0.0, 9.8)));
  config.R_imu_msg = {1, 0, 0, 0, 1, 0, 0, 0, -1};  // a reflection, not a rotation
  EXPECT_THROW(ImuAdapter{config}, core::ConfigError);
}

TEST(ImuAdapter, RefusalsGiveTheReason) {
  ImuAdapter adapter(ImuInputConfig{});
  const double nan = std::nan("");
  EXPECT_EQ(adapter.convert(imuMsg(1.0, {nan, 0, 0}, {0, 0, 9.8})).error,
            "NaN or Inf in angular_velocity");
  EXPECT_EQ(adapter.convert(imuMsg(1.0, {0, 0, 0}, {0, INFINITY, 9.8})).error,
            "NaN or Inf in linear_acceleration");
  EXPECT_NE(adapter.convert(imuMsg(1.0, {0, 0, 0}, {0, 0, 0})).error.find("all-zero"),
            std::string::npos);
  EXPECT_NE(adapter.convert(imuMsg(0.0, {0, 0, 0.1}, {0, 0, 9.8})).error.find("stamp is zero"),
            std::string::npos);
}

TEST(ImuAdapter, ReceiveTimeReplacesTheStamp) {
  ImuAdapter adapter(ImuInputConfig{});
  const auto r = adapter.convert(imuMsg(1622.5, {0, 0, 0.1}, {0, 0, 9.8}), 1592833242.25);
  ASSERT_TRUE(r.ok);
  EXPECT_DOUBLE_EQ(r.sample.t, 1592833242.25);
}

TEST(ClockChecker, SameClockPassesDifferentClocksAreExplained) {
  ClockChecker checker(2.0, "/os/imu", "/os/points");
  EXPECT_FALSE(checker.addCloudStamp(100.0).decided);  // no IMU yet
  checker.addImuStamp(100.05);
  const ClockCheck ok = checker.addCloudStamp(100.0);
  EXPECT_TRUE(ok.decided);
  EXPECT_FALSE(ok.mismatch);
  EXPECT_NEAR(ok.offset_s, -0.05, 1e-9);
  checker.addImuStamp(1622.5);
  const ClockCheck bad = checker.addCloudStamp(1588075038.6);
  EXPECT_TRUE(bad.mismatch);
  EXPECT_NE(bad.message.find("/os/points"), std::string::npos);
  EXPECT_NE(bad.message.find("/os/imu"), std::string::npos);
  EXPECT_NE(bad.message.find("time_source: receive"), std::string::npos);
  EXPECT_NEAR(bad.offset_s, 1588075038.6 - 1622.5, 1e-3);
}

TEST(ClockChecker, DecidesWhicheverStreamComesFirst) {
  ClockChecker checker(2.0, "/imu", "/points");
  EXPECT_FALSE(checker.addCloudStamp(1588075038.6).decided);  // a bag that starts with a scan
  const ClockCheck check = checker.addImuStamp(1622.5);
  EXPECT_TRUE(check.decided);
  EXPECT_TRUE(check.mismatch);
  EXPECT_TRUE(checker.last().mismatch);
  EXPECT_FALSE(checker.addImuStamp(1588075038.65).mismatch);  // clocks agree again
}

}  // namespace
}  // namespace pointwise_lio::ros1
