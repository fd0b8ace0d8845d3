// GPS model: the antenna (IMU pose, mount included, + lever arm) in the world frame, rotated
// into ENU by the configured heading, plus white noise, dropped inside outages, converted to
// WGS84 with GeographicLib's LocalCartesian at the geodetic origin of the world frame.
#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

#include "sim_internal.hpp"

namespace pointwise_lio::sim::detail {
namespace {

constexpr std::uint64_t kGpsStream = 3;  ///< own draws: enabling GPS leaves IMU/LiDAR unchanged

}  // namespace

struct GpsGenerator::Geodetic {
  GeographicLib::LocalCartesian local;
};

GpsGenerator::GpsGenerator(const SimConfig& config, const Trajectory& trajectory)
    : config_(config),
      trajectory_(trajectory),
      mount_{Eigen::Quaterniond(rotationFromRpyDeg(imuMountRpyDeg(config.imu_mount)))},
      rng_(config.seed, kGpsStream),
      dt_(1.0 / config.gps.rate_hz),
      count_(config.gps.enable ? static_cast<std::int64_t>(
                                     std::floor(config.duration_s * config.gps.rate_hz + 1e-9)) +
                                     1
                               : 0),
      geodetic_(std::make_unique<Geodetic>()) {
  const GpsSimConfig& g = config.gps;
  geodetic_->local.Reset(g.origin_latitude_deg, g.origin_longitude_deg, g.origin_altitude_m);
}

GpsGenerator::~GpsGenerator() = default;

bool GpsGenerator::inOutage(double t) {
  const GpsSimConfig& g = config_.gps;
  for (const auto& [start, end] : g.outages) {
    if (t >= start && t <= end) return true;
  }
  if (t < random_outage_end_) return true;
  if (g.outage_rate_per_s > 0.0 && rng_.uniform() < g.outage_rate_per_s * dt_) {
    random_outage_end_ = t + g.outage_duration_s;
    return true;
  }
  return false;
}

bool GpsGenerator::next(GpsSample& fix, bool& kept) {
  const GpsSimConfig& g = config_.gps;
  if (k_ >= count_) return false;
  const double t = k_ * dt_;
  ++k_;
  // Noise is drawn for every epoch, also inside outages, so an outage changes no other fix.
  Eigen::Vector3d noise;
  for (int i = 0; i < 3; ++i) noise[i] = rng_.normal();
  kept = !inOutage(t);
  if (!kept) return true;
  Eigen::Quaterniond q_world_imu;
  Eigen::Vector3d p_world_imu;
  mount_.pose(trajectory_, t, q_world_imu, p_world_imu);
  const Eigen::Vector3d p_world_antenna = p_world_imu + q_world_imu * g.lever_arm_imu;
  fix.t = config_.start_time_s + t;
  fix.p_enu_true =
      Eigen::AngleAxisd(g.yaw_enu_world_rad, Eigen::Vector3d::UnitZ()) * p_world_antenna;
  const Eigen::Vector3d sigma(g.horizontal_noise_m, g.horizontal_noise_m, g.vertical_noise_m);
  const Eigen::Vector3d p_enu = fix.p_enu_true + sigma.cwiseProduct(noise);
  geodetic_->local.Reverse(p_enu.x(), p_enu.y(), p_enu.z(), fix.latitude_deg, fix.longitude_deg,
                           fix.altitude_m);
  fix.covariance_enu = sigma.cwiseAbs2().asDiagonal();
  return true;
}

void simulateGps(const SimConfig& config, const Trajectory& trajectory, Recording& out) {
  GpsGenerator gps(config, trajectory);
  GpsSample fix;
  bool kept = false;
  while (gps.next(fix, kept)) {
    if (kept) out.gps.push_back(fix);
  }
  out.gps_count = out.gps.size();
}

}  // namespace pointwise_lio::sim::detail
