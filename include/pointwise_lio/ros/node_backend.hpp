// The back-end inside LioNode (backend/enable: true): a threaded backend::Backend fed with every
// ProcessOutput, GPS fixes from node/gps_topic (backend/gps/enable), the map -> odom correction
// for TF, ~corrected_path (keyframe poses, map frame), ~global_map (corrected keyframe points,
// map frame) and the `backend` diagnostics. An interface, so that the node builds without the
// back-end library (makeNodeBackend() then refuses backend/enable: true).
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "pointwise_lio/backend/backend.hpp"
#include "pointwise_lio/core/pipeline.hpp"
#include "pointwise_lio/ros/input_config.hpp"
#include "pointwise_lio/ros/node_config.hpp"

namespace pointwise_lio::ros1 {

class NodeBackend {
 public:
  virtual ~NodeBackend() = default;
  /// Worker thread: everything Pipeline::process() / flush() returned.
  virtual void add(const core::ProcessOutput& output) = 0;
  /// After a pipeline reset (a new odom frame): keyframes, graph and correction dropped.
  virtual void reset() = 0;
  /// map <- odom, identity until a loop or GPS moves the graph.
  virtual Eigen::Isometry3d T_map_odom() const = 0;
  /// T_base_imu for the corrected path's base poses (node/base_imu_* or TF).
  virtual void setBaseImu(const Eigen::Isometry3d& T_base_imu) = 0;
  /// The corrected global map (map frame); wait_idle: after the pending keyframes are processed.
  virtual std::vector<Eigen::Vector3f> globalMap(bool wait_idle) = 0;
  virtual void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) = 0;
  /// Stops timers, subscriber and publishers (the Backend stays until destruction).
  virtual void shutdown() = 0;
};

/// nullptr when backend/enable is false. Subscribes node/gps_topic (backend/gps/enable),
/// advertises ~corrected_path and ~global_map (node/global_map_period > 0) under pnh and runs
/// their timers on nh's callback queue. Throws core::ConfigError when the config is invalid or
/// the build has no back-end library.
std::unique_ptr<NodeBackend> makeNodeBackend(ros::NodeHandle nh, ros::NodeHandle pnh,
                                             const backend::BackendConfig& config,
                                             const NodeConfig& node, const InputConfig& input);

}  // namespace pointwise_lio::ros1
