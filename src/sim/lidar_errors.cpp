// LiDAR and calibration imperfections: the true vs nominal extrinsic, per-beam angle and range
// errors, and the return model of one ray (vegetation scatter, movers, near clutter, far
// outliers, range scale and offset, noise, dropouts).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "sim_internal.hpp"

namespace pointwise_lio::sim::detail {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr std::uint64_t kExtrinsicStream = 4;
constexpr std::uint64_t kBeamStream = 5;
constexpr double kClutterRangeM = 3.0;  ///< near clutter appears within this range
constexpr int kMaxFoliageLayers = 4;    ///< crowns a ray may pass through before it stops

Eigen::Vector3d randomUnit(Random& rng) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = rng.normal();
  return v.norm() > 1e-12 ? v.normalized() : Eigen::Vector3d::UnitX();
}

}  // namespace

void setExtrinsics(const SimConfig& config, const LidarSpec& spec, const ImuTruth& imu,
                   Recording& out) {
  if (config.use_model_extrinsic) {
    // The model's placement on the body; the IMU is turned by its mount about its origin.
    const Eigen::Matrix3d R_imu_body = imu.R_body_imu.transpose();
    out.p_imu_lidar = R_imu_body * spec.p_imu_lidar;
    out.q_imu_lidar = Eigen::Quaterniond(R_imu_body * spec.R_imu_lidar).normalized();
  } else {
    out.p_imu_lidar = config.p_imu_lidar;
    out.q_imu_lidar = config.q_imu_lidar.normalized();
  }
  Random rng(config.seed, kExtrinsicStream);
  const Eigen::Vector3d axis = randomUnit(rng);
  const Eigen::Vector3d shift = randomUnit(rng);
  const double angle = config.extrinsic_rotation_error_deg * kDeg;
  out.q_imu_lidar_nominal =
      (out.q_imu_lidar * Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis))).normalized();
  out.p_imu_lidar_nominal = out.p_imu_lidar + config.extrinsic_translation_error_m * shift;
}

LidarTruth drawLidarTruth(const SimConfig& config, const LidarSpec& spec) {
  LidarTruth t;
  t.model = config.lidar_errors;
  if (config.noise_free) {  // exact returns; the movers are part of the world
    const bool movers = t.model.movers;
    t.model = LidarErrorModel::ideal();
    t.model.range_noise_m = t.model.dropout_probability = 0.0;
    t.model.movers = movers;
  }
  Random rng(config.seed, kBeamStream);
  for (int ring = 0; ring < spec.rings; ++ring) {
    t.beam_elevation_error_rad.push_back(t.model.beam_elevation_error_deg * kDeg * rng.normal());
    t.beam_azimuth_error_rad.push_back(t.model.beam_azimuth_error_deg * kDeg * rng.normal());
    t.beam_range_offset_m.push_back(t.model.range_offset_m * rng.normal());
  }
  return t;
}

Eigen::Vector3d trueBeamDirection(const Eigen::Vector3d& nominal, double d_elevation,
                                  double d_azimuth) {
  // First order in the small angles: d/d(azimuth) and d/d(elevation) of the unit direction.
  const double horizontal = std::hypot(nominal.x(), nominal.y());
  const Eigen::Vector3d d_az(-nominal.y(), nominal.x(), 0.0);
  Eigen::Vector3d d_el(0.0, 0.0, 1.0);
  if (horizontal > 1e-9) {
    d_el = Eigen::Vector3d(-nominal.z() * nominal.x() / horizontal,
                           -nominal.z() * nominal.y() / horizontal, horizontal);
  }
  return (nominal + d_azimuth * d_az + d_elevation * d_el).normalized();
}

ReturnModel::ReturnModel(const SimConfig& config, const Scene& scene, const LidarSpec& spec,
                         const LidarTruth& truth)
    : scene_(scene),
      spec_(spec),
      truth_(truth),
      noise_rng_(config.seed, kLidarNoiseStream),
      field_rng_(config.seed, kLidarFieldStream),
      noisy_(!config.noise_free) {}

std::optional<Return> ReturnModel::cast(const Eigen::Vector3d& origin,
                                        const Eigen::Vector3d& direction, int ring,
                                        const MoverFrames* movers, double t) {
  std::optional<Return> r = castStatic(origin, direction);
  const double limit = r ? r->range : spec_.max_range_m;
  if (movers) {
    if (auto hit = movers->castRay(origin, direction, spec_.min_range_m, limit, t)) {
      r = Return{hit->range, hit->reflectivity, PointSource::kMover};
    }
  }
  addClutter(r);
  if (!r || !noisy_) return r;
  const LidarErrorModel& m = truth_.model;
  r->range = (1.0 + m.range_scale_error) * r->range + truth_.beam_range_offset_m[ring] +
             m.range_noise_m * noise_rng_.normal();
  if (noise_rng_.uniform() < m.dropout_probability) return std::nullopt;
  if (r->range <= spec_.min_range_m || r->range >= spec_.max_range_m) return std::nullopt;
  return r;
}

std::optional<Return> ReturnModel::castStatic(const Eigen::Vector3d& origin,
                                              const Eigen::Vector3d& direction) {
  const double scatter = truth_.model.vegetation_scatter_m;
  double from = spec_.min_range_m;
  for (int layer = 0; layer < kMaxFoliageLayers; ++layer) {
    const auto hit = scene_.castRay(origin, direction, from, spec_.max_range_m);
    if (!hit) return std::nullopt;
    const Primitive& prim = scene_.primitives()[hit->primitive];
    if (!prim.vegetation || scatter <= 0.0) {
      return Return{hit->range, prim.reflectivity, PointSource::kSurface};
    }
    // Foliage: the return comes from an exponentially distributed depth inside the crown, or
    // the ray passes through it.
    const double depth = -scatter * std::log(1.0 - field_rng_.uniform());
    const double exit = prim.exitRange(origin, direction, hit->range);
    if (hit->range + depth < exit) {
      return Return{hit->range + depth, 0.6f * prim.reflectivity, PointSource::kVegetation};
    }
    from = exit + 1e-6;
  }
  return std::nullopt;
}

void ReturnModel::addClutter(std::optional<Return>& r) {
  const LidarErrorModel& m = truth_.model;
  if (m.near_clutter_probability <= 0.0 && m.far_outlier_probability <= 0.0) return;
  const double u = field_rng_.uniform();
  if (u < m.near_clutter_probability) {  // dust, rain, a bug: anywhere up to 3 m
    const double hi = std::min(kClutterRangeM, r ? r->range : kClutterRangeM);
    if (hi > spec_.min_range_m) {
      const double range = spec_.min_range_m + (hi - spec_.min_range_m) * field_rng_.uniform();
      r = Return{range, 10.0f, PointSource::kClutter};
    }
  } else if (r && u < m.near_clutter_probability + m.far_outlier_probability) {
    const double range = r->range * (1.05 + 0.95 * field_rng_.uniform());  // multipath
    if (range < spec_.max_range_m) r = Return{range, r->reflectivity, PointSource::kOutlier};
  }
}

}  // namespace pointwise_lio::sim::detail
