// The estimator configuration of a shipped setup, built ROS-free the way scripts/run_bag and
// the benchmark build it: config/<setup>.yaml, then the recording's own pointwise_lio.yaml
// (sim::writeOdometryYaml: the simulated sensor's extrinsic, clock offset, IMU ranges, units
// and noise), merged key by key through PipelineConfig::visit(). Keys the core does not know
// (topics, imu_input, cloud, node) belong to the ROS adapters and are skipped here; the ROS
// loader's only core effect among them, the imu_input preset's ranges, is always overridden by
// the recording's explicit imu/gyro_range and imu/accel_range.
#pragma once

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/sim/recording_files.hpp"
#include "pointwise_lio/sim/simulator.hpp"

namespace pointwise_lio::regression {

/// Sets each visited field that the YAML node has (nested sections as nested maps).
class YamlApplier {
 public:
  explicit YamlApplier(YAML::Node node, std::string prefix = "")
      : node_(std::move(node)), prefix_(std::move(prefix)) {}

  template <class Section>
  void section(const char* name, Section& s) {
    const YAML::Node child = node_[name];
    if (!child || !child.IsMap()) return;
    YamlApplier inner(child, prefix_ + name + "/");
    s.visit(inner);
  }

  template <class T>
  void operator()(const char* name, T& value, const char* /*unit*/, const char* /*doc*/) {
    const YAML::Node item = node_[name];
    if (!item) return;
    try {
      value = item.as<T>();
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(prefix_ + name + ": " + e.what());
    }
  }

 private:
  YAML::Node node_;
  std::string prefix_;
};

inline void applyYamlFile(const std::string& path, core::PipelineConfig& config) {
  YamlApplier applier(YAML::LoadFile(path));
  config.visit(applier);
}

inline std::string shippedConfigPath(const std::string& setup) {
  return std::string(PWLIO_SOURCE_DIR) + "/config/" + setup + ".yaml";
}

/// config/<setup>.yaml (e.g. "spot_vlp16_vectornav"), then the recording's pointwise_lio.yaml;
/// validated like the runner's. Throws when the file is missing or a value has the wrong type.
inline core::PipelineConfig setupConfig(const std::string& setup, const sim::Recording& rec) {
  core::PipelineConfig config;
  applyYamlFile(shippedConfigPath(setup), config);
  sim::BagDescription bag;  // the core keys do not depend on the message layout
  const std::filesystem::path recording_yaml =
      std::filesystem::temp_directory_path() /
      ("pwlio_regression_" + setup + "_" + std::to_string(::getpid()) + ".yaml");
  sim::writeOdometryYaml(recording_yaml.string(), rec, bag);
  applyYamlFile(recording_yaml.string(), config);
  std::filesystem::remove(recording_yaml);
  config.validate();
  return config;
}

}  // namespace pointwise_lio::regression
