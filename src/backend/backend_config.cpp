// validate() of the back-end's own config structs (BackendConfig, GpsConfig).
#include <cmath>

#include "pointwise_lio/backend/backend.hpp"
#include "pointwise_lio/core/param_check.hpp"

namespace pointwise_lio::backend {
namespace {

void requirePositive(double value, const char* name) {
  core::requireParam(std::isfinite(value) && value > 0.0, name, value, "a finite value > 0");
}

void requireNonNegative(double value, const char* name) {
  core::requireParam(std::isfinite(value) && value >= 0.0, name, value, "a finite value >= 0");
}

}  // namespace

void GpsConfig::validate() const {
  core::requireParam(lever_arm.size() == 3, "backend/gps/lever_arm", lever_arm.size(),
                     "3 values [x, y, z]");
  for (double v : lever_arm) {
    core::requireParam(std::isfinite(v), "backend/gps/lever_arm", v, "finite values");
  }
  requirePositive(max_horizontal_sigma_m, "backend/gps/max_horizontal_sigma");
  requirePositive(min_sigma_m, "backend/gps/min_sigma");
  requirePositive(default_sigma_m, "backend/gps/default_sigma");
  requirePositive(min_alignment_distance_m, "backend/gps/min_alignment_distance");
  requirePositive(max_time_offset_s, "backend/gps/max_time_offset");
  requireNonNegative(min_optimize_interval_s, "backend/gps/min_optimize_interval");
}

void BackendConfig::validate() const {
  requireNonNegative(global_map_voxel_m, "backend/global_map_voxel");
  requirePositive(odometry_buffer_s, "backend/odometry_buffer");
  requireNonNegative(odometry_rotation_drift_per_m, "backend/odometry_rotation_drift_per_m");
  keyframe.validate();
  loop.validate();
  graph.validate();
  gps.validate();
}

}  // namespace pointwise_lio::backend
