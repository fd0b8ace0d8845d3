// Health of the Pipeline: divergence checks on the filter (finite state, covariance bounds,
// velocity bound, collapsing point matches, exploding residuals), time-anomaly limits for the
// input streams, and the report the ROS node turns into a diagnostic. ROS-free, no logging.
#pragma once

#include <cstddef>
#include <string>

#include "pointwise_lio/core/state.hpp"

namespace pointwise_lio::core {

struct HealthConfig {
  bool divergence_check = true;        ///< off: no divergence checks (time checks stay)
  double max_rotation_std_rad = 1.0;   ///< per axis
  double max_position_std_m = 100.0;   ///< per axis
  double max_velocity_std_m_s = 10.0;  ///< per axis
  double max_covariance_trace = 1e5;   ///< trace of the 24x24 covariance, mixed units
  double max_speed_m_s = 50.0;         ///< |v_world| above this is divergence
  /// A scan with at least `collapse_min_points` points to fuse whose fused share is below
  /// `collapse_fused_fraction` counts as collapsed; `collapse_scans` in a row are divergence.
  int collapse_min_points = 100;
  double collapse_fused_fraction = 0.05;
  int collapse_scans = 5;
  /// Median |point-to-plane residual| of a scan's matched points above this is divergence
  /// (sampled every `residual_sample_every`-th point, so it costs nothing measurable).
  double max_median_residual_m = 0.25;
  int residual_sample_every = 32;
  int max_restores = 10;               ///< restores without a healthy scan between; then reset
  double max_snapshot_age_s = 2.0;     ///< an older last-good state is not restored: reset
  // Time anomalies (seconds on the IMU clock).
  double max_imu_gap_s = 1.0;          ///< a longer gap between IMU samples: clean reset
  double clock_jump_back_s = 1.0;      ///< IMU time this far behind the newest: clock reset
  double max_scan_imu_offset_s = 2.0;  ///< scans farther than this from the IMU stream: dropped
  double min_imu_rate_hz = 50.0;       ///< a lower measured rate is reported (imu_rate_low)
  double max_imu_gyro_rad_s = 1000.0;  ///< |gyro| above: invalid sample (0: no check)
  double max_imu_accel_m_s2 = 1000.0;  ///< |accel| (after unit scaling) above: invalid (0: none)
  int max_queued_imu = 4000;           ///< oldest queued IMU samples dropped beyond this
  int max_queued_scans = 50;           ///< oldest pending scans dropped beyond this

  template <class V>
  void visit(V& v) {
    v("divergence_check", divergence_check, "", "detect divergence and restore / reset");
    v("max_rotation_std", max_rotation_std_rad, "rad", "rotation std bound per axis");
    v("max_position_std", max_position_std_m, "m", "position std bound per axis");
    v("max_velocity_std", max_velocity_std_m_s, "m/s", "velocity std bound per axis");
    v("max_covariance_trace", max_covariance_trace, "", "bound on the covariance trace");
    v("max_speed", max_speed_m_s, "m/s", "speed above this is divergence");
    v("collapse_min_points", collapse_min_points, "", "points a scan needs to judge collapse");
    v("collapse_fused_fraction", collapse_fused_fraction, "", "fused share below: collapsed");
    v("collapse_scans", collapse_scans, "", "collapsed scans in a row that are divergence");
    v("max_median_residual", max_median_residual_m, "m", "median |residual| bound per scan");
    v("residual_sample_every", residual_sample_every, "", "residual sampled every n points");
    v("max_restores", max_restores, "", "restores without a healthy scan before a reset");
    v("max_snapshot_age", max_snapshot_age_s, "s", "oldest last-good state that is restored");
    v("max_imu_gap", max_imu_gap_s, "s", "longer IMU gaps reset the estimator");
    v("clock_jump_back", clock_jump_back_s, "s", "IMU time jump back that resets");
    v("max_scan_imu_offset", max_scan_imu_offset_s, "s", "scans farther from IMU: dropped");
    v("min_imu_rate", min_imu_rate_hz, "Hz", "a lower IMU rate is reported");
    v("max_imu_gyro", max_imu_gyro_rad_s, "rad/s", "larger |gyro| is invalid (0: off)");
    v("max_imu_accel", max_imu_accel_m_s2, "m/s^2", "larger |accel| is invalid (0: off)");
    v("max_queued_imu", max_queued_imu, "", "IMU samples buffered at most");
    v("max_queued_scans", max_queued_scans, "", "scans buffered at most");
  }
  void validate() const;
};

enum class HealthFault {
  kNone,
  kStateNotFinite,
  kCovarianceNotFinite,
  kCovarianceBounds,
  kVelocityBound,
  kPointsCollapsed,
  kResidualsExploded,
  kImuGap,
  kClockJumpBack,
};
const char* toString(HealthFault fault);

/// What the pipeline did about a fault or an input anomaly.
enum class HealthAction {
  kRestored,      ///< last good state restored, map kept
  kReset,         ///< clean reset: map cleared, re-initialisation from the next IMU samples
  kScanRejected,  ///< a scan dropped (time far from the IMU stream, or buffer overflow)
};
const char* toString(HealthAction action);

struct HealthEvent {
  double t = 0.0;  ///< IMU-clock time of the event (s)
  HealthFault fault = HealthFault::kNone;
  HealthAction action = HealthAction::kRestored;
  std::string reason;  ///< human-readable, with the measured value
};

/// Running totals since construction (survive reset()); for the ROS diagnostic.
struct HealthReport {
  bool healthy = true;  ///< false while re-initialising after a reset or IMU rate low
  std::size_t divergences = 0;     ///< divergence faults detected
  std::size_t restores = 0;        ///< recovered by restoring the last good state
  std::size_t resets = 0;          ///< clean resets (any cause)
  std::size_t imu_gaps = 0;        ///< gaps > max_imu_gap (each a reset)
  std::size_t clock_jumps = 0;     ///< IMU clock jumped back (each a reset)
  std::size_t scans_rejected_time = 0;   ///< scan far from the IMU stream
  std::size_t scans_dropped_overflow = 0;
  std::size_t imu_dropped_overflow = 0;
  std::size_t imu_dropped_absurd = 0;    ///< finite but beyond max_imu_gyro / max_imu_accel
  std::size_t collapsed_scans_in_row = 0;
  double imu_rate_hz = 0.0;        ///< smoothed measured rate
  bool imu_rate_low = false;
  double last_median_residual_m = 0.0;
  HealthEvent last_event;          ///< the latest event (fault kNone: none yet)
};

/// A scan's match statistics, for the collapse and residual checks.
struct ScanMatchStats {
  std::size_t points_used = 0;
  std::size_t points_fused = 0;
  double median_abs_residual_m = 0.0;
  std::size_t residual_samples = 0;
};

/// Stateless checks plus the collapse counter.
class HealthMonitor {
 public:
  explicit HealthMonitor(const HealthConfig& config) : config_(config) {}
  /// Cheap check after every IMU sample: finite state and covariance diagonal, speed.
  HealthFault checkState(const State& x, const StateCovariance& P) const;
  /// Full covariance check (bounds, finiteness) once per scan.
  HealthFault checkCovariance(const StateCovariance& P) const;
  /// Updates the collapse counter; returns the fault of this scan (kNone when healthy).
  HealthFault checkScan(const ScanMatchStats& stats);
  std::size_t collapsedInRow() const { return collapsed_in_row_; }
  void clearHistory() { collapsed_in_row_ = 0; }
  /// One sentence with the offending value (for HealthEvent::reason).
  std::string describe(HealthFault fault, const State& x, const StateCovariance& P,
                       const ScanMatchStats& stats) const;

 private:
  HealthConfig config_;
  std::size_t collapsed_in_row_ = 0;
};

}  // namespace pointwise_lio::core
