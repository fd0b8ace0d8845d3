// Private state of the Pipeline (not installed): the filter, the map, the input buffers.
#pragma once

#include <deque>
#include <limits>
#include <memory>
#include <vector>

#include "pointwise_lio/core/filter.hpp"
#include "pointwise_lio/core/health.hpp"
#include "pointwise_lio/core/ikd_tree.hpp"
#include "pointwise_lio/core/imu_noise.hpp"
#include "pointwise_lio/core/initializer.hpp"
#include "pointwise_lio/core/lidar_update.hpp"
#include "pointwise_lio/core/pipeline.hpp"
#include "pointwise_lio/core/preprocess.hpp"

namespace pointwise_lio::core {

/// Running totals used to fill each ScanReport by difference.
struct FusionTotals {
  std::size_t imu_samples = 0;
  std::size_t saturated_gyro = 0;
  std::size_t saturated_accel = 0;
};

/// A preprocessed scan whose points are being fused in time order.
struct PendingScan {
  ScanReport report;
  std::vector<TimedPoint> points;  ///< sorted by time (IMU clock)
  std::size_t next = 0;            ///< first point not yet fused
  bool started = false;
  FusionTotals at_start;
  std::vector<Eigen::Vector3f> map_points;  ///< to insert when the scan is complete
  std::vector<double> abs_residuals;        ///< sampled |residual| of matched points (m)
  std::size_t divergences_at_start = 0;     ///< HealthReport::divergences when it started
  bool done() const { return next >= points.size(); }
  double nextTime() const {
    return done() ? std::numeric_limits<double>::infinity() : points[next].t;
  }
};

/// Moving-start bootstrap: the first scans are mapped with a velocity that is only a guess,
/// which warps the first map so that later scans cannot observe the velocity. The inputs of
/// that phase are kept; once a scan has been matched against the first map, the initial
/// velocity is corrected from the map-vs-IMU-only position difference and all inputs since the
/// start are fused again from scratch (see docs/ESTIMATOR.md, moving start).
struct Bootstrap {
  bool recording = true;  ///< inputs are being kept for a replay
  bool replay_requested = false;
  int iterations = 0;                                  ///< replays done so far
  Eigen::Vector3d v0_world = Eigen::Vector3d::Zero();  ///< initial velocity guess
  /// The guess whose check showed the smallest correction so far (moving start), and it.
  Eigen::Vector3d best_v0_world = Eigen::Vector3d::Zero();
  double best_correction = std::numeric_limits<double>::infinity();
  bool final_replay = false;   ///< replaying the best guess: the next check ends the bootstrap
  bool motion_seen = false;    ///< static start: the IMU left rest before the map check
  std::vector<ImuSample> imu;  ///< raw inputs since the start, in arrival order
  std::vector<Scan> scans;
  PointwiseEkf imu_only;  ///< same start, IMU samples only
  double imu_only_time = 0.0;
  double start_time = 0.0;  ///< filter start (s)
  /// Odometry of an undecided start: published only once the start stands (a replay would
  /// otherwise make the published track jump), dropped when the start is replayed.
  std::vector<Odometry> withheld;
};

/// The filter at the end of a healthy scan (time t).
struct Snapshot {
  bool valid = false;
  PointwiseEkf filter;
  double t = 0.0;  ///< s
};

/// What is restored on divergence: the state after the last-but-one healthy scan, confirmed by
/// the healthy scan after it (a fault that begins just before a scan ends is often caught only
/// during the next one, and the latest snapshot may already carry it).
struct LastGood {
  Snapshot confirmed;
  Snapshot candidate;
};

struct Pipeline::Impl {
  explicit Impl(const PipelineConfig& cfg);

  // Input ordering.
  void insertImu(const ImuSample& sample);
  ProcessOutput run(double horizon, bool flushing);
  double horizon() const;

  // The algorithm, one step each.
  void processImu(const ImuSample& sample, ProcessOutput& out);
  /// Feeds the online noise estimate; with imu/estimate_noise the filter uses its value.
  void learnImuNoise(const ImuSample& sample_si);
  void boostSaturatedAxes(const ImuUpdateResult& r);
  void processPointRun(PendingScan& scan, double t_end, ProcessOutput& out);
  void fusePointGroup(PendingScan& scan, ProcessOutput& out);
  void finishScan(PendingScan& scan, ProcessOutput& out);
  void moveMapWindow();
  Odometry odometry(double t) const;
  void startFilter();
  void checkBootstrap(const ScanReport& r);
  /// Static start still unchecked by the map: the check is over once the IMU leaves rest or
  /// init/static_check_span has passed (the start stood; nothing is replayed).
  void watchStaticStart(const ImuSample& sample);
  void requestReplay(const Eigen::Vector3d& v0_world, bool final_replay);
  void stopRecording();
  void record(const ImuSample& sample);
  void record(const Scan& scan);
  void followImuOnly(const ImuSample& sample, const Eigen::Vector3d& accel);
  /// A fresh Impl that has fused the old one's recorded inputs with its corrected v0.
  static std::unique_ptr<Impl> replayed(const Impl& old, bool flushing, ProcessOutput& out);
  /// A fresh Impl after a health reset: counters, health report and events carried over, and
  /// with `keep_imu` the IMU samples not fused yet (they re-initialise it).
  static std::unique_ptr<Impl> restarted(Impl& old, bool keep_imu);
  /// run() until no reset or bootstrap replay is pending; swaps `impl` for the new ones.
  static ProcessOutput runWithRecovery(std::unique_ptr<Impl>& impl, bool flushing);
  void acceptImu(const ImuSample& sample);
  void acceptScan(const Scan& scan);

  // Health (health_recovery.cpp): divergence checks, restore / reset, time anomalies.
  bool stateHealthy();  ///< after a filter step; restores or requests a reset when not
  HealthFault checkScanHealth(PendingScan& scan);  ///< at a scan's end; kNone: healthy
  void onDivergence(HealthFault fault, const std::string& reason);
  void requestReset(HealthFault fault, const std::string& reason);
  void addEvent(HealthFault fault, HealthAction action, const std::string& reason);
  bool imuGapTooLong(double t_next);  ///< requests a reset for a gap beyond the limit
  /// Drops points far from the IMU stream; true when none is left (the scan is rejected).
  bool dropPointsFarFromImu(std::vector<TimedPoint>& points, ScanReport& report);
  bool absurdImu(const ImuSample& sample) const;
  bool clockJumpedBack(double t) const;
  /// Keeps a sample far behind the newest; enough of them in a row confirm a clock jump.
  void holdJumpCandidate(const ImuSample& sample);
  void enforceQueueBounds();
  void updateImuRate(double t);
  void emitOdometry(ProcessOutput& out);
  /// Publishes the odometry withheld during the start once the start is decided.
  void releaseWithheld(ProcessOutput& out);
  void sampleResidual(PendingScan& scan, const State& before, const Eigen::Vector3d& p_lidar);

  PipelineConfig config;
  ProcessNoise noise;
  ImuMeasurementModel imu_model;
  ImuNoiseEstimator noise_estimator;
  PointUpdateConfig point_config;
  Extrinsic extrinsic;

  Initializer initializer;
  PointwiseEkf filter;
  IkdTree map;
  bool map_window_set = false;
  Box3 map_window;

  std::deque<ImuSample> imu_queue;         ///< sorted by time
  std::deque<PendingScan> scans;           ///< in arrival order
  std::vector<ScanReport> finished_early;  ///< scans with no points left to fuse
  double filter_time = -std::numeric_limits<double>::infinity();  ///< last fused time
  double max_imu_time = -std::numeric_limits<double>::infinity();
  double max_lidar_time = -std::numeric_limits<double>::infinity();
  FusionTotals totals;
  std::size_t points_since_odometry = 0;
  bool has_odometry = false;
  Odometry latest;
  InputCounters counters;
  std::vector<Neighbor> knn_scratch;
  Bootstrap bootstrap;

  HealthMonitor monitor;
  HealthReport health;
  LastGood last_good;
  int restores_in_row = 0;
  bool probation = false;  ///< restored: the next healthy scan is not mapped yet
  HealthFault last_divergence = HealthFault::kNone;
  bool reset_requested = false;
  double last_imu_time = -std::numeric_limits<double>::infinity();  ///< last IMU sample fused
  std::size_t residual_counter = 0;
  std::vector<HealthEvent> events;  ///< moved into the next ProcessOutput
  std::vector<ImuSample> jump_candidates;  ///< samples on a clock that may have jumped back
};

/// Thread CPU time in ms.
double threadCpuMs();

}  // namespace pointwise_lio::core
