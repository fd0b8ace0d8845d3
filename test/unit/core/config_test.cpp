// Config validation: defaults are valid, every error names the offending parameter.
#include "pointwise_lio/core/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "pointwise_lio/core/pipeline.hpp"

namespace pointwise_lio::core {
namespace {

std::string errorOf(const std::function<void(PipelineConfig&)>& edit) {
  PipelineConfig c;
  edit(c);
  try {
    c.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreValid) { EXPECT_NO_THROW(PipelineConfig{}.validate()); }

TEST(Config, ErrorsNameTheParameter) {
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.imu.accel_unit = "furlong"; }).find("imu/accel_unit"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.imu.gyro_noise_rad_s = -1; }).find("imu/gyro_noise"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) {
              c.lidar.extrinsic_rotation = {1, 0, 0};
            }).find("lidar/extrinsic_rotation"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.lidar.max_range_m = 0.1; }).find("lidar/max_range"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.filter.knn = 1; }).find("filter/knn"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) {
              c.filter.residual_gate_sigma = 0.5;
            }).find("filter/residual_gate_sigma"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) {
              c.map.window_move_threshold_m = 500;
            }).find("map/window_move_threshold"),
            std::string::npos);
  EXPECT_NE(
      errorOf([](PipelineConfig& c) { c.init.static_duration_s = 0; }).find("init/static_duration"),
      std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.max_lidar_wait_s = -1; }).find("max_lidar_wait"),
            std::string::npos);
}

TEST(Config, ExtrinsicEstimationAndInitParametersAreValidated) {
  PipelineConfig on;
  on.filter.estimate_extrinsic = true;
  EXPECT_NO_THROW(on.validate());
  const std::pair<const char*, std::function<void(PipelineConfig&)>> cases[] = {
      {"filter/extrinsic_rotation_std",
       [](PipelineConfig& c) { c.filter.extrinsic_rotation_std_rad = 0; }},
      {"filter/extrinsic_translation_std",
       [](PipelineConfig& c) { c.filter.extrinsic_translation_std_m = 2.0; }},
      {"filter/extrinsic_rotation_walk",
       [](PipelineConfig& c) { c.filter.extrinsic_rotation_walk = -1; }},
      {"filter/extrinsic_translation_walk",
       [](PipelineConfig& c) { c.filter.extrinsic_translation_walk = NAN; }},
      {"init/min_samples", [](PipelineConfig& c) { c.init.min_samples = 1; }},
      {"init/accel_unit_tolerance", [](PipelineConfig& c) { c.init.accel_unit_tolerance = 0.7; }},
      {"init/static_rotation_std", [](PipelineConfig& c) { c.init.static_rotation_std_rad = 0; }},
      {"init/static_velocity_std", [](PipelineConfig& c) { c.init.static_velocity_std_m_s = -1; }},
      {"init/accel_bias_std", [](PipelineConfig& c) { c.init.accel_bias_std_m_s2 = 0; }},
      {"init/moving_rotation_std", [](PipelineConfig& c) { c.init.moving_rotation_std_rad = 0; }},
      {"init/moving_velocity_std", [](PipelineConfig& c) { c.init.moving_velocity_std_m_s = 0; }},
      {"init/moving_gyro_bias_std",
       [](PipelineConfig& c) { c.init.moving_gyro_bias_std_rad_s = 0; }},
      {"init/moving_gravity_std", [](PipelineConfig& c) { c.init.moving_gravity_std_m_s2 = 0; }},
      {"init/bootstrap_max_replays", [](PipelineConfig& c) { c.init.bootstrap_max_replays = -1; }},
      {"init/bootstrap_converged_velocity",
       [](PipelineConfig& c) { c.init.bootstrap_converged_velocity_m_s = 0; }},
      {"init/bootstrap_max_span", [](PipelineConfig& c) { c.init.bootstrap_max_span_s = 0; }},
      {"init/bootstrap_max_scans", [](PipelineConfig& c) { c.init.bootstrap_max_scans = 0; }},
      {"init/static_max_velocity", [](PipelineConfig& c) { c.init.static_max_velocity_m_s = 0; }},
  };
  for (const auto& [name, breakIt] : cases) {
    EXPECT_NE(errorOf(breakIt).find(name), std::string::npos) << name;
  }
}

TEST(Config, PipelineConstructorRejectsInvalidConfig) {
  PipelineConfig c;
  c.lidar.point_stride = 0;
  EXPECT_THROW(Pipeline{c}, ConfigError);
}

}  // namespace
}  // namespace pointwise_lio::core
