// Header-only ROS 1 message types for the Livox drivers' point cloud message, wire-compatible
// with livox_ros_driver/CustomMsg and livox_ros_driver2/CustomMsg, without depending on any
// Livox package. Both drivers use the same layout:
//   CustomMsg   = std_msgs/Header header, uint64 timebase (ns), uint32 point_num,
//                 uint8 lidar_id, uint8[3] rsvd, CustomPoint[] points
//   CustomPoint = uint32 offset_time (ns after timebase), float32 x, y, z,
//                 uint8 reflectivity, uint8 tag, uint8 line
// The MD5 sums are those genmsg computes for these definitions (both packages give the same
// sum: genmsg hashes nested types by their own MD5, not by their package name), so rosbag can
// write them and a topic_tools::ShapeShifter can instantiate them by datatype.
//
// The Serializer below is the one definition of the wire layout: the simulator's bag writer
// writes with it, and parseCustomMsg() (bounds-checked, for the node's and the runner's untrusted
// bytes) reads with it.
//
// Usage:
//   pointwise_lio::ros1::livox2::CustomMsg msg;      // "livox_ros_driver2/CustomMsg"
//   bag.write("/livox/lidar", stamp, msg);
//   std::string error = pointwise_lio::ros1::parseCustomMsg(bytes, size, msg);  // "" when ok
#pragma once

#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <std_msgs/Header.h>

#include <boost/array.hpp>
#include <boost/shared_ptr.hpp>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace pointwise_lio::ros1 {

/// Tag types naming the ROS package a message type belongs to.
struct LivoxDriver1Package {
  static constexpr const char* kName = "livox_ros_driver";
};
struct LivoxDriver2Package {
  static constexpr const char* kName = "livox_ros_driver2";
};

template <class Package>
struct LivoxCustomPoint {
  std::uint32_t offset_time = 0;  ///< ns after CustomMsg::timebase
  float x = 0.0f;                 ///< m
  float y = 0.0f;                 ///< m
  float z = 0.0f;                 ///< m
  std::uint8_t reflectivity = 0;  ///< 0..255
  std::uint8_t tag = 0;           ///< Livox return/noise tag
  std::uint8_t line = 0;          ///< laser (line) number
};

template <class Package>
struct LivoxCustomMsg {
  using Point = LivoxCustomPoint<Package>;
  std_msgs::Header header;
  std::uint64_t timebase = 0;     ///< ns, time of the first point
  std::uint32_t point_num = 0;    ///< number of points
  std::uint8_t lidar_id = 0;
  boost::array<std::uint8_t, 3> rsvd = {{0, 0, 0}};
  std::vector<Point> points;

  using Ptr = boost::shared_ptr<LivoxCustomMsg>;
  using ConstPtr = boost::shared_ptr<const LivoxCustomMsg>;
};

namespace livox1 {
using CustomPoint = LivoxCustomPoint<LivoxDriver1Package>;
using CustomMsg = LivoxCustomMsg<LivoxDriver1Package>;
}  // namespace livox1

namespace livox2 {
using CustomPoint = LivoxCustomPoint<LivoxDriver2Package>;
using CustomMsg = LivoxCustomMsg<LivoxDriver2Package>;
}  // namespace livox2

namespace livox_detail {

inline const char* customPointText() {
  return "# One Livox return.\n"
         "uint32 offset_time      # ns after the message's timebase\n"
         "float32 x               # m\n"
         "float32 y               # m\n"
         "float32 z               # m\n"
         "uint8 reflectivity      # 0..255\n"
         "uint8 tag               # Livox tag\n"
         "uint8 line              # laser number\n";
}

inline const char* customMsgText() {
  return "# Livox point cloud message.\n"
         "Header header             # ROS standard message header\n"
         "uint64 timebase           # ns, time of the first point\n"
         "uint32 point_num          # number of points\n"
         "uint8  lidar_id           # LiDAR device id\n"
         "uint8[3]  rsvd            # reserved\n"
         "CustomPoint[] points      # the points\n";
}

/// The full text genmsg would write for a message with its nested definitions appended.
inline std::string nestedSection(const std::string& type, const std::string& text) {
  return "\n================================================================================\n"
         "MSG: " +
         type + "\n" + text;
}

}  // namespace livox_detail
}  // namespace pointwise_lio::ros1

namespace ros {
namespace message_traits {

template <class P>
struct IsFixedSize<pointwise_lio::ros1::LivoxCustomPoint<P>> : TrueType {};
template <class P>
struct IsMessage<pointwise_lio::ros1::LivoxCustomPoint<P>> : TrueType {};
template <class P>
struct IsMessage<pointwise_lio::ros1::LivoxCustomMsg<P>> : TrueType {};
template <class P>
struct HasHeader<pointwise_lio::ros1::LivoxCustomMsg<P>> : TrueType {};

template <class P>
struct MD5Sum<pointwise_lio::ros1::LivoxCustomPoint<P>> {
  static const char* value() { return "109a3cc548bb1f96626be89a5008bd6d"; }
  static const char* value(const pointwise_lio::ros1::LivoxCustomPoint<P>&) { return value(); }
  static const std::uint64_t static_value1 = 0x109a3cc548bb1f96ULL;
  static const std::uint64_t static_value2 = 0x626be89a5008bd6dULL;
};

template <class P>
struct MD5Sum<pointwise_lio::ros1::LivoxCustomMsg<P>> {
  static const char* value() { return "e4d6829bdfe657cb6c21a746c86b21a6"; }
  static const char* value(const pointwise_lio::ros1::LivoxCustomMsg<P>&) { return value(); }
  static const std::uint64_t static_value1 = 0xe4d6829bdfe657cbULL;
  static const std::uint64_t static_value2 = 0x6c21a746c86b21a6ULL;
};

template <class P>
struct DataType<pointwise_lio::ros1::LivoxCustomPoint<P>> {
  static const char* value() {
    static const std::string name = std::string(P::kName) + "/CustomPoint";
    return name.c_str();
  }
  static const char* value(const pointwise_lio::ros1::LivoxCustomPoint<P>&) { return value(); }
};

template <class P>
struct DataType<pointwise_lio::ros1::LivoxCustomMsg<P>> {
  static const char* value() {
    static const std::string name = std::string(P::kName) + "/CustomMsg";
    return name.c_str();
  }
  static const char* value(const pointwise_lio::ros1::LivoxCustomMsg<P>&) { return value(); }
};

template <class P>
struct Definition<pointwise_lio::ros1::LivoxCustomPoint<P>> {
  static const char* value() { return pointwise_lio::ros1::livox_detail::customPointText(); }
  static const char* value(const pointwise_lio::ros1::LivoxCustomPoint<P>&) { return value(); }
};

template <class P>
struct Definition<pointwise_lio::ros1::LivoxCustomMsg<P>> {
  static const char* value() {
    namespace d = pointwise_lio::ros1::livox_detail;
    static const std::string text =
        std::string(d::customMsgText()) +
        d::nestedSection("std_msgs/Header", Definition<std_msgs::Header>::value()) +
        d::nestedSection(std::string(P::kName) + "/CustomPoint", d::customPointText());
    return text.c_str();
  }
  static const char* value(const pointwise_lio::ros1::LivoxCustomMsg<P>&) { return value(); }
};

}  // namespace message_traits

namespace serialization {

template <class P>
struct Serializer<pointwise_lio::ros1::LivoxCustomPoint<P>> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.offset_time);
    stream.next(m.x);
    stream.next(m.y);
    stream.next(m.z);
    stream.next(m.reflectivity);
    stream.next(m.tag);
    stream.next(m.line);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

template <class P>
struct Serializer<pointwise_lio::ros1::LivoxCustomMsg<P>> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.timebase);
    stream.next(m.point_num);
    stream.next(m.lidar_id);
    stream.next(m.rsvd);
    stream.next(m.points);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

}  // namespace serialization
}  // namespace ros

namespace pointwise_lio::ros1 {
namespace livox_detail {

constexpr std::uint32_t kCustomPointBytes = 19;  ///< serialized size of one CustomPoint

/// The input stream parseCustomMsg() reads with. ros::serialization resizes a vector to the
/// count it reads before reading the elements, so a corrupt count would allocate up to 4e9
/// points; this stream refuses a count the remaining bytes cannot hold, and a frame_id longer
/// than the data, with a message naming the field. Everything else is read by the Serializer.
struct BoundedIStream : ros::serialization::IStream {
  BoundedIStream(const std::uint8_t* data, std::uint32_t size)
      : IStream(const_cast<std::uint8_t*>(data), size) {}  // read only
  template <class T>
  void next(T& value) {
    IStream::next(value);
  }
  void next(std_msgs::Header& header) {
    IStream::next(header.seq);
    IStream::next(header.stamp);
    std::uint32_t length = 0;
    IStream::next(length);
    if (length > getLength()) {
      throw std::length_error("Livox CustomMsg frame_id length " + std::to_string(length) +
                              " exceeds the data (" + std::to_string(getLength()) + " B left)");
    }
    header.frame_id.assign(reinterpret_cast<const char*>(advance(length)), length);
  }
  template <class P>
  void next(std::vector<LivoxCustomPoint<P>>& points) {
    std::uint32_t count = 0;
    IStream::next(count);
    if (getLength() / kCustomPointBytes < count) {
      throw std::length_error("Livox CustomMsg declares " + std::to_string(count) +
                              " points but holds only " +
                              std::to_string(getLength() / kCustomPointBytes));
    }
    points.resize(count);
    for (auto& point : points) IStream::next(point);
  }
};

}  // namespace livox_detail

/// Reads serialized CustomMsg bytes (either driver: same layout) into `msg`. Returns "" or what
/// is wrong: truncated, a count or frame_id length the data cannot hold, trailing bytes. Never
/// throws and never allocates more than the data can fill.
template <class P>
std::string parseCustomMsg(const std::uint8_t* data, std::size_t size, LivoxCustomMsg<P>& msg) {
  msg = LivoxCustomMsg<P>();
  // Below the fixed part (header seq, stamp, frame_id length; timebase, point_num, lidar_id,
  // rsvd, points length) or no buffer at all: truncated, before the stream touches `data`.
  constexpr std::size_t kFixedBytes = 4 + 8 + 4 + 8 + 4 + 1 + 3 + 4;
  if (data == nullptr || size < kFixedBytes) {
    return "Livox CustomMsg truncated (" + std::to_string(data == nullptr ? 0 : size) + " B)";
  }
  if (size > std::numeric_limits<std::uint32_t>::max()) return "Livox CustomMsg over 4 GiB";
  livox_detail::BoundedIStream stream(data, static_cast<std::uint32_t>(size));
  try {
    ros::serialization::deserialize(stream, msg);
  } catch (const ros::serialization::StreamOverrunException&) {
    return "Livox CustomMsg truncated (" + std::to_string(size) + " B)";
  } catch (const std::exception& error) {
    return error.what();
  }
  if (stream.getLength() != 0) {
    return "Livox CustomMsg has " + std::to_string(stream.getLength()) +
           " trailing bytes: not the CustomMsg layout";
  }
  return "";
}

}  // namespace pointwise_lio::ros1
