// Livox CustomMsg types: traits equal genmsg's, serialization round-trips, a rosbag written
// with them reads back, and a ShapeShifter instantiates them by datatype. No master needed.
#include "pointwise_lio/ros/livox_custom_msg.hpp"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <topic_tools/shape_shifter.h>

#include <boost/shared_array.hpp>
#include <cstdio>
#include <string>

namespace pointwise_lio::ros1 {
namespace {

template <class Msg>
Msg makeMessage(int n) {
  Msg msg;
  msg.header.seq = 7;
  msg.header.stamp = ros::Time(1000, 250);
  msg.header.frame_id = "livox_frame";
  msg.timebase = 1000000000250ULL;
  msg.lidar_id = 3;
  msg.rsvd = {{1, 2, 3}};
  for (int i = 0; i < n; ++i) {
    typename Msg::Point p;
    p.offset_time = static_cast<std::uint32_t>(i * 4167);
    p.x = 1.5f * i;
    p.y = -0.25f * i;
    p.z = 0.125f;
    p.reflectivity = static_cast<std::uint8_t>(i % 256);
    p.tag = 0x10;
    p.line = static_cast<std::uint8_t>(i % 6);
    msg.points.push_back(p);
  }
  msg.point_num = static_cast<std::uint32_t>(n);
  return msg;
}

template <class Msg>
void expectEqual(const Msg& a, const Msg& b) {
  EXPECT_EQ(a.header.seq, b.header.seq);
  EXPECT_EQ(a.header.stamp, b.header.stamp);
  EXPECT_EQ(a.header.frame_id, b.header.frame_id);
  EXPECT_EQ(a.timebase, b.timebase);
  EXPECT_EQ(a.point_num, b.point_num);
  EXPECT_EQ(a.lidar_id, b.lidar_id);
  EXPECT_EQ(a.rsvd, b.rsvd);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].offset_time, b.points[i].offset_time);
    EXPECT_EQ(a.points[i].x, b.points[i].x);
    EXPECT_EQ(a.points[i].y, b.points[i].y);
    EXPECT_EQ(a.points[i].z, b.points[i].z);
    EXPECT_EQ(a.points[i].reflectivity, b.points[i].reflectivity);
    EXPECT_EQ(a.points[i].tag, b.points[i].tag);
    EXPECT_EQ(a.points[i].line, b.points[i].line);
  }
}

TEST(LivoxCustomMsg, TraitsMatchGenmsg) {
  namespace mt = ros::message_traits;
  // Computed with genmsg.gentools.compute_md5 on the drivers' .msg definitions.
  EXPECT_STREQ(mt::md5sum<livox1::CustomMsg>(), "e4d6829bdfe657cb6c21a746c86b21a6");
  EXPECT_STREQ(mt::md5sum<livox2::CustomMsg>(), "e4d6829bdfe657cb6c21a746c86b21a6");
  EXPECT_STREQ(mt::md5sum<livox1::CustomPoint>(), "109a3cc548bb1f96626be89a5008bd6d");
  EXPECT_STREQ(mt::datatype<livox1::CustomMsg>(), "livox_ros_driver/CustomMsg");
  EXPECT_STREQ(mt::datatype<livox2::CustomMsg>(), "livox_ros_driver2/CustomMsg");
  EXPECT_STREQ(mt::datatype<livox2::CustomPoint>(), "livox_ros_driver2/CustomPoint");
  const std::string def = mt::definition<livox2::CustomMsg>();
  EXPECT_NE(def.find("MSG: livox_ros_driver2/CustomPoint\n"), std::string::npos);
  EXPECT_NE(def.find("MSG: std_msgs/Header\n"), std::string::npos);
  EXPECT_TRUE(mt::hasHeader<livox1::CustomMsg>());
}

TEST(LivoxCustomMsg, SerializedLayoutIsTheWireFormat) {
  const auto msg = makeMessage<livox1::CustomMsg>(2);
  const std::uint32_t header_len = ros::serialization::serializationLength(msg.header);
  // header + timebase 8 + point_num 4 + lidar_id 1 + rsvd 3 + array length 4 + 19 per point.
  EXPECT_EQ(ros::serialization::serializationLength(msg), header_len + 8 + 4 + 1 + 3 + 4 + 2 * 19);
}

TEST(LivoxCustomMsg, SerializationRoundTrips) {
  const auto msg = makeMessage<livox2::CustomMsg>(100);
  const std::uint32_t len = ros::serialization::serializationLength(msg);
  boost::shared_array<std::uint8_t> buffer(new std::uint8_t[len]);
  ros::serialization::OStream out(buffer.get(), len);
  ros::serialization::serialize(out, msg);
  EXPECT_EQ(out.getLength(), 0u);
  livox2::CustomMsg back;
  ros::serialization::IStream in(buffer.get(), len);
  ros::serialization::deserialize(in, back);
  expectEqual(msg, back);
}

TEST(LivoxCustomMsg, BagWriteReadAndShapeShifter) {
  const std::string path = ::testing::TempDir() + "pwlio_livox_custom_msg_test.bag";
  const auto msg1 = makeMessage<livox1::CustomMsg>(50);
  const auto msg2 = makeMessage<livox2::CustomMsg>(60);
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/livox1", ros::Time(1000, 0), msg1);
    bag.write("/livox2", ros::Time(1000, 1), msg2);
  }
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  int seen = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    if (m.getTopic() == "/livox1") {
      EXPECT_EQ(m.getDataType(), "livox_ros_driver/CustomMsg");
      EXPECT_EQ(m.getMD5Sum(), "e4d6829bdfe657cb6c21a746c86b21a6");
      auto back = m.instantiate<livox1::CustomMsg>();
      ASSERT_TRUE(back);
      expectEqual(msg1, *back);
      // rosbag matches on the MD5 only, which both drivers share: either type reads it.
      EXPECT_TRUE(m.instantiate<livox2::CustomMsg>());
    } else {
      // As a node would receive it: a ShapeShifter, then instantiate<> by datatype.
      auto shifter = m.instantiate<topic_tools::ShapeShifter>();
      ASSERT_TRUE(shifter);
      EXPECT_EQ(shifter->getDataType(), "livox_ros_driver2/CustomMsg");
      auto back = shifter->instantiate<livox2::CustomMsg>();
      ASSERT_TRUE(back);
      expectEqual(msg2, *back);
      // ShapeShifter also checks the datatype: a node must pick the type by getDataType().
      EXPECT_THROW(shifter->instantiate<livox1::CustomMsg>(), topic_tools::ShapeShifterException);
    }
    ++seen;
  }
  EXPECT_EQ(seen, 2);
  bag.close();
  std::remove(path.c_str());
}

}  // namespace
}  // namespace pointwise_lio::ros1
