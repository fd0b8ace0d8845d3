// scripts/simulate's command line: realistic defaults, --ideal, IMU options on the preset the
// trajectory resolves to, every error names its option.
#include "../../../src/sim_ros/simulate_options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace pointwise_lio::sim {
namespace {

SimulateOptions parse(std::vector<std::string> args) {
  args.push_back("--output");
  args.push_back("/tmp/unused");
  return parseSimulateOptions(args);
}

std::string errorOf(const std::vector<std::string>& args) {
  try {
    parse(args);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SimulateOptions, RealisticByDefault) {
  const SimulateOptions o = parse({"--trajectory", "legged", "--lidar", "velodyne_vlp16"});
  const SimConfig& c = o.config;
  EXPECT_EQ(c.imu_preset, "auto");
  std::string preset;
  const ImuErrorModel m = resolveImuModel(c, &preset);
  EXPECT_EQ(preset, "legged_vibrating");
  EXPECT_NEAR(expectedGyroStd(m, 200.0, false), 0.07, 0.005);
  EXPECT_NEAR(expectedAccelStd(m, 200.0, false), 0.7, 0.05);
  EXPECT_EQ(c.lidar_time_offset_s, 0.003);
  EXPECT_EQ(c.extrinsic_rotation_error_deg, 0.5);
  EXPECT_EQ(c.extrinsic_translation_error_m, 0.01);
  EXPECT_TRUE(c.lidar_errors.movers);
  EXPECT_GT(c.lidar_errors.beam_elevation_error_deg, 0.0);
  EXPECT_EQ(o.bag.cloud_fields, "default");
}

TEST(SimulateOptions, IdealIsTheOldSimulatorAndOtherOptionsStillWin) {
  const SimulateOptions o = parse({"--clutter", "0.01", "--ideal", "--trajectory", "legged"});
  const SimConfig& c = o.config;
  EXPECT_EQ(c.imu_preset, "quiet");
  EXPECT_EQ(c.lidar_time_offset_s, 0.0);
  EXPECT_EQ(c.extrinsic_rotation_error_deg, 0.0);
  EXPECT_FALSE(c.lidar_errors.movers);
  EXPECT_EQ(c.lidar_errors.beam_elevation_error_deg, 0.0);
  EXPECT_EQ(c.lidar_errors.near_clutter_probability, 0.01) << "given after --ideal's defaults";
  EXPECT_EQ(c.lidar_errors.range_noise_m, 0.01);
}

TEST(SimulateOptions, ImuOptionsEditTheResolvedPreset) {
  const SimulateOptions o =
      parse({"--gyro-noise", "0.01", "--trajectory", "drone", "--imu-rate", "400",
             "--vibration-scale", "2", "--accel-bias-walk", "0.001"});
  ASSERT_TRUE(o.config.imu_model);
  const ImuErrorModel& m = *o.config.imu_model;
  const ImuErrorModel drone = imuPreset("drone");
  EXPECT_NEAR(m.gyro_noise_density, 0.01 / std::sqrt(400.0), 1e-15) << "per sample at 400 Hz";
  EXPECT_EQ(m.accel_noise_density, drone.accel_noise_density);
  EXPECT_EQ(m.vibration.kind, "rotor");
  EXPECT_EQ(m.vibration.accel_standing_rms, 2.0 * drone.vibration.accel_standing_rms);
  EXPECT_EQ(m.accel_bias_walk, 0.001);
  EXPECT_EQ(m.gyro_scale_error, drone.gyro_scale_error);
}

TEST(SimulateOptions, LayoutMountAndCalibrationOptions) {
  const SimulateOptions o =
      parse({"--cloud-fields", "xyz", "--imu-mount", "upside_down_yaw90", "--extrinsic-error",
             "1.5,0.02", "--beam-error", "0.1", "--no-movers", "--time-offset", "-0.01"});
  EXPECT_EQ(o.bag.cloud_fields, "xyz");
  EXPECT_EQ(o.config.imu_mount, "upside_down_yaw90");
  EXPECT_EQ(o.config.extrinsic_rotation_error_deg, 1.5);
  EXPECT_EQ(o.config.extrinsic_translation_error_m, 0.02);
  EXPECT_EQ(o.config.lidar_errors.beam_azimuth_error_deg, 0.1);
  EXPECT_FALSE(o.config.lidar_errors.movers);
  EXPECT_EQ(o.config.lidar_time_offset_s, -0.01);
  EXPECT_EQ(parse({"--no-time-field"}).bag.cloud_fields, "xyzir");
  EXPECT_EQ(parse({"--imu-mount", "10,-5,90"}).config.imu_mount, "10,-5,90");
}

TEST(SimulateOptions, ErrorsNameTheOption) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--gyro-noise-density", "-1"}, "--gyro-noise-density"},
      {{"--imu-preset", "spot"}, "--imu-preset"},
      {{"--imu-mount", "sideways"}, "--imu-mount"},
      {{"--imu-mount", "1,2"}, "--imu-mount"},
      {{"--vibration", "earthquake"}, "--vibration"},
      {{"--imu-preset", "quiet", "--vibration-gyro", "0.05"}, "--vibration"},
      {{"--vibration-accel", "0.5,0.2"}, "--vibration-accel"},
      {{"--clutter", "1.5"}, "--clutter"},
      {{"--beam-error", "x"}, "--beam-error"},
      {{"--extrinsic-error", "45"}, "--extrinsic-error"},
      {{"--imu-rate", "1000"}, "--imu-rate"},
      {{"--movers", "maybe"}, "--movers"},
      {{"--scene", "moon"}, "--scene"},
      {{"--range-scale-error", "0.5"}, "--range-scale-error"},
      {{"--duration"}, "--duration"},
      {{"--bogus"}, "--bogus"}};
  for (const auto& [args, option] : cases) {
    const std::string e = errorOf(args);
    EXPECT_NE(e.find(option), std::string::npos) << args[0] << ": '" << e << "'";
  }
  try {
    parseSimulateOptions({"--scene", "campus"});
    ADD_FAILURE() << "--output is required";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--output"), std::string::npos);
  }
}

}  // namespace
}  // namespace pointwise_lio::sim
