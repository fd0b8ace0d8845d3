// LioNode with lidar/extrinsic_from_tf: the pipeline is built once TF holds
// node/imu_frame <- node/lidar_frame, and the node then publishes only the static transforms
// that cannot conflict with the tree it read (see docs/ROS_INTERFACE.md, "TF").
#include "pointwise_lio/ros/extrinsic_tf.hpp"
#include "pointwise_lio/ros/lio_node.hpp"

namespace pointwise_lio::ros1 {
bool LioNode::ensurePipeline() {
  if (pipeline_) return true;
  const ExtrinsicLookup lookup =
      lookupExtrinsic(*tf_buffer_, config_.imu_frame, config_.lidar_frame);
  if (!lookup.ok) {
    const std::string message =
        waitingForExtrinsicMessage(config_.imu_frame, config_.lidar_frame, lookup.error);
    ROS_WARN_STREAM_THROTTLE(5.0, "pointwise_lio: " << message);
    stats_.update([&](NodeStatsSnapshot& s) { s.init_message = message; });
    return false;
  }
  setExtrinsic(pipeline_config_.lidar, lookup.T_imu_lidar);
  try {
    pipeline_ = std::make_unique<core::Pipeline>(pipeline_config_);
  } catch (const std::exception& error) {
    ROS_ERROR_STREAM_THROTTLE(
        5.0, "pointwise_lio: the extrinsic from TF is not usable: " << error.what());
    return false;
  }
  ROS_INFO_STREAM("pointwise_lio: T_imu_lidar from TF " << config_.imu_frame << " <- "
                                                        << config_.lidar_frame << ": "
                                                        << describeTransform(lookup.T_imu_lidar));
  adoptTfTree();
  if (static_tf_broadcaster_) publishStaticTransforms();
  return true;
}

void LioNode::adoptTfTree() {
  std::string parent;
  if (!tf_buffer_->_getParent(config_.imu_frame, ros::Time(0), parent)) {
    // The IMU frame is a root of the tree we read: hanging it under the base frame cannot
    // conflict with anything.
    publish_base_imu_tf_ = true;
    return;
  }
  publish_base_imu_tf_ = false;  // a second parent would break the tree
  std::string error;
  if (tf_buffer_->canTransform(config_.base_frame, config_.imu_frame, ros::Time(0), &error)) {
    const ExtrinsicLookup base =
        lookupExtrinsic(*tf_buffer_, config_.base_frame, config_.imu_frame);
    if (base.ok) {
      T_base_imu_ = base.T_imu_lidar;  // here: base_frame <- imu_frame
      if (backend_) backend_->setBaseImu(T_base_imu_);
      ROS_INFO_STREAM("pointwise_lio: T_base_imu from TF "
                      << config_.base_frame << " <- " << config_.imu_frame << ": "
                      << describeTransform(T_base_imu_) << " (node/base_imu_* not used)");
      return;
    }
  }
  ROS_WARN_STREAM("pointwise_lio: " << config_.imu_frame << " already has the parent " << parent
                                    << " in TF but node/base_frame '" << config_.base_frame
                                    << "' is not connected to it: the odometry uses "
                                       "node/base_imu_* and base_frame -> imu_frame is not "
                                       "published (it would give "
                                    << config_.imu_frame
                                    << " a second parent); set node/base_frame to a frame of "
                                       "that tree");
}

}  // namespace pointwise_lio::ros1
