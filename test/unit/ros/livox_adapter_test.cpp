// Livox CustomMsg (v1 and v2) through the adapter: raw bytes, a ShapeShifter on one topic
// carrying either type, and PointCloud2 through the same ShapeShifter path.
#include <gtest/gtest.h>
#include <ros/serialization.h>
#include <topic_tools/shape_shifter.h>

#include "cloud_builder.hpp"
#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/livox_custom_msg.hpp"

namespace pointwise_lio::ros1 {
namespace {

template <class Msg>
Msg makeLivox(int n, double stamp) {
  Msg msg;
  msg.header.stamp.fromSec(stamp);
  msg.header.frame_id = "livox_frame";
  msg.timebase = static_cast<std::uint64_t>(stamp * 1e9);
  msg.point_num = n;
  for (int i = 0; i < n; ++i) {
    typename Msg::Point p;
    p.offset_time = static_cast<std::uint32_t>(i * 100000);  // 0.1 ms apart
    p.x = 12.0f;
    p.y = 0.02f * i - 5.0f;
    p.z = i % 7 == 0 ? 0.0f : 1.5f;
    if (i % 7 == 0) p.x = p.y = 0.0f;  // Livox reports "no return" as (0, 0, 0)
    p.reflectivity = static_cast<std::uint8_t>(i % 200);
    p.line = static_cast<std::uint8_t>(i % 6);
    msg.points.push_back(p);
  }
  return msg;
}

template <class Msg>
topic_tools::ShapeShifter toShapeShifter(const Msg& msg) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(msg));
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, msg);
  topic_tools::ShapeShifter shifter;
  shifter.morph(ros::message_traits::md5sum(msg), ros::message_traits::datatype(msg),
                ros::message_traits::definition(msg), "");
  ros::serialization::IStream in(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  shifter.read(in);
  return shifter;
}

template <class Msg>
void expectLivoxScan(const CloudResult& r, const Msg& msg) {
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.points_in, msg.points.size());
  EXPECT_EQ(r.dropped_invalid, (msg.points.size() + 6) / 7);
  ASSERT_EQ(r.scan.points.size(), msg.points.size() - r.dropped_invalid);
  const double timebase = 1e-9 * msg.timebase;
  std::size_t k = 0;
  for (std::size_t i = 0; i < msg.points.size(); ++i) {
    if (i % 7 == 0) continue;
    const auto& p = r.scan.points[k++];
    EXPECT_NEAR(p.t, timebase + 1e-9 * msg.points[i].offset_time, 1e-6);
    EXPECT_FLOAT_EQ(p.p_lidar.y(), msg.points[i].y);
    EXPECT_FLOAT_EQ(p.intensity, msg.points[i].reflectivity);
  }
  EXPECT_EQ(r.decision.unit, "ns");
  EXPECT_TRUE(r.decision.absolute);
}

TEST(LivoxAdapter, BothDriverVersionsOnOneTopicViaShapeShifter) {
  CloudAdapter adapter(CloudInputConfig{}, 0.5, 150.0);
  const auto v1 = makeLivox<livox1::CustomMsg>(1000, 1700000000.0);
  const auto v2 = makeLivox<livox2::CustomMsg>(1000, 1700000000.1);
  const CloudResult r1 = adapter.convert(toShapeShifter(v1));
  expectLivoxScan(r1, v1);
  EXPECT_EQ(r1.decision.layout, "livox_ros_driver/CustomMsg");
  EXPECT_TRUE(r1.decision_changed);
  const CloudResult r2 = adapter.convert(toShapeShifter(v2));
  expectLivoxScan(r2, v2);
  EXPECT_EQ(r2.decision.layout, "livox_ros_driver2/CustomMsg");
  EXPECT_TRUE(r2.decision_changed);  // the driver changed: log again
}

TEST(LivoxAdapter, PointCloud2ThroughShapeShifter) {
  test::CloudBuilder b({{"x", 7, 0}, {"y", 7, 4}, {"z", 7, 8}, {"t", 6, 12}}, 16);
  std::vector<test::PointValues> values;
  for (int i = 0; i < 100; ++i) values.push_back({5.0, 0.1 * i, 0.0, i * 1e6});
  const auto cloud = b.build(values, 50.0);
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(toShapeShifter(cloud));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.scan.points.size(), 100u);
  EXPECT_NEAR(r.scan.points[99].t, 50.099, 1e-6);
}

// Fuzzing finding F2: no buffer, or less than the fixed header, is "truncated" before the
// stream is touched (UBSan reported an offset applied to a null pointer).
TEST(LivoxAdapter, NullOrShortBufferIsTruncated) {
  livox2::CustomMsg msg;
  EXPECT_EQ(parseCustomMsg(nullptr, 0, msg), "Livox CustomMsg truncated (0 B)");
  EXPECT_EQ(parseCustomMsg(nullptr, 64, msg), "Livox CustomMsg truncated (0 B)");
  const std::vector<std::uint8_t> bytes(35, 0);  // one byte short of the fixed part
  EXPECT_EQ(parseCustomMsg(bytes.data(), bytes.size(), msg), "Livox CustomMsg truncated (35 B)");
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convertLivox(nullptr, 0);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "Livox CustomMsg truncated (0 B)");
}

TEST(LivoxAdapter, OtherTypesAreRefusedByName) {
  std_msgs::Header header;
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(toShapeShifter(header));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("unsupported message type 'std_msgs/Header'"), std::string::npos);
}

TEST(LivoxAdapter, ReceiveTimeOverrideShiftsAllPoints) {
  const auto v2 = makeLivox<livox2::CustomMsg>(50, 1700000000.0);
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(v2));
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, v2);
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convertLivox(bytes.data(), bytes.size(),
                                             "livox_ros_driver2/CustomMsg", 1700000005.0);
  ASSERT_TRUE(r.ok);
  EXPECT_DOUBLE_EQ(r.scan.stamp, 1700000005.0);
  EXPECT_NEAR(r.scan.points.front().t, 1700000005.0 + 1e-4, 1e-6);  // point 1 (point 0 is zero)

  CloudInputConfig end;
  end.stamp = "end";  // arrival time marks the end of the accumulation
  CloudAdapter end_adapter(end);
  const CloudResult e = end_adapter.convertLivox(bytes.data(), bytes.size(),
                                                 "livox_ros_driver2/CustomMsg", 1700000005.0);
  ASSERT_TRUE(e.ok);
  // The last slot (point 49, a zero return) ends at the stamp; points 48 and 1 are before it.
  EXPECT_NEAR(e.scan.points.back().t, 1700000005.0 - 1e-4, 1e-6);
  EXPECT_NEAR(e.scan.points.front().t, 1700000005.0 - 48 * 1e-4, 1e-6);
}

}  // namespace
}  // namespace pointwise_lio::ros1
