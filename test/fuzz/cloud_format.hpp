// Byte layout of a fuzz_cloud input (decode) and its inverse (encode, for the seed corpus):
//   u8  flags: bits 0-2 adapter setup, bit 3 through a ShapeShifter, bit 4 truncate the
//       serialized bytes, bit 5 receive-time stamp override, bit 6 is_bigendian,
//       bit 7 data sized exactly row_step x height (the input's data bytes repeated)
//   u32 stamp sec, u32 stamp nsec, u32 height, u32 width, u32 point_step, u32 row_step
//   u8  field count (mod 12), then per field: u8 name (bit 7: one of kNames[low bits],
//       else a raw name of (low bits mod 16) bytes), u32 offset, u8 datatype, u32 count
//   u32 truncation length (bit 4), then the point data bytes (the rest)
#pragma once

#include <sensor_msgs/PointCloud2.h>

#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input.hpp"

namespace pointwise_lio::fuzz {

struct CloudInput {
  sensor_msgs::PointCloud2 msg;
  unsigned setup = 0;
  bool via_shape_shifter = false;
  bool truncate = false;
  std::uint32_t truncate_to = 0;
  bool stamp_override = false;
};

inline const std::vector<std::string>& fieldNames() {
  static const std::vector<std::string> names = {
      "x",     "y",       "z",      "intensity", "reflectivity", "t",           "time",
      "ring",  "line",    "channel", "timestamp", "offset_time", "time_stamp", "i",
      "range", "ambient", "tag",    "laser_id"};
  return names;
}

constexpr std::size_t kMaxExactDataBytes = 1 << 15;  // cap on the "exact size" data mode (speed)

inline CloudInput decodeCloud(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  CloudInput c;
  auto& m = c.msg;
  const auto flags = in.next<std::uint8_t>();
  c.setup = flags & 7u;
  c.via_shape_shifter = flags & 8u;
  c.truncate = flags & 16u;
  c.stamp_override = flags & 32u;
  m.is_bigendian = (flags & 64u) != 0;
  const bool exact = flags & 128u;
  m.header.stamp.sec = in.next<std::uint32_t>();
  m.header.stamp.nsec = in.next<std::uint32_t>() % 1000000000u;
  m.header.frame_id = "lidar";
  m.height = in.next<std::uint32_t>();
  m.width = in.next<std::uint32_t>();
  m.point_step = in.next<std::uint32_t>();
  m.row_step = in.next<std::uint32_t>();
  const unsigned n_fields = in.next<std::uint8_t>() % 12u;
  for (unsigned i = 0; i < n_fields; ++i) {
    sensor_msgs::PointField f;
    const auto name = in.next<std::uint8_t>();
    f.name = (name & 128u) ? fieldNames()[(name & 127u) % fieldNames().size()]
                           : in.text(name % 16u);
    f.offset = in.next<std::uint32_t>();
    f.datatype = in.next<std::uint8_t>();
    f.count = in.next<std::uint32_t>();
    m.fields.push_back(f);
  }
  c.truncate_to = in.next<std::uint32_t>();
  m.data = in.rest();
  const std::uint64_t want = static_cast<std::uint64_t>(m.row_step) * m.height;
  if (exact && !m.data.empty() && want <= kMaxExactDataBytes) {
    std::vector<std::uint8_t> sized(want);
    for (std::size_t i = 0; i < sized.size(); ++i) sized[i] = m.data[i % m.data.size()];
    m.data.swap(sized);
  }
  return c;
}

/// Inverse of decodeCloud for well-formed seeds (known field names, data given in full).
inline std::vector<std::uint8_t> encodeCloud(const CloudInput& c) {
  ByteWriter out;
  const auto& m = c.msg;
  out.put<std::uint8_t>((c.setup & 7u) | (c.via_shape_shifter ? 8u : 0u) |
                        (c.truncate ? 16u : 0u) | (c.stamp_override ? 32u : 0u) |
                        (m.is_bigendian ? 64u : 0u));
  out.put<std::uint32_t>(m.header.stamp.sec);
  out.put<std::uint32_t>(m.header.stamp.nsec);
  out.put<std::uint32_t>(m.height);
  out.put<std::uint32_t>(m.width);
  out.put<std::uint32_t>(m.point_step);
  out.put<std::uint32_t>(m.row_step);
  out.put<std::uint8_t>(static_cast<std::uint8_t>(m.fields.size()));
  for (const auto& f : m.fields) {
    std::size_t k = 0;
    while (k < fieldNames().size() && fieldNames()[k] != f.name) ++k;
    if (k < fieldNames().size()) {
      out.put<std::uint8_t>(static_cast<std::uint8_t>(128u | k));
    } else {
      out.put<std::uint8_t>(static_cast<std::uint8_t>(f.name.size() % 16u));
      out.text(f.name.substr(0, f.name.size() % 16u));
    }
    out.put<std::uint32_t>(f.offset);
    out.put<std::uint8_t>(f.datatype);
    out.put<std::uint32_t>(f.count);
  }
  out.put<std::uint32_t>(c.truncate_to);
  out.raw(m.data);
  return out.bytes;
}

}  // namespace pointwise_lio::fuzz
