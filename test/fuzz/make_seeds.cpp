// Writes the seed corpus: one small, valid input per sensor layout the adapter supports (so the
// fuzzer starts from accepted messages and mutates them), for fuzz_cloud and fuzz_livox.
//   make_seeds <corpus dir>   (writes <dir>/cloud/*.bin and <dir>/livox/*.bin)
// The config seeds are the shipped config/*.yaml files, copied by scripts/fuzz --seeds.
#include <cstdio>
#include <fstream>
#include <string>

#include "../unit/ros/cloud_builder.hpp"
#include "cloud_format.hpp"
#include "livox_format.hpp"
#include "pointwise_lio/ros/livox_custom_msg.hpp"

namespace {

namespace fz = pointwise_lio::fuzz;
namespace rt = pointwise_lio::ros1::test;
namespace r1 = pointwise_lio::ros1;
using PF = sensor_msgs::PointField;

constexpr double kStamp = 1700000000.0;

void writeFile(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  std::printf("%s (%zu B)\n", path.c_str(), bytes.size());
}

// Values per field, in field order, from a synthetic sweep point.
using ValueFn = std::vector<double> (*)(const rt::SweepPoint&);

struct Layout {
  std::string name;
  std::vector<rt::FieldSpec> fields;
  std::uint32_t step;
  ValueFn values;
  unsigned setup = 0;
  std::uint32_t height = 1;
  bool big_endian = false;
  std::uint32_t row_padding = 0;
  bool shape_shifter = false;
};

std::vector<Layout> layouts() {
  return {
      {"ouster_os1",  // ouster_ros: x y z pad intensity t(u32 ns) reflectivity ring ambient range
       {{"x", PF::FLOAT32, 0}, {"y", PF::FLOAT32, 4}, {"z", PF::FLOAT32, 8},
        {"intensity", PF::FLOAT32, 16}, {"t", PF::UINT32, 20}, {"reflectivity", PF::UINT16, 24},
        {"ring", PF::UINT16, 26}, {"ambient", PF::UINT16, 28}, {"range", PF::UINT32, 32}},
       48,
       [](const rt::SweepPoint& s) {
         return std::vector<double>{s.p.x(), s.p.y(), s.p.z(), 100, s.t_rel * 1e9, 50,
                                    double(s.ring), 10, s.p.norm() * 1000};
       },
       0, 4},
      {"velodyne_xyzirt",  // velodyne_pointcloud: x y z intensity ring(u16) time(f32 s)
       {{"x", PF::FLOAT32, 0}, {"y", PF::FLOAT32, 4}, {"z", PF::FLOAT32, 8},
        {"intensity", PF::FLOAT32, 12}, {"ring", PF::UINT16, 16}, {"time", PF::FLOAT32, 18}},
       22,
       [](const rt::SweepPoint& s) {
         return std::vector<double>{s.p.x(), s.p.y(), s.p.z(), 20, double(s.ring), s.t_rel};
       }},
      {"velodyne_xyzi_no_time",  // older drivers: azimuth fallback
       {{"x", PF::FLOAT32, 0}, {"y", PF::FLOAT32, 4}, {"z", PF::FLOAT32, 8},
        {"intensity", PF::FLOAT32, 12}},
       16, [](const rt::SweepPoint& s) {
         return std::vector<double>{s.p.x(), s.p.y(), s.p.z(), 20};
       },
       4},
      {"livox2_pointcloud2",  // livox_ros_driver2 xfer_format 0: timestamp f64 ns absolute
       {{"x", PF::FLOAT32, 0}, {"y", PF::FLOAT32, 4}, {"z", PF::FLOAT32, 8},
        {"intensity", PF::FLOAT32, 12}, {"tag", PF::UINT8, 16}, {"line", PF::UINT8, 17},
        {"timestamp", PF::FLOAT64, 18}},
       26,
       [](const rt::SweepPoint& s) {
         return std::vector<double>{s.p.x(), s.p.y(), s.p.z(), 30, 0, double(s.ring % 6),
                                    (kStamp + s.t_rel) * 1e9};
       },
       3},
      {"hesai_absolute_s",  // hesai: timestamp f64 s absolute, ring u16
       {{"x", PF::FLOAT32, 0}, {"y", PF::FLOAT32, 4}, {"z", PF::FLOAT32, 8},
        {"intensity", PF::FLOAT32, 12}, {"timestamp", PF::FLOAT64, 16}, {"ring", PF::UINT16, 24}},
       26,
       [](const rt::SweepPoint& s) {
         return std::vector<double>{s.p.x(), s.p.y(), s.p.z(), 5, kStamp + s.t_rel,
                                    double(s.ring)};
       },
       5},
      {"big_endian_padded_rows",
       {{"x", PF::FLOAT32, 0}, {"y", PF::FLOAT32, 4}, {"z", PF::FLOAT32, 8},
        {"t", PF::FLOAT64, 12}},
       20, [](const rt::SweepPoint& s) {
         return std::vector<double>{s.p.x(), s.p.y(), s.p.z(), s.t_rel * 1e3};
       },
       7, 2, true, 12},
      {"float64_xyz_int_time_shape_shifter",
       {{"x", PF::FLOAT64, 0}, {"y", PF::FLOAT64, 8}, {"z", PF::FLOAT64, 16},
        {"time_stamp", PF::INT32, 24}, {"channel", PF::UINT8, 28}},
       32,
       [](const rt::SweepPoint& s) {
         return std::vector<double>{s.p.x(), s.p.y(), s.p.z(), s.t_rel * 1e6, double(s.ring)};
       },
       2, 1, false, 0, true},
  };
}

void writeClouds(const std::string& dir) {
  const auto sweep = rt::makeSweep(4, 12, 0.1);
  for (const auto& l : layouts()) {
    std::vector<rt::PointValues> values;
    for (const auto& s : sweep) values.push_back(l.values(s));
    fz::CloudInput input;
    input.msg = rt::CloudBuilder(l.fields, l.step)
                    .build(values, kStamp, l.height, l.big_endian, l.row_padding);
    input.setup = l.setup;
    input.via_shape_shifter = l.shape_shifter;
    writeFile(dir + "/cloud/" + l.name + ".bin", fz::encodeCloud(input));
  }
}

template <class Msg>
Msg livoxMsg(int n, std::uint64_t timebase_ns) {
  Msg msg;
  msg.header.stamp.fromSec(kStamp);
  msg.header.frame_id = "livox_frame";
  msg.timebase = timebase_ns;
  msg.point_num = static_cast<std::uint32_t>(n);
  for (int i = 0; i < n; ++i) {
    typename Msg::Point p;
    p.offset_time = static_cast<std::uint32_t>(i * 100000);  // 0.1 ms apart
    p.x = 5.0f + 0.01f * i;
    p.y = (i % 7 == 0) ? 0.0f : -2.0f + 0.1f * i;
    p.z = (i % 7 == 0) ? 0.0f : 0.5f;
    if (i % 7 == 0) p.x = 0.0f;  // "no return"
    p.reflectivity = static_cast<std::uint8_t>(i * 9);
    p.tag = 0x10;
    p.line = static_cast<std::uint8_t>(i % 6);
    msg.points.push_back(p);
  }
  return msg;
}

void writeLivox(const std::string& dir) {
  const std::uint64_t tb = static_cast<std::uint64_t>(kStamp * 1e9);
  writeFile(dir + "/livox/v1_raw.bin", fz::encodeLivox(livoxMsg<r1::livox1::CustomMsg>(24, tb), 0));
  writeFile(dir + "/livox/v1_shape_shifter.bin",
            fz::encodeLivox(livoxMsg<r1::livox1::CustomMsg>(24, tb), 32 | (3 << 1)));
  writeFile(dir + "/livox/v2_raw.bin", fz::encodeLivox(livoxMsg<r1::livox2::CustomMsg>(24, tb), 1));
  writeFile(dir + "/livox/v2_shape_shifter_override.bin",
            fz::encodeLivox(livoxMsg<r1::livox2::CustomMsg>(24, tb), 1 | 16 | 32 | (5 << 1)));
  writeFile(dir + "/livox/v2_timebase_zero.bin",
            fz::encodeLivox(livoxMsg<r1::livox2::CustomMsg>(8, 0), 1 | (1 << 1)));
  auto mismatch = livoxMsg<r1::livox2::CustomMsg>(8, tb);
  mismatch.point_num = 100;
  writeFile(dir + "/livox/v2_point_num_mismatch.bin", fz::encodeLivox(mismatch, 1 | 32));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds <corpus dir>\n");
    return 2;
  }
  writeClouds(argv[1]);
  writeLivox(argv[1]);
  return 0;
}
