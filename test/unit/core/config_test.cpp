// Config validation: defaults are valid, every error names the offending parameter.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "pointwise_lio/core/config.hpp"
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
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.lidar.extrinsic_rotation = {1, 0, 0}; })
                .find("lidar/extrinsic_rotation"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.lidar.max_range_m = 0.1; }).find("lidar/max_range"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.filter.knn = 1; }).find("filter/knn"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.filter.residual_gate_sigma = 0.5; })
                .find("filter/residual_gate_sigma"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.map.window_move_threshold_m = 500; })
                .find("map/window_move_threshold"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.init.static_duration_s = 0; })
                .find("init/static_duration"),
            std::string::npos);
  EXPECT_NE(errorOf([](PipelineConfig& c) { c.max_lidar_wait_s = -1; }).find("max_lidar_wait"),
            std::string::npos);
}

TEST(Config, PipelineConstructorRejectsInvalidConfig) {
  PipelineConfig c;
  c.lidar.point_stride = 0;
  EXPECT_THROW(Pipeline{c}, ConfigError);
}

}  // namespace
}  // namespace pointwise_lio::core
