// LioNode monitoring: messages a user can act on when an input is silent, and diagnostics
// (diagnostic_updater) for inputs and the estimator. Runs on the ROS callback thread.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "pointwise_lio/ros/lio_node.hpp"

namespace pointwise_lio::ros1 {
namespace {

std::string vector3(const Eigen::Vector3d& v) {
  char text[96];
  std::snprintf(text, sizeof(text), "%.4g %.4g %.4g", v.x(), v.y(), v.z());
  return text;
}

constexpr double kSilenceWarningPeriodS = 5.0;
constexpr double kResubscribePeriodS = 2.0;

double steadySecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double silentFor(double last_s, double now_s) { return last_s < 0.0 ? now_s : now_s - last_s; }

// "topics carrying sensor_msgs/Imu: /a, /b" or a hint that none does; notes the wrong type when
// the subscribed topic exists with another one.
std::string describeCandidates(const std::string& topic, const std::vector<std::string>& types,
                               const std::string& own_namespace) {
  ros::master::V_TopicInfo topics;
  if (!ros::master::getTopics(topics)) return "the ROS master did not answer";
  std::vector<std::string> matches;
  std::string topic_type;
  for (const ros::master::TopicInfo& info : topics) {
    if (info.name == topic) topic_type = info.datatype;
    if (info.name.rfind(own_namespace + "/", 0) == 0) continue;  // our own outputs
    for (const std::string& type : types) {
      if (info.datatype == type) matches.push_back(info.name);
    }
  }
  std::ostringstream text;
  const bool right_type =
      std::find(types.begin(), types.end(), topic_type) != types.end();
  if (right_type) {
    text << topic << " is advertised but nothing arrives: is the driver or bag paused, or "
         << "use_sim_time set without a /clock? ";
  } else if (!topic_type.empty() && topic_type != "*") {
    text << topic << " is advertised as " << topic_type << "; ";
  }
  if (matches.empty()) {
    text << "no topic carries ";
    for (std::size_t i = 0; i < types.size(); ++i) text << (i ? " or " : "") << types[i];
    text << ": is the driver running?";
  } else {
    text << "topics of that type: ";
    for (std::size_t i = 0; i < matches.size(); ++i) text << (i ? ", " : "") << matches[i];
  }
  return text.str();
}

}  // namespace

void LioNode::watchdog(const ros::SteadyTimerEvent& /*event*/) {
  const double now_s = steadySecondsSince(start_time_);
  const NodeStatsSnapshot s = stats_.get();
  const double imu_silent_s = silentFor(s.last_imu_wall_s, now_s);
  const double cloud_silent_s = silentFor(s.last_cloud_wall_s, now_s);
  if (imu_silent_s > config_.input_timeout_s) {
    warnIfSilent("sensor_msgs/Imu", {"sensor_msgs/Imu"}, imu_sub_.getTopic(), imu_silent_s);
  }
  if (cloud_silent_s > config_.input_timeout_s) {
    warnIfSilent("point cloud",
                 {"sensor_msgs/PointCloud2", "livox_ros_driver/CustomMsg",
                  "livox_ros_driver2/CustomMsg"},
                 cloud_sub_.getTopic(), cloud_silent_s);
  }
  if (cloud_type_wrong_ && now_s - last_resubscribe_s_ > kResubscribePeriodS) {
    last_resubscribe_s_ = now_s;
    subscribeCloud();
  }
  // Diagnostics every second of steady time: Updater::update() waits for ROS time, which stalls
  // after a jump back (a looped bag with --clock).
  if (diagnostics_ && now_s - last_diagnostics_s_ >= 0.95) {
    last_diagnostics_s_ = now_s;
    diagnostics_->force_update();
  }
}

void LioNode::warnIfSilent(const char* type_name, const std::vector<std::string>& types,
                           const std::string& topic, double silent_s) {
  const double now_s = steadySecondsSince(start_time_);
  auto it = last_silence_warning_s_.find(topic);
  if (it != last_silence_warning_s_.end() && now_s - it->second < kSilenceWarningPeriodS) return;
  last_silence_warning_s_[topic] = now_s;
  ROS_WARN("pointwise_lio: no %s on %s for %.1f s (%s)", type_name, topic.c_str(), silent_s,
           describeCandidates(topic, types, pnh_.getNamespace()).c_str());
}

void LioNode::diagnoseInputs(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const NodeStatsSnapshot s = stats_.get();
  const double now_s = steadySecondsSince(start_time_);
  const double dt = std::max(1e-3, now_s - diag_prev_wall_s_);
  const double imu_rate = (s.imu_received - diag_prev_imu_) / dt;
  const double cloud_rate = (s.clouds_received - diag_prev_clouds_) / dt;
  diag_prev_imu_ = s.imu_received;
  diag_prev_clouds_ = s.clouds_received;
  diag_prev_wall_s_ = now_s;
  const double imu_silent_s = silentFor(s.last_imu_wall_s, now_s);
  const double cloud_silent_s = silentFor(s.last_cloud_wall_s, now_s);
  const std::size_t imu_dropped = queue_.droppedImu();
  const std::size_t scans_dropped = queue_.droppedClouds();

  using diagnostic_msgs::DiagnosticStatus;
  if (!s.clock_message.empty()) {
    status.summary(DiagnosticStatus::ERROR, s.clock_message);
  } else if (imu_silent_s > config_.input_timeout_s || cloud_silent_s > config_.input_timeout_s) {
    status.summary(DiagnosticStatus::WARN, imu_silent_s > config_.input_timeout_s
                                               ? "no IMU data on " + input_config_.imu_topic
                                               : "no cloud on " + input_config_.lidar_topic);
  } else if (s.clouds_refused > 0 || s.imu_refused > 0 || imu_dropped + scans_dropped > 0 ||
             s.monitor.imu_backwards + s.monitor.scans_backwards + s.monitor.scans_off_clock > 0) {
    status.summary(DiagnosticStatus::WARN, "some input was refused or dropped (see values)");
  } else {
    status.summary(DiagnosticStatus::OK, "receiving IMU and clouds");
  }
  status.add("IMU topic", input_config_.imu_topic);
  status.add("LiDAR topic", input_config_.lidar_topic);
  status.addf("IMU rate (Hz)", "%.1f", imu_rate);
  status.addf("LiDAR rate (Hz)", "%.2f", cloud_rate);
  status.addf("time since last IMU (s)", "%.2f", imu_silent_s);
  status.addf("time since last scan (s)", "%.2f", cloud_silent_s);
  status.add("IMU messages received", s.imu_received);
  status.add("clouds received", s.clouds_received);
  status.add("IMU dropped (queue full)", imu_dropped);
  status.add("scans dropped (queue full)", scans_dropped);
  status.add("IMU refused", s.imu_refused);
  status.add("clouds refused", s.clouds_refused);
  status.add("last cloud error", s.last_cloud_error);
  status.add("IMU dropped late (out of order)", s.pipeline.imu_dropped_out_of_order);
  status.add("points dropped late", s.pipeline.points_dropped_late);
  status.add("points dropped invalid", s.pipeline.points_dropped_invalid);
  status.add("point times", s.cloud_decision);
  status.add("clock", s.clock_message.empty() ? "IMU and LiDAR stamps agree" : s.clock_message);
  const InputMonitorCounters& m = s.monitor;
  status.addf("IMU rate from stamps (Hz)", "%.1f", m.imu_rate_hz);
  status.addf("IMU nominal rate (Hz)", "%.1f", m.imu_nominal_rate_hz);
  status.add("IMU rate drops", m.imu_rate_drops);
  status.addf("largest IMU gap (s)", "%.3f", m.largest_imu_gap_s);
  status.add("IMU gaps (warned)", m.imu_gaps);
  status.add("IMU gaps (reset)", m.imu_gap_resets);
  status.add("IMU stamps going back (dropped)", m.imu_backwards);
  status.add("scan stamps going back (dropped)", m.scans_backwards);
  status.add("scans off the IMU clock (dropped)", m.scans_off_clock);
  status.add("clock jumps back (reset)", m.clock_jumps);
  status.add("frames", m.frames.empty() ? "as configured" : m.frames);
}

void LioNode::diagnoseEstimator(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const NodeStatsSnapshot s = stats_.get();
  using diagnostic_msgs::DiagnosticStatus;
  if (s.init_failed) {
    status.summary(DiagnosticStatus::ERROR, "initialisation failed: " + s.init_message);
  } else if (!s.initialized && s.resets > 0) {
    status.summary(DiagnosticStatus::WARN, "re-initialising after a reset (" +
                                               s.last_reset_reason + "): " + s.init_message);
  } else if (!s.initialized) {
    status.summary(DiagnosticStatus::WARN, "initialising: " + s.init_message);
  } else if (!s.health.healthy) {
    status.summary(DiagnosticStatus::WARN, "estimator health: " + s.health.last_event.reason);
  } else if (s.scans_processed > 0 && s.last_points_fused == 0) {
    status.summary(DiagnosticStatus::WARN, "last scan fused no point (degenerate scene?)");
  } else {
    status.summary(DiagnosticStatus::OK, "tracking");
  }
  status.add("initialisation", s.init_message);
  status.add("IMU noise per sample (gyro rad/s | accel m/s^2, x y z)",
             vector3(s.imu_noise.gyro) + " | " + vector3(s.imu_noise.accel));
  status.add("resets", s.resets);
  status.add("last reset reason", s.last_reset_reason);
  status.add("odometry not published (non-finite)", s.odometry_non_finite);
  const core::HealthReport& h = s.health;
  status.add("health", h.healthy ? "healthy" : "not healthy (re-initialising or IMU rate low)");
  status.add("divergences detected", h.divergences);
  status.add("last good state restored", h.restores);
  status.add("estimator resets (core)", h.resets);
  status.add("core: IMU gaps / clock jumps", std::to_string(h.imu_gaps) + " / " +
                                                 std::to_string(h.clock_jumps));
  status.add("core: scans rejected (time / overflow)",
             std::to_string(h.scans_rejected_time) + " / " +
                 std::to_string(h.scans_dropped_overflow));
  status.add("core: IMU dropped (absurd / overflow)", std::to_string(h.imu_dropped_absurd) +
                                                          " / " +
                                                          std::to_string(h.imu_dropped_overflow));
  status.addf("median |residual|, last scan (m)", "%.3f", h.last_median_residual_m);
  status.add("last health event",
             h.last_event.fault == core::HealthFault::kNone && h.last_event.reason.empty()
                 ? std::string("none")
                 : std::string(core::toString(h.last_event.fault)) + ", " +
                       core::toString(h.last_event.action) + ": " + h.last_event.reason);
  status.add("scans processed", s.scans_processed);
  status.add("saturated gyro channel-samples", s.saturated_gyro_channels);
  status.add("saturated accel channel-samples", s.saturated_accel_channels);
  status.add("points used (last scan)", s.last_points_used);
  status.add("effective points (last scan)", s.last_points_fused);
  status.add("map points", s.map_size);
  status.addf("CPU per scan, last (ms)", "%.2f", s.last_cpu_ms);
  status.addf("CPU per scan, mean (ms)", "%.2f",
              s.scans_processed ? s.sum_cpu_ms / s.scans_processed : 0.0);
  status.addf("CPU per scan, max (ms)", "%.2f", s.max_cpu_ms);
}

}  // namespace pointwise_lio::ros1
