// The optional back-end (include/pointwise_lio/backend/backend.hpp: keyframes, loop closure,
// pose graph, GPS) in the ROS layer: its `backend/` parameter section. The node's part is
// node_backend.hpp, the offline runner's src/ros/runner_backend.hpp; all built from
// src/ros/backend_*.cpp.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "pointwise_lio/backend/backend.hpp"

namespace pointwise_lio::ros1 {

class ParamTree;

/// Loads the `backend/` section (BackendConfig::visit) from `tree` and validates it; throws
/// core::ConfigError naming the parameter (or ParamError for a type error). Unknown keys are
/// left to tree.requireNoUnknownKeys(), like the other sections.
void loadBackendConfig(ParamTree& tree, backend::BackendConfig& config);

/// "x y z (m), yaw (deg)" of a correction, for logs and diagnostics.
std::string describeCorrection(const Eigen::Isometry3d& T_map_odom);

}  // namespace pointwise_lio::ros1
