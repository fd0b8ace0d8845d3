// How ROS messages are turned into core measurements: topics, the PointCloud2 / Livox adapter
// settings ("cloud/"), the IMU adapter settings ("imu_input/") and the clock source. Same
// visit() convention as core/config.hpp, so the node, the offline runner and the start-up log
// share one loader (params.hpp).
#pragma once

#include <string>
#include <vector>

#include "pointwise_lio/core/config.hpp"

namespace pointwise_lio::ros1 {

class ParamTree;

struct CloudInputConfig {
  /// Per-point time field: "auto" (first of t, time, timestamp, offset_time, time_stamp) or a
  /// field name; "none" forces the no-time-field fallback.
  std::string time_field = "auto";
  std::string time_unit = "auto";       ///< auto | s | ms | us | ns
  std::string time_reference = "auto";  ///< auto | relative (to the header stamp) | absolute
  double scan_period_s = 0.1;           ///< nominal sweep duration, s
  /// Without a time field: "spinning" spreads times over the sweep by azimuth, "solid_state"
  /// gives every point the header stamp; "auto" uses spinning when a ring field is present or
  /// the points cover more than 270 deg of azimuth.
  std::string lidar_kind = "auto";
  /// Drop points on the robot: [min_x, min_y, min_z, max_x, max_y, max_z] in the LiDAR frame, m.
  /// Empty = off.
  std::vector<double> body_box;
  std::string stamp = "start";  ///< start | end: the header stamp is the sweep start or end

  template <class V>
  void visit(V& v) {
    v("time_field", time_field, "", "per-point time field: auto, none or a field name");
    v("time_unit", time_unit, "", "unit of the time field: auto, s, ms, us, ns");
    v("time_reference", time_reference, "", "time field is: auto, relative, absolute");
    v("scan_period", scan_period_s, "s", "nominal sweep duration");
    v("lidar_kind", lidar_kind, "", "no time field: auto, spinning (azimuth), solid_state");
    v("body_box", body_box, "m", "[min xyz, max xyz] box dropped (LiDAR frame), [] = off");
    v("stamp", stamp, "", "header stamp marks the sweep: start or end");
  }
  void validate() const;
};

struct ImuInputConfig {
  /// Sets imu/gyro_range and imu/accel_range from a known IMU unless those are given
  /// explicitly: none | vn100 | 3dm_gx5 | bmi088 | ouster (docs/PARAMETERS.md lists the values).
  std::string preset = "none";
  /// Rotation from the message's axes into the IMU frame, row-major 3x3.
  std::vector<double> R_imu_msg = {1, 0, 0, 0, 1, 0, 0, 0, 1};

  template <class V>
  void visit(V& v) {
    v("preset", preset, "", "IMU range preset: none, vn100, 3dm_gx5, bmi088, ouster");
    v("R_imu_msg", R_imu_msg, "", "rotation message axes -> IMU frame, row-major 3x3");
  }
  void validate() const;
};

/// Where T_imu_lidar comes from, read from the "lidar/" section next to lidar/extrinsic_*.
struct ExtrinsicSourceConfig {
  /// true: T_imu_lidar is looked up in TF as node/imu_frame <- node/lidar_frame (parent imu,
  /// child lidar; /tf_static for the node, the bag's /tf_static for the runner), replacing
  /// lidar/extrinsic_*; the pipeline starts once it is known (extrinsic_tf.hpp).
  bool from_tf = false;

  template <class V>
  void visit(V& v) {
    v("extrinsic_from_tf", from_tf, "", "T_imu_lidar from TF node/imu_frame <- node/lidar_frame");
  }
};

struct InputConfig {
  std::string imu_topic = "/imu";
  std::string lidar_topic = "/points";  ///< PointCloud2 or Livox CustomMsg (v1 or v2)
  /// "header": message header stamps; "receive": arrival time (node) / bag record time (runner),
  /// for sensors whose clocks disagree.
  std::string time_source = "header";
  double clock_mismatch_s = 2.0;  ///< IMU vs LiDAR header stamps further apart: clock mismatch
  CloudInputConfig cloud;
  ImuInputConfig imu_input;
  ExtrinsicSourceConfig extrinsic;  ///< lidar/extrinsic_from_tf (not in visit(): another section)

  template <class V>
  void visit(V& v) {
    v("imu_topic", imu_topic, "", "sensor_msgs/Imu topic");
    v("lidar_topic", lidar_topic, "", "PointCloud2 or Livox CustomMsg topic");
    v("time_source", time_source, "", "header (stamps) or receive (arrival / record time)");
    v("clock_mismatch_s", clock_mismatch_s, "s", "IMU-LiDAR stamp gap reported as mismatch");
    v.section("cloud", cloud);
    v.section("imu_input", imu_input);
  }
  /// Throws core::ConfigError naming the parameter.
  void validate() const;
};

/// Alternatives to lidar/extrinsic_rotation (a row-major matrix), read from the same "lidar/"
/// section: give at most one of the three. loadConfigs() converts them into the matrix.
struct ExtrinsicRotationInput {
  /// Hamilton quaternion in ROS / TUM order [qx, qy, qz, qw]; normalised on load.
  std::vector<double> quaternion_xyzw;
  /// [roll, pitch, yaw] in rad, R = Rz(yaw) Ry(pitch) Rx(roll) (ROS fixed-axis convention).
  std::vector<double> rpy;

  template <class V>
  void visit(V& v) {
    v("extrinsic_quaternion_xyzw", quaternion_xyzw, "", "T_imu_lidar rotation [qx, qy, qz, qw]");
    v("extrinsic_rpy", rpy, "rad", "T_imu_lidar rotation [roll, pitch, yaw], Rz Ry Rx");
  }
};

/// A known IMU's per-axis full scale.
struct ImuPreset {
  std::string name;
  double gyro_range_rad_s = 0.0;
  double accel_range_m_s2 = 0.0;
  std::string description;  ///< chip, ranges in datasheet units, source
};

const std::vector<ImuPreset>& imuPresets();
/// nullptr when unknown ("none" is not a preset).
const ImuPreset* findImuPreset(const std::string& name);

/// Loads `pipeline` and `input` from `tree`, converts lidar/extrinsic_quaternion_xyzw or
/// lidar/extrinsic_rpy into lidar/extrinsic_rotation, applies input.imu_input.preset to
/// pipeline.imu unless imu/gyro_range / imu/accel_range are in the tree, and validates both (throws
/// core::ConfigError or ParamError). Unknown keys are not checked here: call
/// tree.requireNoUnknownKeys() once every struct sharing the tree is loaded.
void loadConfigs(ParamTree& tree, core::PipelineConfig& pipeline, InputConfig& input);

}  // namespace pointwise_lio::ros1
