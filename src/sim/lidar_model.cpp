// Firing patterns and driver conventions of the simulated LiDARs.
// Rotating models sweep clockwise seen from above, starting behind the sensor (azimuth pi at
// the scan start); each ray's azimuth follows its own firing time.
#include "pointwise_lio/sim/lidar_model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace pointwise_lio::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

Eigen::Vector3d direction(double azimuth, double elevation) {
  return Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                         std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
}

/// Rotating pattern: ring r fires at column * column_period + firing_offset[r].
std::vector<LidarRay> rotatingPattern(const LidarSpec& spec, const std::vector<double>& elevation,
                                      const std::vector<double>& firing_offset_s,
                                      const std::vector<int>& ring_of_laser) {
  std::vector<LidarRay> rays;
  rays.reserve(static_cast<size_t>(spec.columns) * elevation.size());
  const double column_period = spec.scan_period_s / spec.columns;
  for (int c = 0; c < spec.columns; ++c) {
    for (size_t laser = 0; laser < elevation.size(); ++laser) {
      LidarRay ray;
      ray.time_in_scan_s = c * column_period + firing_offset_s[laser];
      const double azimuth = kPi - 2.0 * kPi * ray.time_in_scan_s / spec.scan_period_s;
      ray.direction_lidar = direction(azimuth, elevation[laser]);
      ray.ring = static_cast<std::uint16_t>(ring_of_laser[laser]);
      ray.column = static_cast<std::uint32_t>(c);
      rays.push_back(ray);
    }
  }
  return rays;
}

void ouster(LidarSpec& s, std::vector<LidarRay>& pattern, int rings, int columns) {
  if (columns == 0) columns = 1024;
  if (columns != 512 && columns != 1024 && columns != 2048) {
    throw std::invalid_argument("columns: Ouster supports 512, 1024 or 2048");
  }
  s.family = "ouster";
  s.rings = rings;
  s.columns = columns;
  s.organized = true;
  s.min_range_m = 0.5;
  s.max_range_m = 120.0;
  s.lidar_topic = "/os_cloud_node/points";
  s.imu_topic = "/os_cloud_node/imu";
  s.lidar_frame = "os_lidar";
  s.imu_frame = "os_imu";
  // Ouster geometry: lidar frame = sensor frame turned 180 deg about z, 36.18 mm up; IMU at
  // (6.253, -11.775, 7.645) mm in the sensor frame.
  s.R_imu_lidar = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.p_imu_lidar = Eigen::Vector3d(-0.006253, 0.011775, 0.036180 - 0.007645);
  const double half_fov = (rings == 128 ? 22.5 : 16.6) * kDeg;
  std::vector<double> el(rings), offset(rings, 0.0);
  std::vector<int> ring(rings);
  for (int r = 0; r < rings; ++r) {
    el[r] = half_fov - 2.0 * half_fov * r / (rings - 1);  // row 0 at the top
    ring[r] = r;
  }
  pattern = rotatingPattern(s, el, offset, ring);
}

void velodyne(LidarSpec& s, std::vector<LidarRay>& pattern) {
  s.family = "velodyne";
  s.rings = 16;
  s.columns = 1808;  // 55.296 us firing cycles in 0.1 s: ~0.2 deg azimuth step
  s.min_range_m = 0.4;
  s.max_range_m = 100.0;
  s.lidar_topic = "/velodyne_points";
  s.imu_topic = "/vectornav/IMU";
  s.lidar_frame = "velodyne";
  s.imu_frame = "vectornav";
  s.p_imu_lidar = Eigen::Vector3d(-0.05, 0.0, 0.12);
  std::vector<double> el(16), offset(16);
  std::vector<int> ring(16);
  for (int laser = 0; laser < 16; ++laser) {  // interleaved firing order -15, 1, -13, 3, ...
    const int deg = laser % 2 == 0 ? -15 + laser : laser;
    el[laser] = deg * kDeg;
    ring[laser] = (deg + 15) / 2;  // velodyne_pointcloud: ring 0 is the lowest beam
    offset[laser] = laser * 2.304e-6;
  }
  pattern = rotatingPattern(s, el, offset, ring);
}

void hesai(LidarSpec& s, std::vector<LidarRay>& pattern) {
  s.family = "hesai";
  s.rings = 32;
  s.columns = 2000;  // 0.18 deg at 10 Hz, 50 us per firing block
  s.min_range_m = 0.3;
  s.max_range_m = 120.0;
  s.lidar_topic = "/hesai/pandar";
  s.imu_topic = "/hesai/imu";
  s.lidar_frame = "hesai_lidar";
  s.imu_frame = "hesai_imu";
  s.p_imu_lidar = Eigen::Vector3d(0.02, -0.01, 0.08);
  std::vector<double> el(32), offset(32);
  std::vector<int> ring(32);
  for (int c = 0; c < 32; ++c) {
    el[c] = (15 - c) * kDeg;  // channel 0 at +15 deg
    ring[c] = c;
    offset[c] = c * 1.512e-6;
  }
  pattern = rotatingPattern(s, el, offset, ring);
}

void livox(LidarSpec& s, bool avia) {
  s.family = "livox";
  s.repetitive = false;
  s.rings = avia ? 6 : 4;
  s.columns = avia ? 24000 : 20000;  // points per 0.1 s frame
  s.min_range_m = avia ? 1.0 : 0.2;
  s.max_range_m = avia ? 200.0 : 40.0;
  s.lidar_topic = "/livox/lidar";
  s.imu_topic = "/livox/imu";
  s.lidar_frame = "livox_frame";
  s.imu_frame = "livox_frame";  // livox_ros_driver2 stamps both with livox_frame
  // Built-in IMU positions from the Livox user manuals, as the LiDAR origin in the IMU frame.
  s.p_imu_lidar = avia ? Eigen::Vector3d(0.04165, 0.02326, -0.0284)
                       : Eigen::Vector3d(-0.011, -0.02329, 0.04412);
}

}  // namespace

std::vector<std::string> lidarNames() {
  return {"ouster_os1_64", "ouster_os1_128", "velodyne_vlp16",
          "livox_avia",    "livox_mid360",   "hesai_xt32"};
}

LidarModel::LidarModel(const std::string& name, int columns) {
  spec_.name = name;
  if (name == "ouster_os1_64" || name == "ouster_os1_128") {
    ouster(spec_, fixed_pattern_, name == "ouster_os1_64" ? 64 : 128, columns);
  } else if (name == "velodyne_vlp16") {
    velodyne(spec_, fixed_pattern_);
  } else if (name == "hesai_xt32") {
    hesai(spec_, fixed_pattern_);
  } else if (name == "livox_avia" || name == "livox_mid360") {
    livox(spec_, name == "livox_avia");
    points_per_scan_ = spec_.columns;
  } else {
    throw std::invalid_argument("lidar: unknown name '" + name +
                                "' (ouster_os1_64, ouster_os1_128, velodyne_vlp16, livox_avia, "
                                "livox_mid360, hesai_xt32)");
  }
  if (columns != 0 && spec_.family != "ouster") {
    throw std::invalid_argument("columns: only Ouster models take a column count");
  }
}

void LidarModel::scanRays(std::int64_t index, std::vector<LidarRay>& rays) const {
  if (spec_.repetitive) {
    rays = fixed_pattern_;
  } else {
    livoxRays(index, rays);
  }
}

/// Non-repetitive patterns from the absolute point index: the Avia's rosette (two
/// counter-rotating prisms) and the Mid-360's spiral with an incommensurate nodding beam.
void LidarModel::livoxRays(std::int64_t index, std::vector<LidarRay>& rays) const {
  const bool avia = spec_.rings == 6;
  const int n = points_per_scan_;
  const double dt = spec_.scan_period_s / n;
  rays.resize(n);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(index * n + i) * dt;  // s since the first frame
    const int line = i % spec_.rings;
    LidarRay& ray = rays[i];
    ray.time_in_scan_s = i * dt;
    ray.ring = static_cast<std::uint16_t>(line);
    ray.column = static_cast<std::uint32_t>(i);
    if (avia) {
      const double a = 2.0 * kPi * 1220.7 * t, b = 2.0 * kPi * 1530.3 * t + 0.9 * line;
      const double ux = 0.5 * (std::cos(a) + std::cos(b));
      const double uy = 0.5 * (std::sin(a) - std::sin(b));
      const double line_offset = (line - 2.5) * 0.4 * kDeg;
      ray.direction_lidar = direction(35.2 * kDeg * ux, 38.6 * kDeg * uy + line_offset);
    } else {
      const double azimuth = 2.0 * kPi * (93.7 * t + 0.25 * line);
      const double nod = std::sin(2.0 * kPi * 1117.3 * t + 1.3 * line);
      const double elevation = (22.5 + 29.5 * nod) * kDeg;
      ray.direction_lidar = direction(azimuth, elevation);
    }
  }
}

}  // namespace pointwise_lio::sim
