// Backend: the input side (odometry buffer, keyframe selection, GPS fixes waiting for
// odometry) and the work queue of the background thread. The graph side is in
// backend_worker.cpp and backend_gps.cpp, the getters in backend_queries.cpp.
#include <algorithm>

#include "backend_impl.hpp"

namespace pointwise_lio::backend {
namespace {

/// A scan's end pose is interpolated from odometry samples at most this far from t_last (s):
/// the pipeline emits odometry after every IMU sample, so this only fails on a real gap.
constexpr double kScanPoseMaxGapS = 0.1;
/// GPS fixes waiting for odometry at most (the oldest are dropped beyond).
constexpr std::size_t kMaxWaitingFixes = 256;

}  // namespace

Backend::Impl::Impl(BackendConfig c)
    : config((c.validate(), std::move(c))),
      selector(config.keyframe),
      odometry(config.odometry_buffer_s),
      graph(std::make_unique<PoseGraph>(config.graph)),
      detector(config.loop) {
  if (config.threaded) worker = std::thread([this] { workerLoop(); });
}

void Backend::Impl::submit(detail::Job job) {
  if (!config.threaded) {
    run(job);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(state_mutex);
    queue.push_back(std::move(job));
  }
  work_cv.notify_one();
}

void Backend::Impl::workerLoop() {
  std::unique_lock<std::mutex> lock(state_mutex);
  while (true) {
    work_cv.wait(lock, [this] { return stop || !queue.empty(); });
    if (stop) break;
    detail::Job job = std::move(queue.front());
    queue.pop_front();
    busy = true;
    lock.unlock();
    run(job);
    lock.lock();
    busy = false;
    idle_cv.notify_all();
  }
}

void Backend::Impl::addOdometry(const core::Odometry& o) {
  odometry.add(o);
  resolveWaitingGps();
}

void Backend::Impl::addScan(const core::ScanReport& scan) {
  if (scan.fault != core::HealthFault::kNone) return;  // not mapped: its pose is suspect
  const std::optional<detail::PoseSample> pose = odometry.at(scan.t_last, kScanPoseMaxGapS);
  if (!pose) {
    std::lock_guard<std::mutex> lock(state_mutex);
    ++stats.scans_without_pose;
    return;
  }
  std::optional<Keyframe> kf =
      selector.consider(pose->t, pose->T_odom_imu, pose->pose_covariance, scan.points_world);
  if (kf) submit(detail::KeyframeJob{std::move(*kf)});
}

void Backend::Impl::addGps(const GpsFix& fix) {
  if (!config.gps.enable) return;
  const bool finite = std::isfinite(fix.t) && fix.p_enu.allFinite();
  const Eigen::Matrix3d covariance = detail::usableGpsCovariance(fix.covariance_enu, config.gps);
  if (!finite || detail::horizontalSigma(covariance) > config.gps.max_horizontal_sigma_m) {
    std::lock_guard<std::mutex> lock(state_mutex);
    ++stats.gps_fixes_rejected;
    return;
  }
  GpsFix usable = fix;
  usable.covariance_enu = covariance;
  // Fixes in time order: a late one goes to its place (they are few).
  auto at = std::upper_bound(gps_waiting.begin(), gps_waiting.end(), usable.t,
                             [](double t, const GpsFix& f) { return t < f.t; });
  gps_waiting.insert(at, usable);
  while (gps_waiting.size() > kMaxWaitingFixes) {
    gps_waiting.pop_front();
    std::lock_guard<std::mutex> lock(state_mutex);
    ++stats.gps_fixes_rejected;
  }
  resolveWaitingGps();
}

/// Hands on every waiting fix the odometry now covers (or rejects it when no pose is near).
void Backend::Impl::resolveWaitingGps() {
  if (odometry.empty()) return;
  while (!gps_waiting.empty() && gps_waiting.front().t <= odometry.newest()) {
    const GpsFix fix = gps_waiting.front();
    gps_waiting.pop_front();
    const std::optional<detail::PoseSample> pose = odometry.at(fix.t, config.gps.max_time_offset_s);
    if (!pose) {
      std::lock_guard<std::mutex> lock(state_mutex);
      ++stats.gps_fixes_rejected;
      continue;
    }
    submit(detail::GpsJob{fix, pose->T_odom_imu});
  }
}

/// Both locks held and the worker idle: everything back to the constructed state.
void Backend::Impl::resetLocked() {
  queue.clear();
  selector.reset();
  odometry.clear();
  gps_waiting.clear();
  graph = std::make_unique<PoseGraph>(config.graph);
  detector.reset();
  keyframes.clear();
  T_map_imu.clear();
  loops.clear();
  gps_unaligned.clear();
  last_gps_optimize_t = -1e300;
  gps_factors_pending = false;
  T_map_odom = Eigen::Isometry3d::Identity();
  T_map_enu = Eigen::Isometry3d::Identity();
  stats = BackendStats();
}

Backend::Backend(BackendConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}

Backend::~Backend() {
  if (impl_->worker.joinable()) {
    {
      std::lock_guard<std::mutex> lock(impl_->state_mutex);
      impl_->stop = true;
    }
    impl_->work_cv.notify_all();
    impl_->worker.join();
  }
}

void Backend::add(const core::ProcessOutput& output) {
  // A clean pipeline reset starts a new odom frame: the graph cannot be related to it.
  double t_reset = -1e300;
  for (const core::HealthEvent& e : output.health_events) {
    if (e.action == core::HealthAction::kReset) t_reset = std::max(t_reset, e.t);
  }
  if (t_reset > -1e300) reset();
  // Fixes are tied after the scans, so that a fix finds the keyframe its output made.
  std::lock_guard<std::mutex> lock(impl_->input_mutex);
  for (const core::Odometry& o : output.odometry) {
    if (o.t >= t_reset) impl_->odometry.add(o);
  }
  for (const core::ScanReport& s : output.scans) {
    if (s.t_first >= t_reset) impl_->addScan(s);
  }
  impl_->resolveWaitingGps();
}

void Backend::addOdometry(const core::Odometry& odometry) {
  std::lock_guard<std::mutex> lock(impl_->input_mutex);
  impl_->addOdometry(odometry);
}

void Backend::addScan(const core::ScanReport& scan) {
  std::lock_guard<std::mutex> lock(impl_->input_mutex);
  impl_->addScan(scan);
}

void Backend::addGps(const GpsFix& fix) {
  std::lock_guard<std::mutex> lock(impl_->input_mutex);
  impl_->addGps(fix);
}

void Backend::waitIdle() {
  std::unique_lock<std::mutex> lock(impl_->state_mutex);
  impl_->idle_cv.wait(lock, [this] { return impl_->queue.empty() && !impl_->busy; });
}

void Backend::reset() {
  std::lock_guard<std::mutex> input_lock(impl_->input_mutex);
  std::unique_lock<std::mutex> lock(impl_->state_mutex);
  impl_->queue.clear();
  impl_->idle_cv.wait(lock, [this] { return !impl_->busy; });
  impl_->resetLocked();
}

const BackendConfig& Backend::config() const { return impl_->config; }

}  // namespace pointwise_lio::backend
