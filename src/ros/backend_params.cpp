// backend/ parameters.
#include <cmath>
#include <cstdio>

#include "pointwise_lio/ros/backend_bridge.hpp"
#include "pointwise_lio/ros/params.hpp"

namespace pointwise_lio::ros1 {

void loadBackendConfig(ParamTree& tree, backend::BackendConfig& config) {
  loadParams(tree, config, "backend/");
  config.validate();
}

std::string describeCorrection(const Eigen::Isometry3d& T_map_odom) {
  const Eigen::Vector3d p = T_map_odom.translation();
  const Eigen::Matrix3d R = T_map_odom.linear();
  const double yaw_deg = std::atan2(R(1, 0), R(0, 0)) * 180.0 / M_PI;
  char text[128];
  std::snprintf(text, sizeof(text), "[%.3f, %.3f, %.3f] m, yaw %.2f deg", p.x(), p.y(), p.z(),
                yaw_deg);
  return text;
}

}  // namespace pointwise_lio::ros1
