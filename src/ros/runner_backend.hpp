// The back-end in the offline runner (private to src/ros): synchronous (backend/threaded is
// forced off, so a run is deterministic), fed with every ProcessOutput and the bag's NavSatFix
// messages; writes DIR/trajectory_corrected.tum (every odometry pose corrected with
// Backend::correct() once the run is over), DIR/map_global.pcd and DIR/loops.csv.
#pragma once

#include <sensor_msgs/NavSatFix.h>

#include <memory>
#include <string>

#include "pointwise_lio/backend/backend.hpp"
#include "pointwise_lio/core/pipeline.hpp"
#include "pointwise_lio/ros/offline_runner.hpp"

namespace pointwise_lio::ros1 {

class RunnerBackend {
 public:
  virtual ~RunnerBackend() = default;
  /// A core reset among the output's health events closes the segment (its poses are
  /// corrected and written) and restarts the back-end before the output is fed.
  virtual void add(const core::ProcessOutput& output) = 0;
  /// Returns "" or why the message was refused (naming the field).
  virtual std::string addGps(const sensor_msgs::NavSatFix& msg, double stamp_override_s) = 0;
  /// Writes the outputs into the output directory and fills `stats`.
  virtual void finish(RunnerBackendStats& stats) = 0;
};

/// Throws core::ConfigError (invalid config, or a build without the back-end library).
std::unique_ptr<RunnerBackend> makeRunnerBackend(backend::BackendConfig config,
                                                 const std::string& output_dir);

}  // namespace pointwise_lio::ros1
