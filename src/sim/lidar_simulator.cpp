// LiDAR model: each ray is cast from the LiDAR pose at its own firing time, along the beam's
// TRUE direction (nominal + per-beam error) from the TRUE extrinsic, against the static scene
// and the movers at that time; the return (ReturnModel: foliage, clutter, outliers, range
// errors, noise, dropouts) is reported along the NOMINAL beam direction, as a driver computes it
// from its calibration. Poses come from a 50 us table of exact trajectory poses with linear /
// normalised-linear interpolation (error below 1e-7 m and 1e-6 rad for the trajectories here).
#include <algorithm>
#include <cmath>

#include "pointwise_lio/sim/random.hpp"
#include "sim_internal.hpp"

namespace pointwise_lio::sim::detail {
namespace {

constexpr double kPoseTableStep = 50e-6;  ///< s

/// Exact T_world_lidar at fixed steps over one scan, interpolated in between.
class PoseTable {
 public:
  PoseTable(const Trajectory& trajectory, const ImuMount& mount,
            const Eigen::Quaterniond& q_imu_lidar, const Eigen::Vector3d& p_imu_lidar, double t0,
            double span)
      : t0_(t0) {
    const int n = static_cast<int>(std::ceil(span / kPoseTableStep)) + 2;
    q_.resize(n);
    p_.resize(n);
    for (int i = 0; i < n; ++i) {
      Eigen::Quaterniond q_world_imu;
      Eigen::Vector3d p_world_imu;
      mount.pose(trajectory, t0 + i * kPoseTableStep, q_world_imu, p_world_imu);
      q_[i] = q_world_imu * q_imu_lidar;
      p_[i] = p_world_imu + q_world_imu * p_imu_lidar;
      if (i > 0 && q_[i].dot(q_[i - 1]) < 0.0) q_[i].coeffs() *= -1.0;  // same hemisphere
    }
  }

  void at(double t, Eigen::Matrix3d& R_world_lidar, Eigen::Vector3d& p_world_lidar) const {
    const double x = (t - t0_) / kPoseTableStep;
    const int i = std::min(std::max(static_cast<int>(x), 0), static_cast<int>(q_.size()) - 2);
    const double f = x - i;
    Eigen::Quaterniond q;
    q.coeffs() = (1.0 - f) * q_[i].coeffs() + f * q_[i + 1].coeffs();
    R_world_lidar = q.normalized().toRotationMatrix();
    p_world_lidar = (1.0 - f) * p_[i] + f * p_[i + 1];
  }

 private:
  double t0_;
  std::vector<Eigen::Quaterniond> q_;
  std::vector<Eigen::Vector3d> p_;
};

void countSource(PointSource source, LidarTruth& truth) {
  switch (source) {
    case PointSource::kVegetation: ++truth.vegetation_points; break;
    case PointSource::kMover: ++truth.mover_points; break;
    case PointSource::kClutter: ++truth.clutter_points; break;
    case PointSource::kOutlier: ++truth.outlier_points; break;
    default: break;
  }
}

}  // namespace

void simulateLidar(const SimConfig& config, const Trajectory& trajectory, const Scene& scene,
                   const LidarModel& lidar, Recording& out, const ScanSink& sink,
                   const BeforeScan& before_scan) {
  const LidarSpec& spec = lidar.spec();
  const double period = spec.scan_period_s;
  LidarTruth& truth = out.lidar_truth;
  ReturnModel returns(config, scene, spec, truth);
  const std::vector<Mover> movers = makeMovers(scene, truth.model.movers, config.seed);
  const ImuMount mount{Eigen::Quaterniond(out.imu_truth.R_body_imu)};
  std::vector<LidarRay> rays;
  for (std::int64_t k = 0; (k + 1) * period <= config.duration_s + 1e-9; ++k) {
    const double scan_start = k * period;  // trajectory time (IMU clock, from the start)
    const PoseTable poses(trajectory, mount, out.q_imu_lidar, out.p_imu_lidar, scan_start,
                          period);
    const MoverFrames mover_frames(movers, scan_start, period);
    lidar.scanRays(k, rays);
    core::Scan scan;
    ScanChannels channels;
    scan.stamp = config.start_time_s + scan_start + config.lidar_time_offset_s;
    channels.start_time = scan.stamp;
    scan.points.reserve(rays.size());
    Eigen::Matrix3d R_world_lidar = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p_world_lidar = Eigen::Vector3d::Zero();
    double pose_time = -1.0;
    for (const LidarRay& ray : rays) {
      if (ray.time_in_scan_s != pose_time) {
        pose_time = ray.time_in_scan_s;
        poses.at(scan_start + pose_time, R_world_lidar, p_world_lidar);
      }
      const Eigen::Vector3d true_direction =
          trueBeamDirection(ray.direction_lidar, truth.beam_elevation_error_rad[ray.ring],
                            truth.beam_azimuth_error_rad[ray.ring]);
      const auto r = returns.cast(p_world_lidar, R_world_lidar * true_direction, ray.ring,
                                  movers.empty() ? nullptr : &mover_frames,
                                  scan_start + ray.time_in_scan_s);
      if (!r) continue;
      core::TimedPoint point;
      point.t = scan.stamp + ray.time_in_scan_s;
      point.p_lidar = (ray.direction_lidar * r->range).cast<float>();
      point.intensity = r->reflectivity / static_cast<float>(1.0 + 0.02 * r->range);
      scan.points.push_back(point);
      channels.ring.push_back(ray.ring);
      channels.column.push_back(ray.column);
      channels.reflectivity.push_back(static_cast<std::uint8_t>(r->reflectivity));
      channels.source.push_back(r->source);
      countSource(r->source, truth);
    }
    ++out.scan_count;
    out.point_count += scan.points.size();
    if (before_scan) before_scan(scan_start + period);
    if (sink) {
      sink(out, scan, channels);
    } else {
      out.scans.push_back(std::move(scan));
      out.channels.push_back(std::move(channels));
    }
  }
}

}  // namespace pointwise_lio::sim::detail
