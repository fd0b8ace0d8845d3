// libFuzzer harness: Livox CustomMsg bytes (livox_ros_driver and livox_ros_driver2) ->
// CloudAdapter, either as raw bytes (convertLivox) or through a topic_tools::ShapeShifter of the
// driver's datatype, as the node subscribes. When the adapter's own parser accepts the bytes,
// roscpp's deserializer of the same bytes must give the same points (differential check).
#include <ros/serialization.h>
#include <topic_tools/shape_shifter.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "fuzz_check.hpp"
#include "livox_format.hpp"
#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/livox_custom_msg.hpp"

namespace {

namespace fz = pointwise_lio::fuzz;
namespace r1 = pointwise_lio::ros1;

template <class Msg>
topic_tools::ShapeShifter toShapeShifter(const std::uint8_t* bytes, std::size_t size) {
  Msg prototype;
  topic_tools::ShapeShifter shifter;
  shifter.morph(ros::message_traits::md5sum(prototype), ros::message_traits::datatype(prototype),
                ros::message_traits::definition(prototype), "");
  ros::serialization::IStream in(const_cast<std::uint8_t*>(bytes),
                                 static_cast<std::uint32_t>(size));
  shifter.read(in);
  return shifter;
}

// The adapter's bounded parser accepted the bytes: roscpp's plain IStream must read the same
// message from them (and, since the count was checked, cannot over-allocate).
template <class Msg>
void compareWithRoscpp(const std::uint8_t* bytes, std::size_t size, const Msg& parsed) {
  Msg msg;
  ros::serialization::IStream in(const_cast<std::uint8_t*>(bytes),
                                 static_cast<std::uint32_t>(size));
  ros::serialization::deserialize(in, msg);
  bool same = msg.points.size() == parsed.points.size() && msg.timebase == parsed.timebase &&
              msg.point_num == parsed.point_num && msg.header.frame_id == parsed.header.frame_id &&
              msg.header.stamp == parsed.header.stamp && in.getLength() == 0;
  for (std::size_t i = 0; same && i < msg.points.size(); ++i) {
    const auto& a = msg.points[i];
    const auto& b = parsed.points[i];
    same = a.offset_time == b.offset_time && std::memcmp(&a.x, &b.x, 4) == 0 &&
           std::memcmp(&a.y, &b.y, 4) == 0 && std::memcmp(&a.z, &b.z, 4) == 0 &&
           a.reflectivity == b.reflectivity && a.tag == b.tag && a.line == b.line;
  }
  if (!same) {
    std::fprintf(stderr, "livox parser and roscpp disagree on %zu bytes\n", size);
    std::abort();
  }
}

template <class Msg>
void run(const fz::LivoxInput& input) {
  const fz::AdapterSetup setup = fz::adapterSetup(input.setup);
  r1::CloudAdapter adapter(setup.cloud, setup.min_range_m, setup.max_range_m);
  const std::string datatype = ros::message_traits::datatype<Msg>();
  Msg parsed;
  const bool parses = r1::parseCustomMsg(input.bytes, input.size, parsed).empty();
  if (parses) compareWithRoscpp<Msg>(input.bytes, input.size, parsed);
  const double override_s = input.stamp_override ? parsed.header.stamp.toSec() + 0.05
                                                 : std::numeric_limits<double>::quiet_NaN();
  r1::CloudResult result;
  // A 0-byte message is not fed to a ShapeShifter: ShapeShifter::read() then calls
  // memcpy(nullptr, ..., 0) in ROS's own header (topic_tools/shape_shifter.h), upstream UB that
  // UBSan reports before our code runs (docs/SANITIZERS.md, "Known upstream reports").
  if (input.via_shape_shifter && input.size > 0) {
    result = adapter.convert(toShapeShifter<Msg>(input.bytes, input.size), override_s);
    r1::CloudAdapter direct(setup.cloud, setup.min_range_m, setup.max_range_m);
    fz::checkSame(result, direct.convertLivox(input.bytes, input.size, datatype, override_s));
  } else {
    result = adapter.convertLivox(input.bytes, input.size, datatype, override_s);
  }
  fz::checkResult(result, setup);
  if (result.ok != parses && parses) {
    // Parsed but refused: only allowed when no valid point remains.
    if (result.error.find("points") == std::string::npos) fz::fail("parsed but refused", result);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fz::LivoxInput input = fz::decodeLivox(data, size);
  if (input.driver2) {
    run<r1::livox2::CustomMsg>(input);
  } else {
    run<r1::livox1::CustomMsg>(input);
  }
  return 0;
}
