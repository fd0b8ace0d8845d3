// Pipeline: input buffering and time ordering. The fusion steps are in pipeline_steps.cpp.
#include "pointwise_lio/core/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>

#include "pipeline_impl.hpp"
#include "pointwise_lio/core/preprocess.hpp"

namespace pointwise_lio::core {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

namespace {
ImuNoise configuredNoise(const ImuConfig& c) {
  ImuNoise n;
  n.gyro.setConstant(c.gyro_noise_rad_s);
  n.accel.setConstant(c.accel_noise_m_s2);
  return n;
}
ImuNoiseEstimatorConfig noiseEstimatorConfig(const ImuConfig& c) {
  ImuNoiseEstimatorConfig e;
  e.window_s = c.noise_window_s;
  return e;
}
}  // namespace

Pipeline::Impl::Impl(const PipelineConfig& cfg)
    : config(cfg),
      noise_estimator(noiseEstimatorConfig(cfg.imu), configuredNoise(cfg.imu)),
      initializer(cfg.imu, cfg.init),
      map(cfg.map.tree),
      monitor(cfg.health) {
  noise.omega = cfg.filter.omega_process_noise;
  noise.acc = cfg.filter.acc_process_noise;
  noise.bg_walk = cfg.imu.gyro_bias_walk;
  noise.ba_walk = cfg.imu.accel_bias_walk;
  imu_model.gyro_noise = configuredNoise(cfg.imu).gyro;
  imu_model.accel_noise = configuredNoise(cfg.imu).accel;
  const bool check = cfg.imu.saturation_check;
  imu_model.saturated_bound = cfg.imu.saturation_bound;
  imu_model.gyro_limit = (check && cfg.imu.gyro_range_rad_s > 0.0)
                             ? cfg.imu.saturation_margin * cfg.imu.gyro_range_rad_s
                             : 0.0;
  imu_model.accel_limit = (check && cfg.imu.accel_range_m_s2 > 0.0)
                              ? cfg.imu.saturation_margin * cfg.imu.accel_range_m_s2
                              : 0.0;
  point_config.knn = cfg.filter.knn;
  point_config.max_neighbor_distance_m = cfg.filter.max_neighbor_distance_m;
  point_config.plane_threshold_m = cfg.filter.plane_threshold_m;
  point_config.max_residual_m = cfg.filter.max_residual_m;
  point_config.residual_gate_sigma = cfg.filter.residual_gate_sigma;
  point_config.point_noise_m = cfg.lidar.point_noise_m;
  extrinsic.R_imu_lidar = cfg.lidar.R_imu_lidar();
  extrinsic.p_imu_lidar = cfg.lidar.p_imu_lidar();
}

void Pipeline::Impl::insertImu(const ImuSample& sample) {
  // Usually appended; an out-of-order sample is inserted at its place.
  auto pos = imu_queue.end();
  while (pos != imu_queue.begin() && std::prev(pos)->t > sample.t) --pos;
  imu_queue.insert(pos, sample);
  max_imu_time = std::max(max_imu_time, sample.t);
}

double Pipeline::Impl::horizon() const {
  // Hold IMU data back until LiDAR data covers the same time, but not longer than the wait.
  return std::max(std::min(max_lidar_time, max_imu_time), max_imu_time - config.max_lidar_wait_s);
}

ProcessOutput Pipeline::Impl::run(double horizon_time, bool flushing) {
  ProcessOutput out;
  out.scans.swap(finished_early);
  // Points are not fused past a gap in the IMU data longer than health/max_imu_gap.
  const bool running = initializer.initialized() && std::isfinite(last_imu_time);
  const double gap_limit = running ? last_imu_time + config.health.max_imu_gap_s : kInf;
  const double point_limit =
      std::min(gap_limit, flushing ? kInf : std::min(horizon_time, max_imu_time));
  while (!reset_requested) {
    PendingScan* next_scan = nullptr;
    for (PendingScan& s : scans) {
      if (!s.done() && (next_scan == nullptr || s.nextTime() < next_scan->nextTime())) {
        next_scan = &s;
      }
    }
    const double t_point = next_scan ? next_scan->nextTime() : kInf;
    const double t_imu = imu_queue.empty() ? kInf : imu_queue.front().t;
    const bool point_ready = next_scan != nullptr && t_point <= point_limit;
    if (!imu_queue.empty() && t_imu <= horizon_time && (t_imu <= t_point || !point_ready)) {
      if (imuGapTooLong(t_imu)) break;
      processImu(imu_queue.front(), out);
      imu_queue.pop_front();
    } else if (point_ready) {
      processPointRun(*next_scan, std::min(point_limit, std::nextafter(t_imu, -kInf)), out);
    } else {
      break;
    }
  }
  scans.erase(
      std::remove_if(scans.begin(), scans.end(), [](const PendingScan& s) { return s.done(); }),
      scans.end());
  releaseWithheld(out);
  out.health_events.swap(events);
  return out;
}

void Pipeline::Impl::acceptImu(const ImuSample& sample) {
  InputCounters& c = counters;
  ++c.imu_received;
  if (!std::isfinite(sample.t) || !sample.gyro_imu.allFinite() || !sample.accel_imu.allFinite()) {
    ++c.imu_dropped_invalid;
    return;
  }
  if (absurdImu(sample)) {
    ++c.imu_dropped_invalid;
    ++health.imu_dropped_absurd;
    return;
  }
  if (clockJumpedBack(sample.t)) {
    ++c.imu_dropped_out_of_order;  // until confirmed as a clock jump
    return holdJumpCandidate(sample);
  }
  jump_candidates.clear();  // a stray old sample, not a new clock: it stays dropped
  if (sample.t < filter_time) {
    ++c.imu_dropped_out_of_order;
    return;
  }
  insertImu(sample);
  enforceQueueBounds();
}

void Pipeline::Impl::acceptScan(const Scan& scan) {
  const double cpu_start = threadCpuMs();
  Impl& impl = *this;
  ++impl.counters.scans_received;
  PreprocessResult pre = preprocessScan(scan, impl.config.lidar);
  impl.counters.points_dropped_invalid += pre.points_invalid;
  PendingScan pending;
  ScanReport& r = pending.report;
  r.stamp = scan.stamp;
  r.t_first = pre.t_first;
  r.t_last = pre.t_last;
  r.points_in = pre.points_in;
  r.points_filtered = pre.points_filtered;
  const double t_fused = impl.filter_time;
  const auto late = std::partition_point(pre.points.begin(), pre.points.end(),
                                         [t_fused](const TimedPoint& p) { return p.t < t_fused; });
  r.points_late = static_cast<std::size_t>(late - pre.points.begin());
  impl.counters.points_dropped_late += r.points_late;
  pending.points.assign(late, pre.points.end());
  const std::size_t kept = pending.points.size();
  const bool rejected = kept > 0 && dropPointsFarFromImu(pending.points, r);
  r.points_used = pending.points.size();
  if (pre.points_in > pre.points_invalid && !rejected) {
    const double t_last = pending.points.size() == kept ? r.t_last : pending.points.back().t;
    impl.max_lidar_time = std::max(impl.max_lidar_time, t_last);
  }
  r.cpu_ms = threadCpuMs() - cpu_start;
  if (pending.points.empty()) {
    r.map_size = impl.map.size();
    impl.finished_early.push_back(std::move(r));
  } else {
    impl.scans.push_back(std::move(pending));
    enforceQueueBounds();
  }
}

Pipeline::Pipeline(PipelineConfig config) {
  config.validate();
  config.health.validate();
  impl_ = std::make_unique<Impl>(config);
}

Pipeline::~Pipeline() = default;

void Pipeline::addImu(const ImuSample& sample) {
  impl_->record(sample);
  impl_->acceptImu(sample);
  if (!impl_->reset_requested) return;
  // The IMU clock jumped back (acceptImu confirmed it): start again on the new clock.
  std::vector<ImuSample> new_clock;
  new_clock.swap(impl_->jump_candidates);
  impl_->counters.imu_dropped_out_of_order -= new_clock.size();
  impl_ = Impl::restarted(*impl_, false);
  for (const ImuSample& s : new_clock) {
    impl_->record(s);
    impl_->insertImu(s);
  }
}

void Pipeline::addScan(const Scan& scan) {
  impl_->record(scan);
  impl_->acceptScan(scan);
}

ProcessOutput Pipeline::process() { return Impl::runWithRecovery(impl_, false); }

ProcessOutput Pipeline::flush() { return Impl::runWithRecovery(impl_, true); }

void Pipeline::reset() {
  const PipelineConfig config = impl_->config;
  const HealthReport health = impl_->health;
  impl_ = std::make_unique<Impl>(config);
  impl_->health = health;
}

const InitStatus& Pipeline::initStatus() const { return impl_->initializer.status(); }
const InputCounters& Pipeline::inputCounters() const { return impl_->counters; }
const HealthReport& Pipeline::health() const { return impl_->health; }
bool Pipeline::hasOdometry() const { return impl_->has_odometry; }
Odometry Pipeline::latestOdometry() const { return impl_->latest; }
std::vector<Eigen::Vector3f> Pipeline::mapPoints() const { return impl_->map.points(); }
std::size_t Pipeline::mapSize() const { return impl_->map.size(); }
const PipelineConfig& Pipeline::config() const { return impl_->config; }

ImuNoise Pipeline::imuNoise() const {
  ImuNoise n;
  n.gyro = impl_->imu_model.gyro_noise;
  n.accel = impl_->imu_model.accel_noise;
  return n;
}

Eigen::Isometry3d Pipeline::T_imu_lidar() const {
  const Extrinsic& e = extrinsicInUse(impl_->filter, impl_->extrinsic);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = e.R_imu_lidar;
  T.translation() = e.p_imu_lidar;
  return T;
}

Eigen::Matrix<double, 6, 6> Pipeline::extrinsicCovariance() const {
  return impl_->filter.extrinsicCovariance().topLeftCorner<6, 6>();
}

LidarTimeOffset Pipeline::lidarTimeOffset() const {
  LidarTimeOffset out;
  out.configured_s = impl_->config.lidar.time_offset_s;
  const PointwiseEkf& f = impl_->filter;
  if (!f.estimatesExtrinsic()) return out;
  out.estimated_s = f.extrinsic().time_offset_s;
  out.std_s = std::sqrt(std::max(0.0, f.extrinsicCovariance()(6, 6)));
  return out;
}

}  // namespace pointwise_lio::core
