// Text files of a recording folder.
#include "pointwise_lio/sim/recording_files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pointwise_lio::sim {
namespace {

std::ofstream openFile(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.precision(17);
  return out;
}

/// Shortest text that reads back as the same double.
std::string num(double v) {
  if (v == 0.0) v = 0.0;  // no "-0.0"
  char buffer[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, v);
    if (std::stod(buffer) == v) break;
  }
  // YAML 1.1 (PyYAML, rosparam) reads a float only with a '.': 1e-05 -> 1.0e-05, 2 -> 2.0.
  std::string s(buffer);
  if (s.find_first_of(".ni") != std::string::npos) return s;
  const size_t e = s.find('e');
  return e == std::string::npos ? s + ".0" : s.insert(e, ".0");
}

std::string vec(const Eigen::Vector3d& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

std::string rotationRowMajor(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  std::string s = "[";
  for (int i = 0; i < 9; ++i) {
    double v = R(i / 3, i % 3);
    if (std::abs(v) < 1e-15) v = 0.0;
    s += num(v) + (i < 8 ? ", " : "]");
  }
  return s;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

/// The GPS receiver: topic, rate, noise, outages, the geodetic origin of the world frame, the
/// world's heading in ENU and the antenna lever arm.
void writeGpsMeta(std::ofstream& out, const Recording& rec) {
  const GpsSimConfig& g = rec.config.gps;
  out << "gps:\n  enable: " << (g.enable ? "true" : "false") << "\n";
  if (!g.enable) return;
  out << "  topic: /gps/fix\n  frame: gps_link\n  message_type: sensor_msgs/NavSatFix\n"
      << "  fixes: " << std::max(rec.gps_count, rec.gps.size()) << "\n  rate: " << num(g.rate_hz)
      << "\n  horizontal_noise: " << num(g.horizontal_noise_m)
      << "  # m, white, east and north\n  vertical_noise: " << num(g.vertical_noise_m)
      << "\n  outages: [";
  for (std::size_t i = 0; i < g.outages.size(); ++i) {
    out << (i ? ", " : "") << "[" << num(g.outages[i].first) << ", " << num(g.outages[i].second)
        << "]";
  }
  out << "]  # s after the start, no fixes inside\n  outage_rate: " << num(g.outage_rate_per_s)
      << "\n  outage_duration: " << num(g.outage_duration_s)
      << "\n  origin: {latitude: " << num(g.origin_latitude_deg)
      << ", longitude: " << num(g.origin_longitude_deg)
      << ", altitude: " << num(g.origin_altitude_m) << "}  # WGS84 of the world origin\n"
      << "  yaw_enu_world: " << num(g.yaw_enu_world_rad)
      << "  # rad: p_enu = Rz(yaw_enu_world) p_world\n"
      << "  lever_arm: " << vec(g.lever_arm_imu) << "  # antenna in the IMU frame, m\n";
}

}  // namespace

GroundTruthTumWriter::GroundTruthTumWriter(const std::string& path) : out_(openFile(path)) {}

void GroundTruthTumWriter::add(const GroundTruthPose& g) {
  char line[256];
  const Eigen::Quaterniond q = g.q_world_imu.normalized();
  std::snprintf(line, sizeof(line), "%.9f %.9f %.9f %.9f %.12f %.12f %.12f %.12f\n", g.t,
                g.p_world_imu.x(), g.p_world_imu.y(), g.p_world_imu.z(), q.x(), q.y(), q.z(),
                q.w());
  out_ << line;
}

void GroundTruthTumWriter::close() {
  out_.close();
  if (out_.fail()) throw std::runtime_error("cannot finish writing ground_truth.tum");
}

void writeGroundTruthTum(const std::string& path, const Recording& rec) {
  GroundTruthTumWriter writer(path);
  for (const GroundTruthPose& g : rec.ground_truth) writer.add(g);
  writer.close();
}

void writeMetaYaml(const std::string& path, const Recording& rec, const BagDescription& bag) {
  const SimConfig& c = rec.config;
  const LidarSpec& l = rec.lidar;
  std::ofstream out = openFile(path);
  out << "# Simulated recording (scripts/simulate); docs/SIMULATOR.md explains every entry.\n"
      << "generator: pointwise_lio simulate\n"
      << "scene: " << c.scene << "\ntrajectory: " << c.trajectory << "\nlidar: " << c.lidar
      << "\nseed: " << c.seed << "\nduration: " << num(c.duration_s)
      << "\nstart_time: " << num(c.start_time_s)
      << "\nmoving_start: " << (c.moving_start ? "true" : "false")
      << "\nstatic_start: " << num(c.moving_start ? 0.0 : c.static_start_s)
      << "\nnoise_free: " << (c.noise_free ? "true" : "false") << "\n"
      << "files: {bag: data.bag, ground_truth: ground_truth.tum, odometry_config: "
         "pointwise_lio.yaml}\n"
      << "ground_truth: {frame: imu, world_frame: world, format: \"t x y z qx qy qz qw\", "
         "rate: " << num(c.imu_rate_hz) << ", gravity_world: " << vec(gravityWorld()) << "}\n"
      << "topics:\n  lidar: " << l.lidar_topic << "\n  imu: " << l.imu_topic << "\n"
      << "frames: {lidar: " << l.lidar_frame << ", imu: " << l.imu_frame << "}\n"
      << "cloud:\n  message_type: " << bag.cloud_message_type
      << "\n  layout: " << quoted(bag.cloud_layout) << "\n  time_field: " << bag.time_field
      << "\n  organized: " << (l.organized ? "true" : "false") << "\n  rings: " << l.rings
      << "\n  columns: " << l.columns << "\n  scan_period: " << num(rec.scan_period_s)
      << "\n  scans: " << rec.scan_count << "\n  points: " << rec.point_count
      << "\n  min_range: " << num(l.min_range_m) << "\n  max_range: " << num(l.max_range_m)
      << "\n  range_noise: " << num(c.noise_free ? 0.0 : c.range_noise_m)
      << "\n  dropout_probability: " << num(c.noise_free ? 0.0 : c.dropout_probability) << "\n"
      << "T_imu_lidar:\n  translation: " << vec(rec.p_imu_lidar)
      << "\n  rotation: " << rotationRowMajor(rec.q_imu_lidar)
      << "\n  quaternion_xyzw: [" << num(rec.q_imu_lidar.x()) << ", " << num(rec.q_imu_lidar.y())
      << ", " << num(rec.q_imu_lidar.z()) << ", " << num(rec.q_imu_lidar.w()) << "]"
      << "\nlidar_time_offset: " << num(c.lidar_time_offset_s)
      << "  # LiDAR clock minus IMU clock, s\n"
      << "imu:\n  rate: " << num(c.imu_rate_hz) << "\n  samples: " << std::max(rec.imu_count, rec.imu.size())
      << "\n  accel_unit: " << (c.accel_in_g ? "g" : "m/s^2")
      << "\n  g_per_unit: " << num(kStandardGravity)
      << "\n  gyro_range: " << num(c.gyro_range_rad_s) << "  # rad/s per axis"
      << "\n  accel_range: " << num(c.accel_range_m_s2) << "  # m/s^2 per axis"
      << "\n  gyro_noise: " << num(c.noise_free ? 0.0 : c.gyro_noise_rad_s)
      << "\n  accel_noise: " << num(c.noise_free ? 0.0 : c.accel_noise_m_s2)
      << "\n  gyro_bias_walk: " << num(c.noise_free ? 0.0 : c.gyro_bias_walk)
      << "\n  accel_bias_walk: " << num(c.noise_free ? 0.0 : c.accel_bias_walk)
      << "\n  gyro_bias_initial: " << vec(rec.gyro_bias_initial)
      << "\n  accel_bias_initial: " << vec(rec.accel_bias_initial)
      << "\n  time_jitter: " << num(c.imu_time_jitter_s)
      << "\n  dropout_probability: " << num(c.imu_dropout_probability) << "\n"
      << "bag: {compression: " << bag.compression << ", size_mb: " << num(bag.bag_size_mb)
      << "}\n"
      << "generation_time: {simulate_s: " << num(rec.generation_time_s)
      << ", write_bag_s: " << num(bag.write_time_s) << "}\n";
  writeGpsMeta(out, rec);
}

void writeOdometryYaml(const std::string& path, const Recording& rec, const BagDescription& bag) {
  const SimConfig& c = rec.config;
  // The estimator needs non-zero noise even for noise-free recordings.
  auto noise = [&](double v, double floor) { return num(std::max(c.noise_free ? 0.0 : v, floor)); };
  std::ofstream out = openFile(path);
  out << "# pointwise_lio parameters for this simulated recording (scripts/simulate).\n"
      << "imu_topic: " << rec.lidar.imu_topic << "\nlidar_topic: " << rec.lidar.lidar_topic
      << "\nimu:\n  accel_unit: " << quoted(c.accel_in_g ? "g" : "m/s^2")
      << "\n  gyro_range: " << num(c.gyro_range_rad_s)
      << "\n  accel_range: " << num(c.accel_range_m_s2)
      << "\n  gyro_noise: " << noise(c.gyro_noise_rad_s, 1e-3)
      << "\n  accel_noise: " << noise(c.accel_noise_m_s2, 1e-2)
      << "\n  gyro_bias_walk: " << noise(c.gyro_bias_walk, 1e-6)
      << "\n  accel_bias_walk: " << noise(c.accel_bias_walk, 1e-5)
      << "\n  gravity: " << num(-gravityWorld().z())
      << "\nlidar:\n  extrinsic_translation: " << vec(rec.p_imu_lidar)
      << "\n  extrinsic_rotation: " << rotationRowMajor(rec.q_imu_lidar)
      << "\n  time_offset: " << num(-c.lidar_time_offset_s)
      << "\n  min_range: " << num(rec.lidar.min_range_m)
      << "\n  max_range: " << num(rec.lidar.max_range_m)
      << "\ncloud:\n  scan_period: " << num(rec.scan_period_s);
  if (bag.time_field == "none") {
    out << "\n  time_field: none\n  lidar_kind: spinning";
  }
  if (c.gps.enable) {  // the back-end's GPS factor needs the antenna position
    out << "\nbackend:\n  gps:\n    lever_arm: " << vec(c.gps.lever_arm_imu);
  }
  out << "\n";
}

}  // namespace pointwise_lio::sim
