// ROS-free simulator entry point: a recording (IMU samples, LiDAR scans with per-point times,
// exact ground truth) for a named scene, trajectory and LiDAR model. The bag writer
// (scripts/simulate) turns a Recording into the message layouts real drivers publish.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pointwise_lio/core/types.hpp"
#include "pointwise_lio/sim/lidar_model.hpp"
#include "pointwise_lio/sim/sensor_errors.hpp"

namespace pointwise_lio::sim {

/// Optional GPS receiver: fixes of the antenna in WGS84, with white noise and outages.
/// Frames: p_enu = Rz(yaw_enu_world) p_world; the world origin is at the geodetic origin.
struct GpsSimConfig {
  bool enable = false;
  double rate_hz = 5.0;                  ///< fixes per second (0.1..50)
  double horizontal_noise_m = 0.5;       ///< white noise std of east and north, m
  double vertical_noise_m = 1.0;         ///< white noise std of up, m
  /// [start, end] in s after the recording start: no fixes inside.
  std::vector<std::pair<double, double>> outages;
  double outage_rate_per_s = 0.0;        ///< random outages start with this rate (1/s)
  double outage_duration_s = 10.0;       ///< length of each random outage, s
  double origin_latitude_deg = 47.3977;  ///< geodetic position of the world origin
  double origin_longitude_deg = 8.5456;
  double origin_altitude_m = 488.0;      ///< ellipsoidal height, m
  /// Heading of the world frame in ENU (rad, about up): the back-end must estimate it.
  double yaw_enu_world_rad = 0.6;
  /// Antenna position in the IMU frame, m.
  Eigen::Vector3d lever_arm_imu = Eigen::Vector3d(0.0, 0.0, 0.4);
};

/// One GPS fix (NavSatFix-like): time on the IMU clock, WGS84 position, ENU covariance.
struct GpsSample {
  double t = 0.0;                        ///< s, absolute (IMU clock)
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;               ///< ellipsoidal height
  Eigen::Matrix3d covariance_enu = Eigen::Matrix3d::Identity();  ///< m^2, diagonal
  Eigen::Vector3d p_enu_true = Eigen::Vector3d::Zero();  ///< antenna without noise (for tests)
};

/// A recording's configuration. The defaults are realistic (at least as hard as a real robot):
/// an IMU preset per platform (vibration, scale, misalignment, drift), LiDAR field
/// imperfections, a nominal extrinsic 0.5 deg / 1 cm off the true one and LiDAR stamps 3 ms late.
/// setIdeal() gives the old quiet, perfectly calibrated recording; noise_free exact measurements.
struct SimConfig {
  std::string scene = "campus";          ///< campus | warehouse | corridor | park
  std::string trajectory = "handheld";   ///< handheld | legged | drone | aggressive | loop |
                                         ///< long_loop | long_open
  std::string lidar = "ouster_os1_64";   ///< ouster_os1_64 | ouster_os1_128 | velodyne_vlp16 |
                                         ///< livox_avia | livox_mid360 | hesai_xt32
  double duration_s = 20.0;
  std::uint64_t seed = 1;
  bool moving_start = false;             ///< default: a static start of static_start_s
  double static_start_s = 1.0;
  // IMU
  double imu_rate_hz = 200.0;
  double gyro_range_rad_s = 35.0;        ///< per-channel clipping (saturation), datasheet
  double accel_range_m_s2 = 78.4532;
  bool accel_in_g = false;               ///< Livox built-in IMUs report in g
  /// The IMU's error model: a preset (imuPresetNames(); "auto" = defaultImuPreset(trajectory)),
  /// unless imu_model is set (then it is used as it is).
  std::string imu_preset = "auto";
  std::optional<ImuErrorModel> imu_model;
  /// Orientation of the IMU on the body: a name (imuMountNames()) or "roll,pitch,yaw" in deg.
  /// The trajectory moves the body; the IMU frame (and so the ground truth) is turned by it.
  std::string imu_mount = "none";
  double imu_time_jitter_s = 0.0;
  double imu_dropout_probability = 0.0;
  /// Exact measurements: no IMU error of any kind, no LiDAR noise, beam or range error,
  /// dropout, clutter or vegetation scatter. The calibration given to the user (nominal
  /// extrinsic, unknown time offset) and the movers stay as configured.
  bool noise_free = false;
  // LiDAR
  bool lidar_enabled = true;             ///< false: IMU and ground truth only (fast, for tests)
  LidarErrorModel lidar_errors;          ///< field imperfections of the LiDAR
  int lidar_columns = 0;                 ///< Ouster: 512 | 1024 | 2048 (0: 1024)
  /// true: T_imu_lidar follows from the LiDAR model's default placement on the body (LidarSpec)
  /// and the IMU mount; false: the p_imu_lidar / q_imu_lidar below (the true extrinsic).
  bool use_model_extrinsic = true;
  /// T_imu_lidar (maps LiDAR-frame points into the IMU frame).
  Eigen::Vector3d p_imu_lidar = Eigen::Vector3d(0.0, 0.0, 0.05);
  Eigen::Quaterniond q_imu_lidar = Eigen::Quaterniond::Identity();
  /// The nominal extrinsic handed to the user is the true one turned by this angle about an
  /// axis and shifted by this distance along a direction both drawn per seed.
  double extrinsic_rotation_error_deg = 0.5;
  double extrinsic_translation_error_m = 0.01;
  double lidar_time_offset_s = 0.003;    ///< LiDAR clock minus IMU clock (the user is not told)
  double start_time_s = 1000.0;          ///< absolute time of the first sample
  GpsSimConfig gps;                      ///< optional GPS fixes
};

/// The old simulator: quiet IMU (imu_preset quiet), perfect calibration, no clutter, vegetation
/// scatter or movers, no time offset; range noise and dropouts as before. Keeps the rest.
void setIdeal(SimConfig& config);

/// The IMU model a configuration asks for (imu_model, or the preset, resolved by trajectory)
/// and the preset's name ("custom" for an explicit imu_model).
ImuErrorModel resolveImuModel(const SimConfig& config, std::string* preset_name = nullptr);

struct GroundTruthPose {
  double t = 0.0;
  Eigen::Quaterniond q_world_imu = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();
};

/// Where a simulated return came from (ScanChannels::source; truth, not in the bag).
enum class PointSource : std::uint8_t {
  kSurface = 0,     ///< a static surface
  kVegetation = 1,  ///< scattered inside a tree crown or bush
  kMover = 2,       ///< a pedestrian, car or forklift
  kClutter = 3,     ///< near clutter (dust, rain), not on any surface
  kOutlier = 4,     ///< far outlier beyond the surface (multipath)
};

/// Per-point driver fields of one scan, parallel to Scan::points.
struct ScanChannels {
  double start_time = 0.0;             ///< s, scan start on the LiDAR clock (= Scan::stamp)
  std::vector<std::uint16_t> ring;     ///< beam / line
  std::vector<std::uint32_t> column;   ///< firing index (organised clouds: the column)
  std::vector<std::uint8_t> reflectivity;
  std::vector<PointSource> source;     ///< truth: what the ray hit
};

struct Recording {
  SimConfig config;
  std::vector<core::ImuSample> imu;      ///< in m/s^2 unless config.accel_in_g (then in g)
  std::vector<core::Scan> scans;         ///< per-point absolute times on the LiDAR clock
  std::vector<GroundTruthPose> ground_truth;  ///< IMU frame in the world frame, IMU rate
  double scan_period_s = 0.1;
  std::vector<ScanChannels> channels;    ///< parallel to scans
  std::vector<GpsSample> gps;            ///< fixes in time order (config.gps.enable)
  LidarSpec lidar;                       ///< model, topics, frames, ranges
  /// The TRUE T_imu_lidar (used to simulate; includes the IMU mount).
  Eigen::Vector3d p_imu_lidar = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_imu_lidar = Eigen::Quaterniond::Identity();
  /// The NOMINAL T_imu_lidar: what the user is given (pointwise_lio.yaml).
  Eigen::Vector3d p_imu_lidar_nominal = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_imu_lidar_nominal = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_initial = Eigen::Vector3d::Zero();   ///< rad/s, drawn
  Eigen::Vector3d accel_bias_initial = Eigen::Vector3d::Zero();  ///< m/s^2, drawn
  ImuTruth imu_truth;                    ///< IMU model, mount, draws, measured stds
  LidarTruth lidar_truth;                ///< LiDAR imperfections drawn, points per source
  double generation_time_s = 0.0;        ///< wall-clock time simulate() took
  std::size_t imu_count = 0;             ///< IMU samples made (also when streamed)
  std::size_t scan_count = 0;            ///< scans made (also when streamed)
  std::size_t point_count = 0;           ///< points made (also when streamed)
  std::size_t gps_count = 0;             ///< GPS fixes made (also when streamed)
};

/// Receives each scan as it is made, in time order. `so_far` is the recording without scans:
/// its IMU samples, ground truth, LiDAR spec and extrinsic are already complete.
using ScanSink = std::function<void(const Recording& so_far, const core::Scan& scan,
                                    const ScanChannels& channels)>;

/// Throws std::invalid_argument naming the field for unknown names or bad values.
Recording simulate(const SimConfig& config);

/// Same, but streams the scans to `on_scan` instead of storing them (bounded memory for long
/// recordings): the returned Recording has empty scans and channels.
Recording simulate(const SimConfig& config, const ScanSink& on_scan);

/// A recording handed on piece by piece in record-time order, so that nothing of it is stored
/// (memory does not grow with the duration).
struct RecordingStream {
  /// First, once: the recording without samples (config, LiDAR spec, extrinsic, drawn biases).
  std::function<void(const Recording& header)> on_start;
  /// Every ground-truth pose in time order (IMU rate) with its sample (nullptr: dropped out).
  std::function<void(const GroundTruthPose& truth, const core::ImuSample* sample)> on_imu;
  /// Every scan, after all poses up to one IMU period past its sweep end (IMU clock).
  std::function<void(const core::Scan& scan, const ScanChannels& channels)> on_scan;
  /// Every GPS fix, before the first pose after it (config.gps.enable).
  std::function<void(const GpsSample& fix)> on_gps;
};

/// Streams the whole recording; returns its header with imu_count, scan_count, point_count
/// and gps_count (empty imu, ground_truth, scans, channels and gps).
Recording simulateStream(const SimConfig& config, const RecordingStream& stream);

/// Throws std::invalid_argument naming the field (also called by simulate()).
void validate(const SimConfig& config);

/// Gravity in the world frame used for the specific force: f = R_world_imu^T (a - g_world).
inline Eigen::Vector3d gravityWorld() { return Eigen::Vector3d(0.0, 0.0, -9.81); }
constexpr double kStandardGravity = 9.81;  ///< m/s^2 per g for accel_in_g

}  // namespace pointwise_lio::sim
