// RunnerBackend (runner_backend.hpp): the offline runner's synchronous back-end and its files.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "pointwise_lio/ros/file_io.hpp"
#include "pointwise_lio/ros/gps_adapter.hpp"
#include "runner_backend.hpp"

namespace pointwise_lio::ros1 {
namespace {

/// The odometry poses of one back-end segment (between pipeline resets), 64 B each in an
/// anonymous temporary file: memory stays constant however long the run is.
class PoseSpool {
 public:
  PoseSpool() : file_(std::tmpfile()) {
    if (!file_) throw std::runtime_error("cannot create a temporary file for the poses");
  }
  ~PoseSpool() { std::fclose(file_); }
  PoseSpool(const PoseSpool&) = delete;
  PoseSpool& operator=(const PoseSpool&) = delete;

  void add(const TumPose& pose) {
    if (std::fwrite(&pose, sizeof(pose), 1, file_) != 1) {
      throw std::runtime_error("cannot write the temporary pose file (disk full?)");
    }
  }
  /// Calls f(pose) for every pose in order, then empties the spool.
  template <class F>
  void drain(F&& f) {
    std::fflush(file_);
    std::rewind(file_);
    TumPose pose;
    while (std::fread(&pose, sizeof(pose), 1, file_) == 1) f(pose);
    std::fclose(file_);
    file_ = std::tmpfile();
    if (!file_) throw std::runtime_error("cannot create a temporary file for the poses");
  }

 private:
  std::FILE* file_;
};

Eigen::Isometry3d toIsometry(const TumPose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(pose.qw, pose.qx, pose.qy, pose.qz).normalized().matrix();
  T.translation() << pose.x, pose.y, pose.z;
  return T;
}

// The back-end's counters of one segment added to `to`.
void addCounters(RunnerBackendStats& to, const backend::BackendStats& s) {
  to.keyframes += s.keyframes;
  to.optimizations += s.optimizations;
  to.loop_candidates += s.loop.candidates_radius + s.loop.candidates_scan_context;
  to.loop_icp_runs += s.loop.icp_runs;
  to.gps_used += s.gps_fixes_used;
  to.gps_rejected += s.gps_fixes_rejected;
}

core::Odometry toOdometry(double t, const Eigen::Isometry3d& T_map_imu) {
  core::Odometry odometry;
  odometry.t = t;
  odometry.q_world_imu = Eigen::Quaterniond(T_map_imu.linear());
  odometry.p_world_imu = T_map_imu.translation();
  return odometry;
}

class RunnerBackendImpl final : public RunnerBackend {
 public:
  RunnerBackendImpl(backend::BackendConfig config, const std::string& output_dir)
      : dir_(output_dir),
        gps_(config.gps),
        backend_(synchronous(std::move(config))),
        corrected_(output_dir + "/trajectory_corrected.tum") {}

  void add(const core::ProcessOutput& output) override {
    const auto start = std::chrono::steady_clock::now();
    // A core reset starts a new odom frame: the poses before it are corrected by the graph
    // they belong to, then Backend::add() drops that graph (as it does on such an event).
    double t_reset = -1e300;
    for (const core::HealthEvent& event : output.health_events) {
      if (event.action == core::HealthAction::kReset) t_reset = std::max(t_reset, event.t);
    }
    if (t_reset > -1e300) {
      for (const core::Odometry& odometry : output.odometry) {
        if (odometry.t < t_reset) spool_.add(toTumPose(odometry));
      }
      restart();
    }
    for (const core::Odometry& odometry : output.odometry) {
      if (odometry.t >= t_reset) spool_.add(toTumPose(odometry));
    }
    backend_.add(output);
    elapsed_ += std::chrono::steady_clock::now() - start;
  }

  std::string addGps(const sensor_msgs::NavSatFix& msg, double stamp_override_s) override {
    ++gps_messages_;
    const GpsResult result = gps_.convert(msg, stamp_override_s);
    if (result.status == GpsStatus::kNoFix) ++gps_no_fix_;
    if (result.status == GpsStatus::kRefused) ++gps_refused_;
    if (result.status == GpsStatus::kFix) backend_.addGps(result.fix);
    return result.error;
  }

  void finish(RunnerBackendStats& stats) override;

 private:
  static backend::BackendConfig synchronous(backend::BackendConfig config) {
    config.threaded = false;  // deterministic
    return config;
  }
  /// Corrects and writes the segment's poses, keeps its loops and counters.
  void closeSegment();
  void restart() {
    closeSegment();
    addCounters(previous_, backend_.stats());
    backend_.reset();
    ++resets_;
  }

  std::string dir_;
  GpsAdapter gps_;
  backend::Backend backend_;
  TumStreamWriter corrected_;
  PoseSpool spool_;
  std::chrono::steady_clock::duration elapsed_{};
  std::string loops_csv_ = "match_id,query_id,fitness_rmse_m,overlap,source,query_time_s\n";
  RunnerBackendStats previous_;  ///< counters of the segments before the last reset
  std::size_t loops_ = 0;        ///< rows of loops_csv_
  std::size_t resets_ = 0;
  std::size_t gps_messages_ = 0, gps_no_fix_ = 0, gps_refused_ = 0;
  std::size_t corrected_poses_ = 0;
  double max_correction_m_ = 0.0;
};

void RunnerBackendImpl::closeSegment() {
  const backend::Backend& backend = backend_;
  spool_.drain([&](const TumPose& pose) {
    const Eigen::Isometry3d T_odom_imu = toIsometry(pose);
    const Eigen::Isometry3d T_map_imu = backend.correct(pose.t, T_odom_imu);
    corrected_.add(toOdometry(pose.t, T_map_imu));
    max_correction_m_ =
        std::max(max_correction_m_, (T_map_imu.translation() - T_odom_imu.translation()).norm());
    ++corrected_poses_;
  });
  std::vector<double> keyframe_t;
  for (const backend::CorrectedPose& pose : backend.keyframePoses()) {
    if (pose.id >= static_cast<int>(keyframe_t.size()))
      keyframe_t.resize(pose.id + 1, std::nan(""));
    if (pose.id >= 0) keyframe_t[pose.id] = pose.t;
  }
  char row[256];
  for (const backend::LoopClosure& loop : backend.loops()) {
    const bool known = loop.query_id >= 0 && loop.query_id < static_cast<int>(keyframe_t.size());
    std::snprintf(row, sizeof(row), "%d,%d,%.6f,%.4f,%s,%.9f\n", loop.match_id, loop.query_id,
                  loop.fitness_rmse_m, loop.overlap, loop.source.c_str(),
                  known ? keyframe_t[loop.query_id] : std::nan(""));
    loops_csv_ += row;
    ++loops_;
  }
}

void RunnerBackendImpl::finish(RunnerBackendStats& stats) {
  const auto start = std::chrono::steady_clock::now();
  closeSegment();
  corrected_.commit();
  const backend::Backend& backend = backend_;
  writePcd(dir_ + "/map_global.pcd", backend.globalMap());
  writeTextFile(dir_ + "/loops.csv", loops_csv_);
  elapsed_ += std::chrono::steady_clock::now() - start;
  const backend::BackendStats s = backend.stats();
  stats = previous_;
  addCounters(stats, s);
  stats.keyframe_points = s.keyframe_points;  // held at the end (earlier segments are dropped)
  stats.loops = loops_;
  stats.last_solve_ms = s.last_solve_ms;
  stats.backend_ms = std::chrono::duration<double, std::milli>(elapsed_).count();
  stats.gps_messages = gps_messages_;
  stats.gps_refused = gps_refused_;
  stats.gps_no_fix = gps_no_fix_;
  stats.resets = resets_;
  stats.corrected_poses = corrected_poses_;
  stats.max_correction_m = max_correction_m_;
}

}  // namespace

std::unique_ptr<RunnerBackend> makeRunnerBackend(backend::BackendConfig config,
                                                 const std::string& output_dir) {
  return std::make_unique<RunnerBackendImpl>(std::move(config), output_dir);
}

}  // namespace pointwise_lio::ros1
