// sensor_msgs/NavSatFix -> back-end GPS fix: ENU at the first valid fix, covariance by type,
// NO_FIX ignored, and every bad field refused with its name (the node logs it with the topic).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "pointwise_lio/ros/gps_adapter.hpp"

namespace pointwise_lio::ros1 {
namespace {

using sensor_msgs::NavSatFix;
using sensor_msgs::NavSatStatus;

constexpr double kLat = 48.137, kLon = 11.575, kAlt = 520.0;
constexpr double kMetresPerDegLat = 111132.0;  // at 48 deg, within 0.1 %

NavSatFix fix(double lat, double lon, double alt, double t = 1000.0) {
  NavSatFix msg;
  msg.header.stamp = ros::Time(t);
  msg.status.status = NavSatStatus::STATUS_FIX;
  msg.latitude = lat;
  msg.longitude = lon;
  msg.altitude = alt;
  msg.position_covariance_type = NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  return msg;
}

TEST(GpsAdapter, FirstValidFixIsTheEnuOrigin) {
  GpsAdapter gps{backend::GpsConfig{}};
  EXPECT_FALSE(gps.hasOrigin());
  const GpsResult first = gps.convert(fix(kLat, kLon, kAlt));
  ASSERT_EQ(first.status, GpsStatus::kFix) << first.error;
  EXPECT_TRUE(first.set_origin);
  EXPECT_LT(first.fix.p_enu.norm(), 1e-6);
  EXPECT_DOUBLE_EQ(first.fix.t, 1000.0);
  EXPECT_NEAR(gps.origin().x(), kLat, 1e-12);

  // 0.001 deg north, 0.001 deg east, 10 m up.
  const GpsResult moved = gps.convert(fix(kLat + 1e-3, kLon + 1e-3, kAlt + 10.0, 1001.0));
  ASSERT_EQ(moved.status, GpsStatus::kFix);
  EXPECT_FALSE(moved.set_origin);
  const double east = 1e-3 * kMetresPerDegLat * std::cos(kLat * M_PI / 180.0);
  EXPECT_NEAR(moved.fix.p_enu.x(), east, 0.005 * east);
  EXPECT_NEAR(moved.fix.p_enu.y(), 1e-3 * kMetresPerDegLat, 0.5);
  EXPECT_NEAR(moved.fix.p_enu.z(), 10.0, 0.05);  // minus the curvature drop (~2 cm at 110 m)
}

TEST(GpsAdapter, NoFixIsIgnoredAndSetsNoOrigin) {
  GpsAdapter gps{backend::GpsConfig{}};
  NavSatFix msg = fix(kLat, kLon, kAlt);
  msg.status.status = NavSatStatus::STATUS_NO_FIX;
  const GpsResult result = gps.convert(msg);
  EXPECT_EQ(result.status, GpsStatus::kNoFix);
  EXPECT_TRUE(result.error.empty());
  EXPECT_FALSE(gps.hasOrigin());
  msg.status.status = NavSatStatus::STATUS_GBAS_FIX;  // any fix kind is a fix
  EXPECT_EQ(gps.convert(msg).status, GpsStatus::kFix);
}

TEST(GpsAdapter, CovarianceFollowsItsType) {
  backend::GpsConfig config;
  config.default_sigma_m = 2.5;
  config.min_sigma_m = 0.05;
  GpsAdapter gps(config);
  NavSatFix msg = fix(kLat, kLon, kAlt);
  msg.position_covariance = {0.04, 0.01, 0.0, 0.01, 0.09, 0.0, 0.0, 0.0, 0.25};

  msg.position_covariance_type = NavSatFix::COVARIANCE_TYPE_UNKNOWN;  // ignored: default sigma
  EXPECT_TRUE(gps.convert(msg).fix.covariance_enu.isApprox(6.25 * Eigen::Matrix3d::Identity()));

  msg.position_covariance_type = NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;  // diagonal only
  Eigen::Matrix3d diagonal = Eigen::Vector3d(0.04, 0.09, 0.25).asDiagonal();
  EXPECT_TRUE(gps.convert(msg).fix.covariance_enu.isApprox(diagonal));
  msg.position_covariance_type = NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
  EXPECT_TRUE(gps.convert(msg).fix.covariance_enu.isApprox(diagonal));

  msg.position_covariance_type = NavSatFix::COVARIANCE_TYPE_KNOWN;  // the full matrix
  const Eigen::Matrix3d full = gps.convert(msg).fix.covariance_enu;
  EXPECT_DOUBLE_EQ(full(0, 1), 0.01);
  EXPECT_DOUBLE_EQ(full(1, 0), 0.01);
  EXPECT_DOUBLE_EQ(full(2, 2), 0.25);

  // Zero variance is passed on as it is (the back-end treats it as unknown, floors the rest).
  msg.position_covariance_type = NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  msg.position_covariance = {0.0, 0, 0, 0, 0.0, 0, 0, 0, 0.0};
  EXPECT_TRUE(gps.convert(msg).fix.covariance_enu.isZero());
}

TEST(GpsAdapter, BadFieldsAreRefusedByName) {
  GpsAdapter gps{backend::GpsConfig{}};
  struct Case {
    const char* field;
    std::function<void(NavSatFix&)> spoil;
  };
  const std::vector<Case> cases = {
      {"latitude", [](NavSatFix& m) { m.latitude = std::nan(""); }},
      {"latitude", [](NavSatFix& m) { m.latitude = 91.0; }},
      {"longitude", [](NavSatFix& m) { m.longitude = 200.0; }},
      {"altitude", [](NavSatFix& m) { m.altitude = std::nan(""); }},
      {"header.stamp", [](NavSatFix& m) { m.header.stamp = ros::Time(); }},
      {"position_covariance_type", [](NavSatFix& m) { m.position_covariance_type = 7; }},
      {"position_covariance[4]",
       [](NavSatFix& m) {
         m.position_covariance_type = NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
         m.position_covariance[4] = -1.0;
       }},
      {"position_covariance[8]",
       [](NavSatFix& m) {
         m.position_covariance_type = NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
         m.position_covariance[8] = std::nan("");
       }},
      {"position_covariance[1]",
       [](NavSatFix& m) {
         m.position_covariance_type = NavSatFix::COVARIANCE_TYPE_KNOWN;
         m.position_covariance = {1, 0.5, 0, 0.2, 1, 0, 0, 0, 1};
       }},
  };
  for (const Case& c : cases) {
    NavSatFix msg = fix(kLat, kLon, kAlt);
    c.spoil(msg);
    const GpsResult result = gps.convert(msg);
    EXPECT_EQ(result.status, GpsStatus::kRefused) << c.field;
    EXPECT_EQ(result.error.rfind(c.field, 0), 0u) << c.field << ": " << result.error;
  }
  EXPECT_FALSE(gps.hasOrigin()) << "a refused fix must not become the origin";
  // Off-diagonal garbage of a DIAGONAL_KNOWN covariance is not used, so not refused.
  NavSatFix msg = fix(kLat, kLon, kAlt);
  msg.position_covariance_type = NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  msg.position_covariance = {1, std::nan(""), 0, 0, 1, 0, 0, 0, 1};
  EXPECT_EQ(gps.convert(msg).status, GpsStatus::kFix);
}

TEST(GpsAdapter, ReceiveTimeReplacesTheStamp) {
  GpsAdapter gps{backend::GpsConfig{}};
  EXPECT_DOUBLE_EQ(gps.convert(fix(kLat, kLon, kAlt, 1000.0), 2000.5).fix.t, 2000.5);
}

}  // namespace
}  // namespace pointwise_lio::ros1
