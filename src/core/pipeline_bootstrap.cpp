// Moving-start bootstrap of the Pipeline: initial velocity from the first map match, then a
// replay of all inputs since the start with the corrected velocity (docs/ESTIMATOR.md).
#include <algorithm>
#include <limits>

#include "pipeline_impl.hpp"

namespace pointwise_lio::core {
namespace {
constexpr int kMaxReplays = 4;                  ///< replays of the bootstrap at most
constexpr double kConvergedVelocity = 0.05;     ///< m/s; a smaller correction ends the bootstrap
constexpr double kMaxBootstrapSpan = 5.0;       ///< s after the start; then recording stops
constexpr std::size_t kMaxRecordedScans = 100;  ///< e.g. no IMU data: then recording stops
}  // namespace

void Pipeline::Impl::startFilter() {
  State x = initializer.state();
  x.v_world = bootstrap.v0_world;
  filter.reset(x, initializer.covariance());
  filter_time = initializer.time();
  bootstrap.start_time = filter_time;
  if (initializer.status().static_start) {
    stopRecording();
    return;
  }
  bootstrap.imu_only.reset(x, initializer.covariance());
  bootstrap.imu_only_time = filter_time;
}

void Pipeline::Impl::record(const ImuSample& sample) {
  if (bootstrap.recording) bootstrap.imu.push_back(sample);
}

void Pipeline::Impl::record(const Scan& scan) {
  if (!bootstrap.recording) return;
  if (bootstrap.scans.size() >= kMaxRecordedScans) return stopRecording();
  bootstrap.scans.push_back(scan);
}

void Pipeline::Impl::stopRecording() {
  bootstrap.recording = false;
  bootstrap.replay_requested = false;
  std::vector<ImuSample>().swap(bootstrap.imu);
  std::vector<Scan>().swap(bootstrap.scans);
}

// Called after each IMU sample once the filter runs: the IMU-only twin follows it.
void Pipeline::Impl::followImuOnly(const ImuSample& sample, const Eigen::Vector3d& accel) {
  if (!bootstrap.recording) return;
  if (sample.t - bootstrap.start_time > kMaxBootstrapSpan) return stopRecording();
  bootstrap.imu_only.propagate(std::max(0.0, sample.t - bootstrap.imu_only_time), noise);
  bootstrap.imu_only_time = std::max(bootstrap.imu_only_time, sample.t);
  bootstrap.imu_only.updateImu(sample.gyro_imu, accel, imu_model);
}

// After a scan mostly matched against the first map, the map-based position differs from the
// IMU-only one by about dv * scan duration, dv being the error of the initial velocity guess
// (the first map is warped by dv * t, so the match only sees the jump between scans).
void Pipeline::Impl::checkBootstrap(const ScanReport& r) {
  if (!bootstrap.recording || r.points_fused <= r.points_mapped_only) return;
  const double duration = r.t_last - r.t_first;
  if (!(duration > 0.0)) return;
  bootstrap.imu_only.propagate(std::max(0.0, filter_time - bootstrap.imu_only_time), noise);
  bootstrap.imu_only_time = std::max(bootstrap.imu_only_time, filter_time);
  const Eigen::Vector3d dv =
      (filter.state().p_world_imu - bootstrap.imu_only.state().p_world_imu) / duration;
  if (dv.norm() < kConvergedVelocity || bootstrap.iterations >= kMaxReplays) {
    return stopRecording();
  }
  bootstrap.v0_world += dv;
  ++bootstrap.iterations;
  bootstrap.replay_requested = true;
}

std::unique_ptr<Pipeline::Impl> Pipeline::Impl::replayed(const Impl& old, bool flushing) {
  auto next = std::make_unique<Impl>(old.config);
  next->bootstrap.v0_world = old.bootstrap.v0_world;
  next->bootstrap.iterations = old.bootstrap.iterations;
  next->bootstrap.imu = old.bootstrap.imu;
  next->bootstrap.scans = old.bootstrap.scans;
  for (const ImuSample& s : next->bootstrap.imu) next->acceptImu(s);
  for (const Scan& s : next->bootstrap.scans) next->acceptScan(s);
  // The replay's outputs repeat times already reported: they are dropped.
  next->run(flushing ? std::numeric_limits<double>::infinity() : next->horizon(), flushing);
  return next;
}

}  // namespace pointwise_lio::core
