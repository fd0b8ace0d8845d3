// Offline runner: reads a bag through the rosbag C++ API (no master), feeds the same adapters and
// core::Pipeline the node uses, as fast as the CPU allows, and writes DIR/trajectory.tum,
// DIR/map.pcd and DIR/stats.json; with backend/enable: true also (back-end synchronous, so the
// run is deterministic) DIR/trajectory_corrected.tum, DIR/map_global.pcd and DIR/loops.csv.
// Executable `run_bag` (src/nodes/offline_runner.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace pointwise_lio::ros1 {

struct RunnerOptions {
  std::string bag_path;
  std::vector<std::string> config_files;  ///< merged in order, later wins
  std::vector<std::string> overrides;     ///< "name=value", applied after the files
  std::string output_dir;
  bool quiet = false;                     ///< no parameter listing / progress
  /// "": run the bag; "text" or "markdown": print the resolved parameters and exit (no bag
  /// needed), e.g. to check a config or to regenerate docs/PARAMETERS.md.
  std::string print_params;
};

/// Parses `run_bag --bag FILE --config A.yaml [--config B.yaml ...] --output DIR [--set k=v ...]
/// [--quiet]`. Throws std::invalid_argument with a usage message on bad arguments.
RunnerOptions parseRunnerArgs(int argc, const char* const* argv);
std::string runnerUsage();

/// The back-end's figures (backend/enable: true), "backend" in stats.json.
struct RunnerBackendStats {
  std::size_t keyframes = 0;
  std::size_t keyframe_points = 0;     ///< points the keyframes hold (12 B each)
  std::size_t loops = 0;               ///< accepted loop closures (rows of loops.csv)
  std::size_t loop_candidates = 0;     ///< radius + Scan Context candidates
  std::size_t loop_icp_runs = 0;
  std::size_t optimizations = 0;
  double last_solve_ms = 0.0;
  double backend_ms = 0.0;             ///< wall time inside the back-end (synchronous here)
  std::size_t gps_messages = 0;        ///< NavSatFix messages read
  std::size_t gps_used = 0;            ///< fixes in the graph
  std::size_t gps_rejected = 0;        ///< fixes the back-end did not use (sigma, no pose, ...)
  std::size_t gps_refused = 0;         ///< messages with a bad field (warnings name it)
  std::size_t gps_no_fix = 0;          ///< status NO_FIX, ignored
  std::size_t resets = 0;              ///< pipeline resets: the back-end started again
  std::size_t corrected_poses = 0;     ///< lines of trajectory_corrected.tum
  double max_correction_m = 0.0;       ///< largest |p_corrected - p_odometry| over those poses
};

struct RunnerStats {
  std::size_t scans = 0;
  std::size_t scans_refused = 0;       ///< adapter errors
  std::size_t points = 0;              ///< points handed to the pipeline
  std::size_t points_fused = 0;
  std::size_t imu_samples = 0;
  std::size_t imu_refused = 0;
  std::size_t odometry = 0;            ///< poses written
  std::size_t saturated_gyro_channels = 0;
  std::size_t saturated_accel_channels = 0;
  double cpu_seconds = 0.0;            ///< process CPU time of the whole run
  double wall_seconds = 0.0;
  double duration_s = 0.0;             ///< data duration (first to last message)
  double real_time_factor = 0.0;       ///< duration_s / wall_seconds
  double scan_cpu_ms_p50 = 0.0;
  double scan_cpu_ms_p95 = 0.0;
  double scan_cpu_ms_max = 0.0;
  double peak_rss_mb = 0.0;            ///< VmHWM at the end (after writing map.pcd)
  std::vector<double> scan_cpu_ms;     ///< per processed scan, in processing order
  std::vector<double> scan_stamps;     ///< header stamp (s) of each scan in scan_cpu_ms
  std::size_t map_points = 0;
  std::string init_status;             ///< core InitStatus message
  /// Per-axis IMU noise per sample the filter used at the end (learned or configured).
  std::array<double, 3> imu_gyro_noise_rad_s{};
  std::array<double, 3> imu_accel_noise_m_s2{};
  /// LiDAR-IMU time offset at the end: lidar/time_offset and the online estimate on top of it
  /// (filter/estimate_time_offset; 0 and 0 when not estimated).
  double time_offset_configured_s = 0.0;
  double time_offset_estimated_s = 0.0;
  double time_offset_std_s = 0.0;
  std::string cloud_decision;          ///< how point times were read
  std::string clock_message;           ///< clock mismatch diagnosis ("" when none)
  std::vector<std::string> warnings;   ///< distinct adapter warnings / errors (first of each)
  bool backend_enabled = false;        ///< backend/enable: the outputs below were written
  RunnerBackendStats backend;
};

/// Writes stats as JSON text.
std::string statsToJson(const RunnerStats& stats);
/// One paragraph for the terminal.
std::string statsSummary(const RunnerStats& stats, const std::string& output_dir);

class OfflineRunner {
 public:
  /// Loads and validates the configuration (throws ParamError / core::ConfigError).
  explicit OfflineRunner(RunnerOptions options);
  ~OfflineRunner();
  /// The resolved parameters, one per line.
  std::string parameterListing() const;
  /// The same as a Markdown table: | parameter | value | unit | meaning |.
  std::string parameterTable() const;
  /// Runs the bag and writes the outputs; throws std::runtime_error (missing topic with the
  /// topics present, unreadable bag, write failure).
  RunnerStats run();

 private:
  struct Impl;
  Impl* impl_;
};

/// main() of run_bag: returns the process exit code; prints errors to stderr.
int runBagMain(int argc, const char* const* argv);

}  // namespace pointwise_lio::ros1
