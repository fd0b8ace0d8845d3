// OfflineRunner::Impl, shared by offline_runner.cpp (configuration, the run loop, outputs) and
// offline_runner_bag.cpp (topic checks, the bag's /tf_static, GPS messages). Private to src/ros.
#pragma once

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <map>
#include <memory>
#include <set>
#include <string>

#include "pointwise_lio/backend/backend.hpp"
#include "pointwise_lio/core/pipeline.hpp"
#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/file_io.hpp"
#include "pointwise_lio/ros/imu_adapter.hpp"
#include "pointwise_lio/ros/input_config.hpp"
#include "pointwise_lio/ros/node_config.hpp"
#include "pointwise_lio/ros/offline_runner.hpp"
#include "pointwise_lio/ros/params.hpp"
#include "runner_backend.hpp"

namespace pointwise_lio::ros1 {

struct OfflineRunner::Impl {
  RunnerOptions options;
  ParamTree tree;
  core::PipelineConfig pipeline_config;
  InputConfig input;
  NodeConfig node;  // a node YAML's node/ keys; the runner uses imu_frame, lidar_frame, gps_topic
  backend::BackendConfig backend;

  // Run state.
  RunnerStats stats;
  std::unique_ptr<TumStreamWriter> tum;        // DIR/trajectory.tum, streamed while running
  std::unique_ptr<RunnerBackend> backend_run;  // backend/enable: true
  std::set<std::string> seen_warnings;
  std::map<std::string, std::string> bag_topics;  // topic -> datatype

  void note(const std::string& warning);
  void noteClock(const ClockCheck& check);
  void checkTopics(rosbag::Bag& bag);
  void extrinsicFromBag(rosbag::Bag& bag);
  void collect(const core::ProcessOutput& out);
  void onImu(const rosbag::MessageInstance& m, ImuAdapter& imu, ClockChecker& clock,
             core::Pipeline& pipeline);
  void onCloud(const rosbag::MessageInstance& m, CloudAdapter& cloud, ClockChecker& clock,
               core::Pipeline& pipeline);
  void onGps(const rosbag::MessageInstance& m);
  bool gpsOn() const { return backend.enable && backend.gps.enable; }
  void finish(core::Pipeline& pipeline, double wall_s, double cpu_s);
};

}  // namespace pointwise_lio::ros1
