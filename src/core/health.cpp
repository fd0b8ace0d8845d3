// Divergence checks of the Pipeline (health.hpp).
#include "pointwise_lio/core/health.hpp"

#include <cmath>
#include <sstream>

#include "pointwise_lio/core/param_check.hpp"

namespace pointwise_lio::core {
namespace {

void requirePositive(const char* name, double value) {
  requireParam(std::isfinite(value) && value > 0.0, name, value, "a finite value > 0");
}

void requireNonNegative(const char* name, double value) {
  requireParam(std::isfinite(value) && value >= 0.0, name, value, "a finite value >= 0");
}

double maxDiagonal(const StateCovariance& P, int block) {
  return P.diagonal().segment<3>(block).maxCoeff();
}

}  // namespace

void HealthConfig::validate() const {
  requirePositive("health/max_rotation_std", max_rotation_std_rad);
  requirePositive("health/max_position_std", max_position_std_m);
  requirePositive("health/max_velocity_std", max_velocity_std_m_s);
  requirePositive("health/max_covariance_trace", max_covariance_trace);
  requirePositive("health/max_speed", max_speed_m_s);
  requireParam(collapse_min_points >= 1, "health/collapse_min_points", collapse_min_points,
               "an integer >= 1");
  requireParam(collapse_fused_fraction >= 0.0 && collapse_fused_fraction < 1.0,
               "health/collapse_fused_fraction", collapse_fused_fraction, "a fraction in [0, 1)");
  requireParam(collapse_scans >= 1, "health/collapse_scans", collapse_scans, "an integer >= 1");
  requirePositive("health/max_median_residual", max_median_residual_m);
  requireParam(residual_sample_every >= 1, "health/residual_sample_every", residual_sample_every,
               "an integer >= 1");
  requireParam(max_restores >= 0, "health/max_restores", max_restores, "an integer >= 0");
  requirePositive("health/max_snapshot_age", max_snapshot_age_s);
  requirePositive("health/max_imu_gap", max_imu_gap_s);
  requirePositive("health/clock_jump_back", clock_jump_back_s);
  requirePositive("health/max_scan_imu_offset", max_scan_imu_offset_s);
  requireNonNegative("health/min_imu_rate", min_imu_rate_hz);
  requireNonNegative("health/max_imu_gyro", max_imu_gyro_rad_s);
  requireNonNegative("health/max_imu_accel", max_imu_accel_m_s2);
  requireParam(max_queued_imu >= 100, "health/max_queued_imu", max_queued_imu, "an integer >= 100");
  requireParam(max_queued_scans >= 2, "health/max_queued_scans", max_queued_scans,
               "an integer >= 2");
}

const char* toString(HealthFault fault) {
  switch (fault) {
    case HealthFault::kNone: return "none";
    case HealthFault::kStateNotFinite: return "state not finite";
    case HealthFault::kCovarianceNotFinite: return "covariance not finite";
    case HealthFault::kCovarianceBounds: return "covariance out of bounds";
    case HealthFault::kVelocityBound: return "velocity out of bounds";
    case HealthFault::kPointsCollapsed: return "fused points collapsed";
    case HealthFault::kResidualsExploded: return "residuals exploded";
    case HealthFault::kImuGap: return "IMU gap";
    case HealthFault::kClockJumpBack: return "clock jumped back";
  }
  return "unknown";
}

const char* toString(HealthAction action) {
  switch (action) {
    case HealthAction::kRestored: return "restored last good state";
    case HealthAction::kReset: return "reset";
    case HealthAction::kScanRejected: return "scan rejected";
  }
  return "unknown";
}

HealthFault HealthMonitor::checkState(const State& x, const StateCovariance& P) const {
  if (!x.R_world_imu.allFinite() || !x.p_world_imu.allFinite() || !x.v_world.allFinite() ||
      !x.bg.allFinite() || !x.ba.allFinite() || !x.gravity_world.allFinite() ||
      !x.omega_imu.allFinite() || !x.acc_imu.allFinite()) {
    return HealthFault::kStateNotFinite;
  }
  if (!P.diagonal().allFinite()) return HealthFault::kCovarianceNotFinite;
  if (!config_.divergence_check) return HealthFault::kNone;
  if (x.v_world.norm() > config_.max_speed_m_s) return HealthFault::kVelocityBound;
  return HealthFault::kNone;
}

HealthFault HealthMonitor::checkCovariance(const StateCovariance& P) const {
  if (!P.allFinite()) return HealthFault::kCovarianceNotFinite;
  if (!config_.divergence_check) return HealthFault::kNone;
  const double rot = config_.max_rotation_std_rad, pos = config_.max_position_std_m;
  const double vel = config_.max_velocity_std_m_s;
  if (P.diagonal().minCoeff() < 0.0 || P.trace() > config_.max_covariance_trace ||
      maxDiagonal(P, idx::kRot) > rot * rot || maxDiagonal(P, idx::kPos) > pos * pos ||
      maxDiagonal(P, idx::kVel) > vel * vel) {
    return HealthFault::kCovarianceBounds;
  }
  return HealthFault::kNone;
}

HealthFault HealthMonitor::checkScan(const ScanMatchStats& s) {
  if (!config_.divergence_check) return HealthFault::kNone;
  const bool judged = s.points_used >= static_cast<std::size_t>(config_.collapse_min_points);
  if (judged && static_cast<double>(s.points_fused) <
                    config_.collapse_fused_fraction * static_cast<double>(s.points_used)) {
    ++collapsed_in_row_;
  } else if (judged) {
    collapsed_in_row_ = 0;
  }
  if (collapsed_in_row_ >= static_cast<std::size_t>(config_.collapse_scans)) {
    return HealthFault::kPointsCollapsed;
  }
  // The median of a handful of samples says little: ask for at least 5.
  if (s.residual_samples >= 5 && s.median_abs_residual_m > config_.max_median_residual_m) {
    return HealthFault::kResidualsExploded;
  }
  return HealthFault::kNone;
}

std::string HealthMonitor::describe(HealthFault fault, const State& x, const StateCovariance& P,
                                    const ScanMatchStats& s) const {
  std::ostringstream msg;
  msg << toString(fault);
  switch (fault) {
    case HealthFault::kVelocityBound:
      msg << ": |v| = " << x.v_world.norm() << " m/s > " << config_.max_speed_m_s;
      break;
    case HealthFault::kCovarianceBounds:
      msg << ": trace " << P.trace() << ", max std rot " << std::sqrt(maxDiagonal(P, idx::kRot))
          << " rad, pos " << std::sqrt(maxDiagonal(P, idx::kPos)) << " m, vel "
          << std::sqrt(maxDiagonal(P, idx::kVel)) << " m/s";
      break;
    case HealthFault::kPointsCollapsed:
      msg << ": " << collapsed_in_row_ << " scans in a row with < "
          << config_.collapse_fused_fraction * 100.0 << " % of the points fused (last "
          << s.points_fused << " of " << s.points_used << ")";
      break;
    case HealthFault::kResidualsExploded:
      msg << ": median |residual| " << s.median_abs_residual_m << " m > "
          << config_.max_median_residual_m << " m";
      break;
    default:
      break;
  }
  return msg.str();
}

}  // namespace pointwise_lio::core
