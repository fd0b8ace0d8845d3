// Livox CustomMsg that parse but disagree with themselves (docs/ROBUSTNESS.md #30, #31): a
// point_num other than the number of points, a timebase seconds away from the header stamp.
// Both are warned, naming the values, and the points are used.
#include <gtest/gtest.h>
#include <ros/serialization.h>

#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/livox_custom_msg.hpp"

namespace pointwise_lio::ros1 {
namespace {

livox2::CustomMsg sweep(int n, double stamp_s) {
  livox2::CustomMsg msg;
  msg.header.stamp.fromSec(stamp_s);
  msg.header.frame_id = "livox_frame";
  msg.timebase = static_cast<std::uint64_t>(stamp_s * 1e9);
  msg.point_num = static_cast<std::uint32_t>(n);
  for (int i = 0; i < n; ++i) {
    livox2::CustomMsg::Point p;
    p.offset_time = static_cast<std::uint32_t>(i * 100000);  // 0.1 ms apart
    p.x = 10.0f;
    p.y = 0.01f * i - 2.0f;
    p.z = 1.0f;
    msg.points.push_back(p);
  }
  return msg;
}

CloudResult convert(const livox2::CustomMsg& msg) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(msg));
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, msg);
  CloudAdapter adapter(CloudInputConfig{});
  return adapter.convertLivox(bytes.data(), bytes.size(), "livox_ros_driver2/CustomMsg");
}

bool hasWarning(const CloudResult& r, const std::string& text) {
  for (const std::string& w : r.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

// #30: the points on the wire count, the declared number is only reported.
TEST(LivoxWarnings, PointNumDifferingFromThePointsIsWarnedAndThePointsUsed) {
  livox2::CustomMsg msg = sweep(400, 1000.0);
  msg.point_num = 420;
  const CloudResult r = convert(msg);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.points_in, 400u);
  EXPECT_EQ(r.scan.points.size(), 400u);
  EXPECT_TRUE(hasWarning(r, "point_num 420 differs from its 400 points"))
      << (r.warnings.empty() ? "no warning" : r.warnings.front());
  const CloudResult same = convert(sweep(400, 1000.0));
  EXPECT_TRUE(same.warnings.empty()) << same.warnings.front();
}

// #31: the point times follow the timebase (the driver's clock for the points); the offset from
// the header stamp is warned with its size, within a second it is not.
TEST(LivoxWarnings, TimebaseSecondsAwayFromTheHeaderIsWarned) {
  livox2::CustomMsg msg = sweep(400, 1000.0);
  msg.timebase = static_cast<std::uint64_t>(1003.5 * 1e9);
  const CloudResult r = convert(msg);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(hasWarning(r, "Livox timebase is 3.5")) << (r.warnings.empty() ? "none" : r.warnings.front());
  EXPECT_TRUE(hasWarning(r, "s away from the header stamp"));
  ASSERT_EQ(r.scan.points.size(), 400u);
  EXPECT_NEAR(r.scan.points.front().t, 1003.5, 1e-6);
  EXPECT_NEAR(r.scan.points.back().t, 1003.5 + 399 * 1e-4, 1e-6);

  msg.timebase = static_cast<std::uint64_t>(1000.4 * 1e9);  // 0.4 s: a lag, not a clock problem
  EXPECT_TRUE(convert(msg).warnings.empty());
}

}  // namespace
}  // namespace pointwise_lio::ros1
