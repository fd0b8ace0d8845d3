// libFuzzer harness: sensor_msgs/PointCloud2 -> CloudAdapter. The input bytes become a cloud
// with arbitrary fields, datatypes, offsets, steps, sizes, endianness and data (cloud_format.hpp),
// converted with one of eight adapter setups, directly or as serialized bytes through a
// topic_tools::ShapeShifter (as the node receives it), optionally truncated.
#include <ros/serialization.h>
#include <topic_tools/shape_shifter.h>

#include <cstdint>
#include <limits>

#include "cloud_format.hpp"
#include "fuzz_check.hpp"
#include "pointwise_lio/ros/cloud_adapter.hpp"

namespace {

using pointwise_lio::ros1::CloudAdapter;
using pointwise_lio::ros1::CloudResult;

topic_tools::ShapeShifter toShapeShifter(const sensor_msgs::PointCloud2& msg, bool truncate,
                                         std::uint32_t truncate_to) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(msg));
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, msg);
  // At least 1 byte: ShapeShifter::read() of 0 bytes is memcpy(nullptr, ..., 0) in ROS's own
  // header, upstream UB (docs/SANITIZERS.md, "Known upstream reports").
  if (truncate) bytes.resize(1 + truncate_to % bytes.size());
  topic_tools::ShapeShifter shifter;
  shifter.morph(ros::message_traits::md5sum(msg), ros::message_traits::datatype(msg),
                ros::message_traits::definition(msg), "");
  ros::serialization::IStream in(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  shifter.read(in);
  return shifter;
}

}  // namespace

namespace fz = pointwise_lio::fuzz;

static void fuzzOne(const std::uint8_t* data, std::size_t size) {
  fz::CloudInput input = fz::decodeCloud(data, size);
  const fz::AdapterSetup setup = fz::adapterSetup(input.setup);
  CloudAdapter adapter(setup.cloud, setup.min_range_m, setup.max_range_m);
  const double header_s = input.msg.header.stamp.toSec();
  const double override_s =
      input.stamp_override ? header_s + 0.25 : std::numeric_limits<double>::quiet_NaN();
  CloudResult first;
  if (input.via_shape_shifter) {
    first = adapter.convert(toShapeShifter(input.msg, input.truncate, input.truncate_to),
                            override_s);
    if (!input.truncate) {
      CloudAdapter direct(setup.cloud, setup.min_range_m, setup.max_range_m);
      fz::checkSame(first, direct.convert(input.msg, override_s));
    }
  } else {
    first = adapter.convert(input.msg, override_s);
  }
  fz::checkResult(first, setup);
  if (first.ok && !first.decision_changed) fz::fail("first accepted cloud not logged", first);
  // The next sweep of the same driver: the cached time interpretation is reused.
  auto& stamp = input.msg.header.stamp;
  if (stamp.sec < std::numeric_limits<std::uint32_t>::max()) ++stamp.sec;
  fz::checkResult(adapter.convert(input.msg, override_s), setup);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    fuzzOne(data, size);
  } catch (const std::exception&) {
    // The adapter must not throw (the node would die in its callback). F1 (fixed: a
    // width x height x point_step product that wrapped around passed the size check and
    // reserve() threw) is in the corpus; --skip-known is kept for future open findings.
    if (!fz::skipKnown()) throw;
  }
  return 0;
}
