// InputMonitor: timing and frame checks of the IMU and LiDAR streams.
#include "pointwise_lio/ros/input_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace pointwise_lio::ros1 {
namespace {

constexpr double kRateWindowS = 1.0;  // stamp span over which the IMU rate is measured

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0) {
  char text[160];
  std::snprintf(text, sizeof(text), pattern, a, b, c);
  return text;
}

}  // namespace

InputMonitor::InputMonitor(InputMonitorConfig config) : config_(std::move(config)) {}

void InputMonitor::restart() {
  have_imu_ = false;
  have_cloud_ = false;
  window_count_ = 0;
  rate_low_ = false;
  counters_.imu_nominal_rate_hz = 0.0;
}

InputVerdict InputMonitor::checkImu(double stamp_s, const std::string& frame_id) {
  InputVerdict verdict = imuStep(stamp_s);
  if (verdict.action != InputAction::kDrop) {
    last_imu_s_ = stamp_s;
    have_imu_ = true;
  }
  verdict.note = checkFrame(frame_id, config_.imu_frame, "node/imu_frame", config_.imu_topic);
  return verdict;
}

InputVerdict InputMonitor::imuStep(double stamp_s) {
  InputVerdict verdict;
  if (!have_imu_) {
    window_start_s_ = stamp_s;
    window_count_ = 0;
    return verdict;
  }
  const double dt = stamp_s - last_imu_s_;
  const std::string& topic = config_.imu_topic;
  if (dt < -config_.clock_jump_back_s) {
    ++counters_.clock_jumps;
    verdict.action = InputAction::kReset;
    verdict.message =
        "clock jumped back by " + format("%.3f s", -dt) + " on " + topic +
        " (more than health/clock_jump_back = " + format("%.1f s", config_.clock_jump_back_s) +
        "): bag looped or sim time reset";
    return verdict;
  }
  if (dt <= 0.0) {
    ++counters_.imu_backwards;
    verdict.action = InputAction::kDrop;
    verdict.message =
        "IMU stamp on " + topic + " " +
        (dt == 0.0 ? std::string("repeated") : "went back by " + format("%.6f s", -dt)) +
        ": sample dropped (time must increase)";
    return verdict;
  }
  counters_.largest_imu_gap_s = std::max(counters_.largest_imu_gap_s, dt);
  if (dt > config_.imu_gap_reset_s) {
    ++counters_.imu_gap_resets;
    verdict.action = InputAction::kReset;
    verdict.message =
        "no IMU data on " + topic + " for " + format("%.2f s", dt) +
        " of stamps (more than health/max_imu_gap = " + format("%.1f s", config_.imu_gap_reset_s) +
        "): the state cannot be propagated that long";
    window_start_s_ = stamp_s;
    window_count_ = 0;
    return verdict;
  }
  if (dt > config_.imu_gap_warn_s) {
    ++counters_.imu_gaps;
    verdict.message =
        "IMU gap of " + format("%.3f s", dt) + " on " + topic +
        " (more than node/imu_gap_warn = " + format("%.2f s", config_.imu_gap_warn_s) +
        "): the state was propagated on the motion model alone";
    window_start_s_ = stamp_s;  // the rate is measured between gaps
    window_count_ = 0;
    return verdict;
  }
  measureRate(stamp_s, verdict);
  return verdict;
}

void InputMonitor::measureRate(double stamp_s, InputVerdict& verdict) {
  ++window_count_;
  const double span = stamp_s - window_start_s_;
  if (span < kRateWindowS) return;
  const double rate = window_count_ / span;
  window_start_s_ = stamp_s;
  window_count_ = 0;
  counters_.imu_rate_hz = rate;
  double& nominal = counters_.imu_nominal_rate_hz;
  if (nominal <= 0.0) {
    nominal = rate;
    return;
  }
  nominal = std::max(nominal, rate);
  const bool low = rate < config_.imu_rate_drop * nominal;
  if (low && !rate_low_) {
    ++counters_.imu_rate_drops;
    verdict.message = "IMU rate on " + config_.imu_topic + " dropped to " +
                      format("%.1f Hz", rate) + " (nominal " + format("%.1f Hz", nominal) +
                      ", below node/imu_rate_drop = " + format("%.2f", config_.imu_rate_drop) +
                      " of it): check the driver and the link";
  } else if (!low && rate_low_) {
    verdict.message = "IMU rate on " + config_.imu_topic + " recovered: " + format("%.1f Hz", rate);
  }
  rate_low_ = low;
}

InputVerdict InputMonitor::checkCloud(double stamp_s, const std::string& frame_id) {
  InputVerdict verdict;
  const std::string& topic = config_.lidar_topic;
  if (have_cloud_ && stamp_s < last_cloud_s_ - config_.clock_jump_back_s) {
    ++counters_.clock_jumps;
    verdict.action = InputAction::kReset;
    verdict.message =
        "clock jumped back by " + format("%.3f s", last_cloud_s_ - stamp_s) + " on " + topic +
        " (more than health/clock_jump_back = " + format("%.1f s", config_.clock_jump_back_s) +
        "): bag looped or sim time reset";
  } else if (have_cloud_ && stamp_s <= last_cloud_s_) {
    ++counters_.scans_backwards;
    verdict.action = InputAction::kDrop;
    verdict.message = "scan on " + topic + " stamped " + format("%.6f s", last_cloud_s_ - stamp_s) +
                      " before the previous one: dropped (time must increase)";
    return verdict;
  } else if (have_imu_ && std::abs(stamp_s - last_imu_s_) > config_.clock_mismatch_s) {
    ++counters_.scans_off_clock;
    verdict.action = InputAction::kDrop;
    verdict.message =
        "scan on " + topic + " stamped " + format("%+.3f s", stamp_s - last_imu_s_) +
        " from the latest IMU sample on " + config_.imu_topic +
        " (more than clock_mismatch_s = " + format("%.1f s", config_.clock_mismatch_s) +
        "): dropped";
    return verdict;
  }
  last_cloud_s_ = stamp_s;
  have_cloud_ = true;
  verdict.note = checkFrame(frame_id, config_.lidar_frame, "node/lidar_frame", topic);
  return verdict;
}

// A warning the first time a frame id differs from the configured one ("" afterwards).
std::string InputMonitor::checkFrame(const std::string& frame_id, const std::string& expected,
                                     const char* parameter, const std::string& topic) {
  if (!config_.check_frames || frame_id.empty() || frame_id == expected) return "";
  const std::string key = topic + " " + frame_id;
  if (!frames_warned_.insert(key).second) return "";
  const std::string pair =
      "'" + frame_id + "' on " + topic + " vs " + parameter + " '" + expected + "'";
  counters_.frames += (counters_.frames.empty() ? "" : "; ") + pair;
  return "frame_id " + pair + ": the node publishes its TF and extrinsic with " + parameter +
         ", so the messages' frame is not connected to it; set " + parameter + ": " + frame_id +
         " (or node/check_frames: false if the different name is intended)";
}

}  // namespace pointwise_lio::ros1
