// Every shipped config/*.yaml loads through the same loader as the node and the runner: no
// unknown key, no type error, every value valid, its IMU preset (if any) known, and the back-end
// off (pure odometry unless the user turns it on).
#include <dirent.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/ros/backend_bridge.hpp"
#include "pointwise_lio/ros/input_config.hpp"
#include "pointwise_lio/ros/node_config.hpp"
#include "pointwise_lio/ros/params.hpp"

namespace pointwise_lio::ros1 {
namespace {

std::vector<std::string> shippedConfigs() {
  const std::string dir = std::string(PWLIO_SOURCE_DIR) + "/config";
  std::vector<std::string> files;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      const bool yaml = name.size() > 5 && name.substr(name.size() - 5) == ".yaml";
      if (yaml) files.push_back(dir + "/" + name);
    }
    closedir(d);
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ShippedConfigs, EachLoadsWithoutUnknownKeysAndValidates) {
  const auto files = shippedConfigs();
  if (files.empty()) GTEST_SKIP() << "no config/*.yaml in " << PWLIO_SOURCE_DIR;
  for (const auto& file : files) {
    SCOPED_TRACE(file);
    ParamTree tree;
    core::PipelineConfig pipeline;
    InputConfig input;
    NodeConfig node;
    backend::BackendConfig backend;
    try {
      tree.mergeYamlFile(file);
      loadConfigs(tree, pipeline, input);
      loadParams(tree, node, "node/");
      node.validate();
      loadBackendConfig(tree, backend);
      tree.requireNoUnknownKeys();
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    EXPECT_FALSE(input.imu_topic.empty());
    EXPECT_FALSE(input.lidar_topic.empty());
    EXPECT_TRUE(input.imu_input.preset == "none" || findImuPreset(input.imu_input.preset));
    EXPECT_TRUE(tree.has("backend/enable")) << "say backend/enable: false explicitly";
    EXPECT_FALSE(backend.enable);
  }
}

}  // namespace
}  // namespace pointwise_lio::ros1
