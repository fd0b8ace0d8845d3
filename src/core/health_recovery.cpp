// Health of the Pipeline: divergence checks with restore of the last good state or a clean
// reset, and the time-anomaly rules of the input streams (IMU gaps, clock jumps, scans far from
// the IMU stream, bounded buffers). The checks themselves are in health.cpp.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>

#include "pipeline_impl.hpp"

namespace pointwise_lio::core {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string seconds(const char* what, double value) {
  std::ostringstream msg;
  msg << what << " " << value << " s";
  return msg.str();
}

bool finite(const Odometry& o) {
  return std::isfinite(o.t) && o.q_world_imu.coeffs().allFinite() && o.p_world_imu.allFinite() &&
         o.v_world.allFinite() && o.omega_imu.allFinite() && o.acc_imu.allFinite() &&
         o.pose_covariance.allFinite() && o.twist_covariance.allFinite();
}

}  // namespace

void Pipeline::Impl::addEvent(HealthFault fault, HealthAction action, const std::string& reason) {
  HealthEvent e;
  e.t = filter_time;
  e.fault = fault;
  e.action = action;
  e.reason = reason;
  health.last_event = e;
  events.push_back(std::move(e));
}

bool Pipeline::Impl::stateHealthy() {
  const HealthFault fault = monitor.checkState(filter.state(), filter.covariance());
  if (fault == HealthFault::kNone) return true;
  onDivergence(fault, monitor.describe(fault, filter.state(), filter.covariance(), {}));
  return false;
}

// Restore the filter of the last healthy scan (propagated to now; the map is kept), unless
// there is none, it is too old, or restoring did not help the last max_restores times.
void Pipeline::Impl::onDivergence(HealthFault fault, const std::string& reason) {
  ++health.divergences;
  last_divergence = fault;
  monitor.clearHistory();
  const HealthConfig& c = config.health;
  const Snapshot& good = last_good.confirmed;
  const double age = filter_time - good.t;
  if (!good.valid || restores_in_row >= c.max_restores || !(age <= c.max_snapshot_age_s)) {
    std::ostringstream why;
    why << reason << (good.valid ? "; last good state " : "; no good state yet");
    if (good.valid) why << age << " s old, " << restores_in_row << " restores in a row";
    return requestReset(fault, why.str());
  }
  filter = good.filter;
  filter.propagate(std::max(0.0, age), noise);
  last_good.candidate.valid = false;  // it may carry the fault
  probation = true;
  ++restores_in_row;
  ++health.restores;
  addEvent(fault, HealthAction::kRestored, reason + seconds("; restored state of", age) + " ago");
}

void Pipeline::Impl::requestReset(HealthFault fault, const std::string& reason) {
  ++health.resets;
  health.healthy = false;
  reset_requested = true;
  addEvent(fault, HealthAction::kReset, reason);
}

HealthFault Pipeline::Impl::checkScanHealth(PendingScan& scan) {
  ScanReport& r = scan.report;
  ScanMatchStats stats;
  // An (almost) empty map matches nothing: not a collapse.
  const bool map_ready = map.size() >= static_cast<std::size_t>(config.health.collapse_min_points);
  stats.points_used = map_ready ? r.points_used - r.points_before_init : 0;
  stats.points_fused = r.points_fused;
  std::vector<double>& res = scan.abs_residuals;
  stats.residual_samples = res.size();
  if (!res.empty()) {
    std::nth_element(res.begin(), res.begin() + res.size() / 2, res.end());
    stats.median_abs_residual_m = res[res.size() / 2];
  }
  r.median_abs_residual_m = stats.median_abs_residual_m;
  health.last_median_residual_m = stats.median_abs_residual_m;
  HealthFault fault = monitor.checkScan(stats);
  health.collapsed_scans_in_row = monitor.collapsedInRow();
  if (fault == HealthFault::kNone) fault = monitor.checkCovariance(filter.covariance());
  if (fault == HealthFault::kNone) fault = monitor.checkState(filter.state(), filter.covariance());
  if (fault != HealthFault::kNone) {
    onDivergence(fault, monitor.describe(fault, filter.state(), filter.covariance(), stats));
  } else if (health.divergences != scan.divergences_at_start) {
    fault = last_divergence;  // restored during the scan: neither mapped nor a snapshot
  } else if (monitor.collapsedInRow() == 0 && initializer.initialized()) {
    if (last_good.candidate.valid) last_good.confirmed = last_good.candidate;
    last_good.candidate.valid = true;
    last_good.candidate.filter = filter;
    last_good.candidate.t = filter_time;
    restores_in_row = 0;
    health.healthy = !health.imu_rate_low;
  }
  r.fault = fault;
  return fault;
}

void Pipeline::Impl::sampleResidual(PendingScan& scan, const State& before,
                                    const Eigen::Vector3d& p_lidar) {
  Plane plane;
  if (!fitPlane(knn_scratch, static_cast<std::size_t>(point_config.knn),
                point_config.plane_threshold_m, plane)) {
    return;
  }
  const Extrinsic& e = extrinsicInUse(filter, extrinsic);  // the estimate if estimated
  scan.abs_residuals.push_back(std::abs(pointToPlane(before, e, p_lidar, plane).residual));
}

bool Pipeline::Impl::imuGapTooLong(double t_next) {
  if (!initializer.initialized() || !std::isfinite(last_imu_time)) return false;
  const double gap = t_next - last_imu_time;
  if (!(gap > config.health.max_imu_gap_s)) return false;
  ++health.imu_gaps;
  requestReset(HealthFault::kImuGap, seconds("IMU gap of", gap) + " (max_imu_gap " +
                                         seconds("", config.health.max_imu_gap_s) + ")");
  return true;
}

bool Pipeline::Impl::clockJumpedBack(double t) const {
  return std::isfinite(max_imu_time) && t < max_imu_time - config.health.clock_jump_back_s;
}

void Pipeline::Impl::holdJumpCandidate(const ImuSample& sample) {
  constexpr std::size_t kConfirmSamples = 5;  // a single stray old sample is no clock jump
  jump_candidates.push_back(sample);
  if (jump_candidates.size() < kConfirmSamples) return;
  std::ostringstream why;
  why << "IMU time jumped back by " << max_imu_time - jump_candidates.front().t << " s (from "
      << max_imu_time << " to " << jump_candidates.front().t << " s): bag looped or clock reset";
  ++health.clock_jumps;
  requestReset(HealthFault::kClockJumpBack, why.str());
}

bool Pipeline::Impl::absurdImu(const ImuSample& s) const {
  const double g = config.health.max_imu_gyro_rad_s, a = config.health.max_imu_accel_m_s2;
  const double scale = std::max(1.0, initializer.status().accel_scale);
  return (g > 0.0 && s.gyro_imu.cwiseAbs().maxCoeff() > g) ||
         (a > 0.0 && s.accel_imu.cwiseAbs().maxCoeff() * scale > a);
}

// Points whose time is far from the IMU stream (wrong unit, relative times, a stale driver
// clock) would be buffered until the IMU catches up, possibly forever: they are dropped.
bool Pipeline::Impl::dropPointsFarFromImu(std::vector<TimedPoint>& points, ScanReport& r) {
  if (!std::isfinite(max_imu_time) || points.empty()) return false;
  const double lo = max_imu_time - config.health.max_scan_imu_offset_s;
  const double hi = max_imu_time + config.health.max_scan_imu_offset_s;
  if (points.front().t >= lo && points.back().t <= hi) return false;  // sorted by time
  const std::size_t before = points.size();
  points.erase(std::remove_if(points.begin(), points.end(),
                              [lo, hi](const TimedPoint& p) { return p.t < lo || p.t > hi; }),
               points.end());
  counters.points_dropped_time += before - points.size();
  if (!points.empty()) return false;
  ++health.scans_rejected_time;
  std::ostringstream why;
  why << "scan stamped " << r.stamp << " s: points at " << r.t_first << ".." << r.t_last
      << " s are more than " << config.health.max_scan_imu_offset_s << " s from the IMU time "
      << max_imu_time << " s";
  addEvent(HealthFault::kNone, HealthAction::kScanRejected, why.str());
  return true;
}

void Pipeline::Impl::enforceQueueBounds() {
  const auto max_imu = static_cast<std::size_t>(config.health.max_queued_imu);
  while (imu_queue.size() > max_imu) {
    imu_queue.pop_front();
    ++health.imu_dropped_overflow;
  }
  const auto max_scans = static_cast<std::size_t>(config.health.max_queued_scans);
  while (scans.size() > max_scans) {
    auto oldest = std::find_if(scans.begin(), scans.end(),
                               [](const PendingScan& s) { return !s.started; });
    if (oldest == scans.end()) break;
    scans.erase(oldest);
    ++health.scans_dropped_overflow;
    addEvent(HealthFault::kNone, HealthAction::kScanRejected,
             "scan buffer full (max_queued_scans): oldest waiting scan dropped");
  }
}

// Rate from the mean sample interval over about the last 0.5 s.
void Pipeline::Impl::updateImuRate(double t) {
  if (std::isfinite(last_imu_time) && t > last_imu_time) {
    const double dt = t - last_imu_time;
    const double mean_dt = health.imu_rate_hz > 0.0 ? 1.0 / health.imu_rate_hz : dt;
    const double w = std::min(1.0, dt / 0.5);
    health.imu_rate_hz = 1.0 / ((1.0 - w) * mean_dt + w * dt);
    health.imu_rate_low = health.imu_rate_hz < config.health.min_imu_rate_hz;
    if (health.imu_rate_low) health.healthy = false;
  }
  last_imu_time = std::max(last_imu_time, t);
}

void Pipeline::Impl::emitOdometry(ProcessOutput& out) {
  Odometry o = odometry(filter_time);
  if (!finite(o)) return;  // never reached after stateHealthy(); the last line of defence
  if (bootstrap.recording) {
    bootstrap.withheld.push_back(std::move(o));  // the start may still be replayed
    return;
  }
  releaseWithheld(out);
  latest = o;
  has_odometry = true;
  out.odometry.push_back(std::move(o));
}

void Pipeline::Impl::releaseWithheld(ProcessOutput& out) {
  if (bootstrap.recording || bootstrap.withheld.empty()) return;
  latest = bootstrap.withheld.back();
  has_odometry = true;
  std::move(bootstrap.withheld.begin(), bootstrap.withheld.end(),
            std::back_inserter(out.odometry));
  std::vector<Odometry>().swap(bootstrap.withheld);
}


std::unique_ptr<Pipeline::Impl> Pipeline::Impl::restarted(Impl& old, bool keep_imu) {
  auto next = std::make_unique<Impl>(old.config);
  next->counters = old.counters;
  next->health = old.health;
  next->events = std::move(old.events);
  if (!keep_imu) return next;
  for (const ImuSample& s : old.imu_queue) {
    next->record(s);
    next->insertImu(s);
  }
  return next;
}

ProcessOutput Pipeline::Impl::runWithRecovery(std::unique_ptr<Impl>& impl, bool flushing) {
  ProcessOutput out;
  constexpr int kMaxRounds = 16;  // resets and replays per call at most (each consumes input)
  for (int round = 0; round < kMaxRounds; ++round) {
    ProcessOutput part = impl->run(flushing ? kInfinity : impl->horizon(), flushing);
    out.odometry.insert(out.odometry.end(), part.odometry.begin(), part.odometry.end());
    std::move(part.scans.begin(), part.scans.end(), std::back_inserter(out.scans));
    std::move(part.health_events.begin(), part.health_events.end(),
              std::back_inserter(out.health_events));
    if (impl->reset_requested) {
      impl = restarted(*impl, true);
      continue;
    }
    if (!impl->bootstrap.replay_requested) break;
    // Health totals are kept; the replay's own events repeat and are dropped.
    const HealthReport health = impl->health;
    while (impl->bootstrap.replay_requested) impl = replayed(*impl, flushing, out);
    impl->health = health;
    impl->events.clear();
    if (!impl->reset_requested) break;
  }
  return out;
}

}  // namespace pointwise_lio::core
