// The back-end's `backend/` parameter section and the node's back-end options: loaded by the same
// ParamTree machinery as every other section, off by default, a misspelt key named with the
// nearest known name, invalid values refused at load time, and listed for the docs.
#include <gtest/gtest.h>

#include <functional>
#include <set>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/ros/backend_bridge.hpp"
#include "pointwise_lio/ros/node_config.hpp"
#include "pointwise_lio/ros/params.hpp"

namespace pointwise_lio::ros1 {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// Loads backend/ from YAML text the way the node and the runner do (unknown keys checked last).
backend::BackendConfig load(const std::string& yaml) {
  ParamTree tree;
  tree.mergeYamlText(yaml, "test.yaml");
  backend::BackendConfig config;
  loadBackendConfig(tree, config);
  tree.requireNoUnknownKeys();
  return config;
}

TEST(BackendParams, OffByDefault) {
  const backend::BackendConfig config = load("backend:\n  global_map_voxel: 0.3\n");
  EXPECT_FALSE(config.enable);
  EXPECT_FALSE(config.gps.enable);
  EXPECT_EQ(NodeConfig{}.gps_topic, "/gps/fix");
}

TEST(BackendParams, SectionLoadsNestedValues) {
  const std::string yaml =
      "backend:\n"
      "  global_map_voxel: 0.5\n"
      "  keyframe: {distance: 2.5, rotation: 20.0, max_points: 3000}\n"
      "  loop: {search_radius: 7.5, min_time_gap: 45.0, icp: {max_iterations: 12}}\n"
      "  graph: {max_iterations: 20}\n"
      "  gps: {lever_arm: [0.1, 0.0, 0.3], default_sigma: 3.0}\n";
  const backend::BackendConfig config = load(yaml);
  EXPECT_FALSE(config.enable);
  EXPECT_DOUBLE_EQ(config.global_map_voxel_m, 0.5);
  EXPECT_DOUBLE_EQ(config.keyframe.distance_m, 2.5);
  EXPECT_DOUBLE_EQ(config.keyframe.rotation_deg, 20.0);
  EXPECT_EQ(config.keyframe.max_points, 3000);
  EXPECT_DOUBLE_EQ(config.loop.search_radius_m, 7.5);
  EXPECT_DOUBLE_EQ(config.loop.min_time_gap_s, 45.0);
  EXPECT_EQ(config.loop.icp.max_iterations, 12);
  EXPECT_EQ(config.graph.max_iterations, 20);
  EXPECT_EQ(config.gps.lever_arm, (std::vector<double>{0.1, 0.0, 0.3}));
  EXPECT_DOUBLE_EQ(config.gps.default_sigma_m, 3.0);
}

TEST(BackendParams, MisspeltKeyIsNamedWithTheNearestKnownName) {
  const std::string error = errorOf([] { load("backend:\n  keyframe: {distnce: 2.0}\n"); });
  EXPECT_NE(error.find("backend/keyframe/distnce"), std::string::npos) << error;
  EXPECT_NE(error.find("did you mean 'backend/keyframe/distance'"), std::string::npos) << error;
  const std::string top = errorOf([] { load("backend:\n  enabled: true\n"); });
  EXPECT_NE(top.find("backend/enabled"), std::string::npos) << top;
  EXPECT_NE(top.find("'backend/enable'"), std::string::npos) << top;
}

TEST(BackendParams, TypeErrorNamesTheParameter) {
  const std::string error = errorOf([] { load("backend:\n  loop: {search_radius: far}\n"); });
  EXPECT_NE(error.find("backend/loop/search_radius"), std::string::npos) << error;
}

TEST(BackendParams, EnableLoadsAndValuesAreValidated) {
  EXPECT_TRUE(load("backend: {enable: true, gps: {enable: true}}\n").gps.enable);
  // validate() runs at load time: a bad value is an error naming it, whether enabled or not.
  const std::string error = errorOf([] { load("backend:\n  keyframe: {distance: -1.0}\n"); });
  EXPECT_NE(error.find("keyframe/distance"), std::string::npos) << error;
  const std::string gps = errorOf([] { load("backend:\n  gps: {lever_arm: [0, 0]}\n"); });
  EXPECT_NE(gps.find("lever_arm"), std::string::npos) << gps;
}

// A YAML key is either a value or a map: a name that is both a parameter and a section prefix
// ("a/b" and "a/b/c") could never be set from a file. Every name is listed for the docs.
TEST(BackendParams, EveryParameterIsListedAndSettable) {
  const std::vector<ParamEntry> entries = listParams(backend::BackendConfig{}, "backend/");
  std::set<std::string> names;
  for (const ParamEntry& entry : entries) {
    EXPECT_TRUE(names.insert(entry.name).second) << "listed twice: " << entry.name;
    EXPECT_FALSE(entry.doc.empty()) << entry.name;
  }
  for (const std::string& name : names) {
    const auto next = names.upper_bound(name + "/");
    const bool is_prefix = next != names.end() && next->rfind(name + "/", 0) == 0;
    EXPECT_FALSE(is_prefix) << name << " is a parameter and a section (" << *next << ")";
  }
  for (const char* name : {"backend/enable", "backend/keyframe/distance", "backend/loop/enable",
                           "backend/graph/max_iterations", "backend/gps/default_sigma"}) {
    EXPECT_EQ(names.count(name), 1u) << name;
  }
  const std::string table = formatParamsMarkdown(entries);
  EXPECT_NE(table.find("| `backend/gps/lever_arm` |"), std::string::npos) << table;
}

TEST(BackendParams, NodeBackendOptionsAreValidated) {
  NodeConfig node;
  node.global_map_period_s = -1.0;
  EXPECT_NE(errorOf([&] { node.validate(); }).find("node/global_map_period"), std::string::npos);
  node = NodeConfig{};
  node.gps_topic = "";
  EXPECT_NE(errorOf([&] { node.validate(); }).find("node/gps_topic"), std::string::npos);
  node = NodeConfig{};
  node.corrected_path_period_s = 0.0;
  EXPECT_NE(errorOf([&] { node.validate(); }).find("node/corrected_path_period"),
            std::string::npos);
  EXPECT_TRUE(errorOf([] { NodeConfig{}.validate(); }).empty());
}

}  // namespace
}  // namespace pointwise_lio::ros1
