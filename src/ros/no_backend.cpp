// Built instead of src/ros/backend_*.cpp when the back-end library (pointwise_lio_backend) is
// not part of the build: the backend/ parameters still load (a typo is still an error), but
// backend/enable: true is refused with the reason.
#include "pointwise_lio/core/param_check.hpp"
#include "pointwise_lio/ros/backend_bridge.hpp"
#include "pointwise_lio/ros/node_backend.hpp"
#include "pointwise_lio/ros/params.hpp"
#include "runner_backend.hpp"

namespace pointwise_lio::ros1 {
namespace {

[[noreturn]] void refuse() {
  throw core::ConfigError(
      "backend/enable = true: this build has no back-end library (pointwise_lio_backend, "
      "src/backend); rebuild with it or set backend/enable: false");
}

}  // namespace

bool backendAvailable() { return false; }

void loadBackendConfig(ParamTree& tree, backend::BackendConfig& config) {
  loadParams(tree, config, "backend/");
  if (config.enable) refuse();
}

std::unique_ptr<NodeBackend> makeNodeBackend(ros::NodeHandle, ros::NodeHandle,
                                             const backend::BackendConfig& config,
                                             const NodeConfig&, const InputConfig&) {
  if (config.enable) refuse();
  return nullptr;
}

std::unique_ptr<RunnerBackend> makeRunnerBackend(backend::BackendConfig, const std::string&) {
  refuse();
}

}  // namespace pointwise_lio::ros1
