// Text files of a recording folder.
#include "pointwise_lio/sim/recording_files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "recording_truth.hpp"
#include "yaml_text.hpp"

namespace pointwise_lio::sim {
namespace {

using detail::list;
using detail::matrixRowMajor;
using detail::num;
using detail::quaternionXyzw;
using detail::vec;

std::ofstream openFile(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.precision(17);
  return out;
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
      << "# `given:` and pointwise_lio.yaml hold what a user knows; `truth:` what really was.\n"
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
         "rate: " << num(c.imu_rate_hz) << ", gravity_world: " << vec(gravityWorld())
      << ", note: \"the IMU frame (the body turned by truth/imu/mount); vibration left out\"}\n"
      << "topics:\n  lidar: " << l.lidar_topic << "\n  imu: " << l.imu_topic << "\n"
      << "frames: {lidar: " << l.lidar_frame << ", imu: " << l.imu_frame << "}\n"
      << "cloud:\n  message_type: " << bag.cloud_message_type
      << "\n  layout: " << quoted(bag.cloud_layout) << "\n  time_field: " << bag.time_field
      << "\n  organized: " << (l.organized ? "true" : "false") << "\n  rings: " << l.rings
      << "\n  columns: " << l.columns << "\n  scan_period: " << num(rec.scan_period_s)
      << "\n  scans: " << rec.scan_count << "\n  points: " << rec.point_count
      << "\n  min_range: " << num(l.min_range_m) << "\n  max_range: " << num(l.max_range_m)
      << "\nimu:\n  rate: " << num(c.imu_rate_hz)
      << "\n  samples: " << std::max(rec.imu_count, rec.imu.size())
      << "\n  accel_unit: " << (c.accel_in_g ? "g" : "m/s^2")
      << "\n  g_per_unit: " << num(kStandardGravity)
      << "\n  gyro_range: " << num(c.gyro_range_rad_s) << "  # rad/s per axis (datasheet)"
      << "\n  accel_range: " << num(c.accel_range_m_s2) << "  # m/s^2 per axis (datasheet)"
      << "\n  time_jitter: " << num(c.imu_time_jitter_s)
      << "\n  dropout_probability: " << num(c.imu_dropout_probability) << "\n"
      << "given:  # what the user is told (pointwise_lio.yaml)\n  T_imu_lidar:\n"
      << "    translation: " << vec(rec.p_imu_lidar_nominal)
      << "\n    rotation: " << matrixRowMajor(rec.q_imu_lidar_nominal.toRotationMatrix())
      << "\n    quaternion_xyzw: " << quaternionXyzw(rec.q_imu_lidar_nominal) << "\n";
  detail::writeTruthYaml(out, rec);
  out << "bag: {compression: " << bag.compression << ", size_mb: " << num(bag.bag_size_mb)
      << "}\n"
      << "generation_time: {simulate_s: " << num(rec.generation_time_s)
      << ", write_bag_s: " << num(bag.write_time_s) << "}\n";
  writeGpsMeta(out, rec);
}

void writeOdometryYaml(const std::string& path, const Recording& rec, const BagDescription& bag) {
  const SimConfig& c = rec.config;
  // Only what a user of the real sensors knows: topics, the driver's accel unit, datasheet
  // ranges, the NOMINAL extrinsic and the range limits. No noise, bias, time offset or true
  // extrinsic (meta.yaml truth:).
  std::ofstream out = openFile(path);
  out << "# pointwise_lio parameters for this simulated recording (scripts/simulate): what a\n"
      << "# user knows (topics, units, datasheet ranges, the nominal extrinsic). Load it after\n"
      << "# the sensor's own config, which supplies the rest. meta.yaml has what really was.\n"
      << "imu_topic: " << rec.lidar.imu_topic << "\nlidar_topic: " << rec.lidar.lidar_topic
      << "\nimu:\n  accel_unit: " << quoted(c.accel_in_g ? "g" : "m/s^2")
      << "\n  gyro_range: " << num(c.gyro_range_rad_s)
      << "\n  accel_range: " << num(c.accel_range_m_s2)
      << "\nlidar:\n  extrinsic_translation: " << vec(rec.p_imu_lidar_nominal)
      << "\n  extrinsic_rotation: " << matrixRowMajor(rec.q_imu_lidar_nominal.toRotationMatrix())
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
