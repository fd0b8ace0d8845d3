// libFuzzer harness: YAML text -> ParamTree -> PipelineConfig + InputConfig + NodeConfig with
// validation, exactly as run_bag and the node load a configuration, then the start-up listing
// and the CloudAdapter built from the loaded settings. A refused configuration must be refused
// with ParamError or core::ConfigError (both name the parameter); any other exception is a
// finding: printed as "finding: ..." and fatal (the input is kept as a crash).
// A first line "#set name=value" is also applied as a command-line override (--set).
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/input_config.hpp"
#include "pointwise_lio/ros/node_config.hpp"
#include "pointwise_lio/ros/params.hpp"

namespace {

namespace r1 = pointwise_lio::ros1;
namespace core = pointwise_lio::core;

void loadLikeTheRunner(const std::string& text) {
  r1::ParamTree tree;
  const std::string kSet = "#set ";
  if (text.compare(0, kSet.size(), kSet) == 0) {
    const auto end = text.find('\n');
    tree.mergeYamlText(end == std::string::npos ? "" : text.substr(end + 1), "fuzz.yaml");
    tree.set(text.substr(kSet.size(), end == std::string::npos ? end : end - kSet.size()));
  } else {
    tree.mergeYamlText(text, "fuzz.yaml");
  }
  core::PipelineConfig pipeline;
  r1::InputConfig input;
  r1::NodeConfig node;
  r1::loadConfigs(tree, pipeline, input);
  r1::loadParams(tree, node, "node/");
  node.validate();
  tree.requireNoUnknownKeys();
  std::vector<r1::ParamEntry> entries = r1::listParams(input);
  for (auto& entry : r1::listParams(pipeline)) entries.push_back(entry);
  for (auto& entry : r1::listParams(node, "node/")) entries.push_back(entry);
  if (r1::formatParams(entries, &tree).empty()) std::abort();
  r1::CloudAdapter adapter(input.cloud, pipeline.lidar.min_range_m, pipeline.lidar.max_range_m);
}

/// A finding is fatal: the input is kept as a crash and scripts/fuzz fails (docs/SANITIZERS.md).
[[noreturn]] void report(const char* kind, const std::string& what) {
  std::fprintf(stderr, "finding: config loader threw %s (not ParamError/ConfigError): %s\n", kind,
               what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    loadLikeTheRunner(text);
  } catch (const r1::ParamError&) {
  } catch (const core::ConfigError&) {
  } catch (const YAML::Exception& e) {
    report("YAML::Exception", e.what());
  } catch (const std::exception& e) {
    report("std::exception", e.what());
  }
  return 0;
}
