// LioNode input path (worker thread, pipeline_mutex_ held): adapters, the input monitor's timing
// and frame checks, then the pipeline.
#include <limits>

#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/imu_adapter.hpp"
#include "pointwise_lio/ros/lio_node.hpp"

namespace pointwise_lio::ros1 {

void LioNode::feedImu(const PendingImu& pending) {
  const bool receive = input_config_.time_source == "receive";
  const ImuResult result = imu_adapter_->convert(
      *pending.msg, receive ? pending.receive_s : std::numeric_limits<double>::quiet_NaN());
  if (!result.ok) {
    stats_.update([](NodeStatsSnapshot& s) { ++s.imu_refused; });
    ROS_WARN_STREAM_THROTTLE(5.0, "pointwise_lio: IMU message on " << input_config_.imu_topic
                                                                   << " refused: " << result.error);
    return;
  }
  const std::string& frame = pending.msg->header.frame_id;
  const InputVerdict verdict = monitor_->checkImu(result.sample.t, frame);
  if (!admit(verdict)) return;
  if (verdict.action == InputAction::kReset) monitor_->checkImu(result.sample.t, frame);
  clock_checker_->addImuStamp(result.sample.t);
  pipeline_->addImu(result.sample);
}

void LioNode::feedCloud(const PendingCloud& pending) {
  const bool receive = input_config_.time_source == "receive";
  CloudResult result = cloud_adapter_->convert(
      *pending.msg, receive ? pending.receive_s : std::numeric_limits<double>::quiet_NaN());
  for (const std::string& warning : result.warnings) {
    ROS_WARN_STREAM_THROTTLE(
        10.0, "pointwise_lio: cloud on " << input_config_.lidar_topic << ": " << warning);
  }
  if (!result.ok) {
    stats_.update([&](NodeStatsSnapshot& s) {
      ++s.clouds_refused;
      s.last_cloud_error = result.error;
    });
    ROS_ERROR_STREAM_THROTTLE(5.0, "pointwise_lio: cloud on " << input_config_.lidar_topic
                                                              << " refused: " << result.error);
    return;
  }
  if (result.decision_changed) {
    // The summary names the layout ("livox_ros_driver2/CustomMsg: per-point time from ...").
    ROS_INFO_STREAM("pointwise_lio: cloud on " << input_config_.lidar_topic << ": "
                                               << result.decision.summary());
    stats_.update([&](NodeStatsSnapshot& s) { s.cloud_decision = result.decision.summary(); });
  }
  // The clock check explains a persistent offset (different clocks) with the fix; the monitor
  // then drops each scan that is off the IMU stream.
  const ClockCheck clock = clock_checker_->addCloudStamp(result.scan.stamp);
  if (clock.mismatch) ROS_ERROR_STREAM_THROTTLE(10.0, "pointwise_lio: " << clock.message);
  stats_.update(
      [&](NodeStatsSnapshot& s) { s.clock_message = clock.mismatch ? clock.message : ""; });
  const std::string frame = result.frame_id;
  const InputVerdict verdict = monitor_->checkCloud(result.scan.stamp, frame);
  if (!admit(verdict)) {
    stats_.update([&](NodeStatsSnapshot& s) { s.last_cloud_error = verdict.message; });
    return;
  }
  if (verdict.action == InputAction::kReset) monitor_->checkCloud(result.scan.stamp, frame);
  pipeline_->addScan(result.scan);
}

bool LioNode::admit(const InputVerdict& verdict) {
  if (!verdict.note.empty()) ROS_WARN_STREAM("pointwise_lio: " << verdict.note);
  switch (verdict.action) {
    case InputAction::kAccept:
      if (!verdict.message.empty()) {
        ROS_WARN_STREAM_THROTTLE(5.0, "pointwise_lio: " << verdict.message);
      }
      return true;
    case InputAction::kDrop:
      ROS_WARN_STREAM_THROTTLE(5.0, "pointwise_lio: " << verdict.message);
      return false;
    case InputAction::kReset:
      resetPipeline(verdict.message);
      return true;
  }
  return true;
}

}  // namespace pointwise_lio::ros1
