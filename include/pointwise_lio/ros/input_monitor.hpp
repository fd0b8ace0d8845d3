// Node-level checks of the input streams' timing and frames, before anything reaches the
// pipeline: clock jumps back (a looped bag, a sim time reset), IMU stamps going back, IMU gaps,
// the IMU rate dropping, scans stamped far from the IMU stream, frame ids that differ from the
// configured frames. Master-free and log-free: every check returns a verdict with the message
// to log (naming the topic and the parameter); the node logs it throttled and acts on it.
#pragma once

#include <cstddef>
#include <set>
#include <string>

namespace pointwise_lio::ros1 {

struct InputMonitorConfig {
  std::string imu_topic = "/imu";
  std::string lidar_topic = "/points";
  std::string imu_frame = "imu_link";      ///< node/imu_frame
  std::string lidar_frame = "lidar_link";  ///< node/lidar_frame
  bool check_frames = true;                ///< node/check_frames
  double clock_jump_back_s = 1.0;          ///< health/clock_jump_back
  double imu_gap_warn_s = 0.1;             ///< node/imu_gap_warn
  double imu_gap_reset_s = 2.0;            ///< health/max_imu_gap
  double imu_rate_drop = 0.5;              ///< node/imu_rate_drop (fraction of the nominal rate)
  double clock_mismatch_s = 2.0;           ///< clock_mismatch_s
};

enum class InputAction {
  kAccept,  ///< feed it (message, when set, is a warning)
  kDrop,    ///< do not feed it; counted
  kReset,   ///< reset the pipeline (message is the reason), then feed it
};

struct InputVerdict {
  InputAction action = InputAction::kAccept;
  std::string message;  ///< what happened, "" when nothing to report (log it throttled)
  std::string note;     ///< a one-time remark (frame mismatch), "" usually (log it as it comes)
};

struct InputMonitorCounters {
  std::size_t clock_jumps = 0;       ///< stamps went back by more than clock_jump_back
  std::size_t imu_gap_resets = 0;    ///< gaps longer than imu_gap_reset
  std::size_t imu_gaps = 0;          ///< gaps longer than imu_gap_warn, shorter than the reset
  std::size_t imu_backwards = 0;     ///< IMU stamps not increasing (dropped)
  std::size_t imu_rate_drops = 0;    ///< times the rate fell below imu_rate_drop x nominal
  std::size_t scans_backwards = 0;   ///< scan stamps not increasing (dropped)
  std::size_t scans_off_clock = 0;   ///< scans stamped clock_mismatch_s away from the IMU
  double imu_rate_hz = 0.0;          ///< from the stamps of the last full second
  double imu_nominal_rate_hz = 0.0;  ///< highest such rate since the last reset
  double largest_imu_gap_s = 0.0;
  std::string frames;  ///< frame mismatches seen, "" when none
};

class InputMonitor {
 public:
  explicit InputMonitor(InputMonitorConfig config);
  /// An IMU sample's stamp (header or arrival time, s) and header frame_id.
  InputVerdict checkImu(double stamp_s, const std::string& frame_id);
  /// A scan's stamp (s) and header frame_id.
  InputVerdict checkCloud(double stamp_s, const std::string& frame_id);
  /// Forget the streams' history (after a pipeline reset); counters are kept.
  void restart();
  const InputMonitorCounters& counters() const { return counters_; }

 private:
  InputVerdict imuStep(double stamp_s);
  void measureRate(double stamp_s, InputVerdict& verdict);
  std::string checkFrame(const std::string& frame_id, const std::string& expected,
                         const char* parameter, const std::string& topic);

  InputMonitorConfig config_;
  InputMonitorCounters counters_;
  bool have_imu_ = false;
  bool have_cloud_ = false;
  double last_imu_s_ = 0.0;
  double last_cloud_s_ = 0.0;
  double window_start_s_ = 0.0;
  std::size_t window_count_ = 0;
  bool rate_low_ = false;
  std::set<std::string> frames_warned_;
};

}  // namespace pointwise_lio::ros1
