// Cloud adapter throughput: PointCloud2 (ouster_ros layout, 128 x 1024 with per-point time) and
// Livox CustomMsg bytes (24k points) -> core::Scan. Prints ms per message and Mpoints/s.
//   bench_cloud_adapter [repetitions]
#include <ros/serialization.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/livox_custom_msg.hpp"

namespace {

using pointwise_lio::ros1::CloudAdapter;
using pointwise_lio::ros1::CloudInputConfig;

sensor_msgs::PointCloud2 ousterCloud(int rings, int columns) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp.fromSec(1000.0);
  msg.height = rings;
  msg.width = columns;
  msg.point_step = 32;
  msg.row_step = 32 * columns;
  const char* names[] = {"x", "y", "z", "intensity", "t"};
  const std::uint32_t offsets[] = {0, 4, 8, 12, 16};
  for (int i = 0; i < 5; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = offsets[i];
    f.datatype = i < 4 ? sensor_msgs::PointField::FLOAT32 : sensor_msgs::PointField::UINT32;
    f.count = 1;
    msg.fields.push_back(f);
  }
  msg.data.resize(msg.row_step * rings);
  for (int r = 0; r < rings; ++r) {
    for (int c = 0; c < columns; ++c) {
      std::uint8_t* p = msg.data.data() + r * msg.row_step + c * 32;
      const double a = -2 * M_PI * c / columns, e = (r - rings / 2) * 0.005;
      const float xyz[4] = {static_cast<float>(10 * std::cos(a)),
                            static_cast<float>(10 * std::sin(a)), static_cast<float>(10 * e),
                            50.0f};
      const std::uint32_t t = static_cast<std::uint32_t>(1e8 * c / columns);
      std::memcpy(p, xyz, 16);
      std::memcpy(p + 16, &t, 4);
    }
  }
  return msg;
}

std::vector<std::uint8_t> livoxBytes(int n) {
  pointwise_lio::ros1::livox2::CustomMsg msg;
  msg.header.stamp.fromSec(1000.0);
  msg.timebase = 1000000000000ULL;
  for (int i = 0; i < n; ++i) {
    pointwise_lio::ros1::livox2::CustomPoint p;
    p.offset_time = i * 4000;
    p.x = 20.0f;
    p.y = std::sin(0.1f * i);
    p.z = std::cos(0.13f * i);
    msg.points.push_back(p);
  }
  msg.point_num = n;
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(msg));
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, msg);
  return bytes;
}

template <class F>
void report(const char* name, int repetitions, std::size_t points, F&& convert) {
  const auto start = std::chrono::steady_clock::now();
  std::size_t kept = 0;
  for (int i = 0; i < repetitions; ++i) kept += convert().scan.points.size();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%-36s %8zu points  %7.2f ms/message  %6.1f Mpoints/s  (kept %zu)\n", name, points,
              1e3 * s / repetitions, 1e-6 * points * repetitions / s, kept / repetitions);
}

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 50;
  CloudAdapter adapter(CloudInputConfig{}, 0.5, 150.0);
  const auto ouster = ousterCloud(128, 1024);
  report("PointCloud2 ouster 128x1024 (t ns)", repetitions, 128 * 1024,
         [&] { return adapter.convert(ouster); });
  CloudInputConfig no_time;
  no_time.time_field = "none";
  CloudAdapter azimuth(no_time, 0.5, 150.0);
  report("PointCloud2 128x1024, azimuth times", repetitions, 128 * 1024,
         [&] { return azimuth.convert(ouster); });
  const auto livox = livoxBytes(24000);
  CloudAdapter livox_adapter(CloudInputConfig{}, 0.5, 150.0);
  report("Livox CustomMsg bytes", repetitions, 24000,
         [&] { return livox_adapter.convertLivox(livox.data(), livox.size()); });
  return 0;
}
