// T_imu_lidar from a TF buffer.
#include "pointwise_lio/ros/extrinsic_tf.hpp"

#include <rosbag/view.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <sstream>
#include <vector>

namespace pointwise_lio::ros1 {

ExtrinsicLookup lookupExtrinsic(const tf2::BufferCore& buffer, const std::string& imu_frame,
                                const std::string& lidar_frame) {
  ExtrinsicLookup result;
  try {
    // target = imu_frame, source = lidar_frame: maps points from the LiDAR into the IMU frame.
    const geometry_msgs::TransformStamped msg =
        buffer.lookupTransform(imu_frame, lidar_frame, ros::Time(0));
    result.T_imu_lidar = tf2::transformToEigen(msg);
    result.T_imu_lidar.linear() =
        Eigen::Quaterniond(result.T_imu_lidar.rotation()).normalized().toRotationMatrix();
    result.ok = result.T_imu_lidar.matrix().allFinite();
    if (!result.ok) result.error = "the transform holds NaN or Inf";
  } catch (const tf2::TransformException& error) {
    std::vector<std::string> frames;
    buffer._getFrameStrings(frames);
    std::string known;
    for (const std::string& frame : frames) known += (known.empty() ? "" : ", ") + frame;
    result.error = std::string(error.what()) +
                   " (frames in TF: " + (known.empty() ? std::string("none") : known) + ")";
  }
  return result;
}

void setExtrinsic(core::LidarConfig& lidar, const Eigen::Isometry3d& T_imu_lidar) {
  const Eigen::Vector3d t = T_imu_lidar.translation();
  lidar.extrinsic_translation = {t.x(), t.y(), t.z()};
  lidar.extrinsic_rotation.assign(9, 0.0);
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(lidar.extrinsic_rotation.data()) =
      T_imu_lidar.linear();
}

std::string describeTransform(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  std::ostringstream text;
  text << "translation [" << T.translation().transpose() << "] m, quaternion xyzw [" << q.x() << " "
       << q.y() << " " << q.z() << " " << q.w() << "]";
  return text.str();
}

std::size_t loadStaticTf(const rosbag::Bag& bag, tf2::BufferCore& buffer) {
  std::size_t transforms = 0;
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf_static"}));
  for (const rosbag::MessageInstance& m : view) {
    const auto msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;
    for (const auto& transform : msg->transforms) {
      if (buffer.setTransform(transform, "bag /tf_static", true)) ++transforms;
    }
  }
  return transforms;
}

std::string waitingForExtrinsicMessage(const std::string& imu_frame, const std::string& lidar_frame,
                                       const std::string& error) {
  return "waiting for static TF " + imu_frame + " <- " + lidar_frame + " (T_imu_lidar: parent " +
         imu_frame + ", child " + lidar_frame +
         "; publish it on /tf_static, or set lidar/extrinsic_* and lidar/extrinsic_from_tf: "
         "false): " +
         error;
}

}  // namespace pointwise_lio::ros1
