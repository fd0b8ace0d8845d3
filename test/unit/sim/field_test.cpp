// LiDAR and calibration imperfections: the nominal extrinsic is off by the configured error,
// imperfections are drawn per seed, movers are hit at their own times and move between scans,
// rays through crowns scatter inside them, clutter and outliers come at their rates, beam and
// range errors move the points off the surfaces by what they should.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "pointwise_lio/sim/movers.hpp"
#include "pointwise_lio/sim/simulator.hpp"
#include "pointwise_lio/sim/trajectory.hpp"

namespace pointwise_lio::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

SimConfig shortScan(const std::string& scene, const std::string& trajectory, double duration) {
  SimConfig c;
  c.scene = scene;
  c.trajectory = trajectory;
  c.lidar = "velodyne_vlp16";
  c.duration_s = duration;
  c.static_start_s = 0.5;
  return c;
}

/// Exact returns (no noise or dropouts) with the field imperfections given in `errors` only.
SimConfig exactWith(SimConfig c, const LidarErrorModel& errors) {
  c.lidar_errors = errors;
  c.lidar_errors.range_noise_m = 0.0;
  c.lidar_errors.dropout_probability = 0.0;
  c.imu_preset = "quiet";
  return c;
}

/// World positions of the points of scan k (exact IMU pose, mount, TRUE extrinsic); points
/// whose source `keep` rejects are left out (posing every point is the slow part).
struct WorldPoints {
  std::vector<Eigen::Vector3d> p;
  std::vector<PointSource> source;
  std::vector<double> t;  ///< trajectory time
  std::vector<double> range;
};

class WorldFrame {
 public:
  explicit WorldFrame(const Recording& rec)
      : rec_(rec),
        traj_(makeTrajectory(rec.config.trajectory, makeScene(rec.config.scene).track(),
                             options(rec.config))),
        q_body_imu_(rec.imu_truth.R_body_imu) {}

  WorldPoints scan(std::size_t k, std::size_t step = 1,
                   const std::function<bool(PointSource)>& keep = nullptr) const {
    const SimConfig& c = rec_.config;
    WorldPoints out;
    const core::Scan& scan = rec_.scans[k];
    for (std::size_t i = 0; i < scan.points.size(); i += step) {
      const PointSource source = rec_.channels[k].source[i];
      if (keep && !keep(source)) continue;
      const double t = scan.points[i].t - c.lidar_time_offset_s - c.start_time_s;
      Eigen::Quaterniond q_world_body;
      Eigen::Vector3d p_world_imu;
      traj_.pose(t, q_world_body, p_world_imu);
      const Eigen::Vector3d p_imu =
          rec_.q_imu_lidar * scan.points[i].p_lidar.cast<double>() + rec_.p_imu_lidar;
      out.p.push_back(q_world_body * q_body_imu_ * p_imu + p_world_imu);
      out.source.push_back(source);
      out.t.push_back(t);
      out.range.push_back(scan.points[i].p_lidar.norm());
    }
    return out;
  }

 private:
  static TrajectoryOptions options(const SimConfig& c) {
    TrajectoryOptions o;
    o.duration_s = c.duration_s;
    o.static_start_s = c.static_start_s;
    return o;
  }
  const Recording& rec_;
  Trajectory traj_;
  Eigen::Quaterniond q_body_imu_;
};

bool isMover(PointSource s) { return s == PointSource::kMover; }
bool isFoliage(PointSource s) { return s == PointSource::kVegetation; }
bool isClutterOrOutlier(PointSource s) {
  return s == PointSource::kClutter || s == PointSource::kOutlier;
}

TEST(Calibration, NominalExtrinsicIsOffByTheConfiguredError) {
  SimConfig c = shortScan("warehouse", "legged", 1.0);
  c.lidar_enabled = false;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    c.seed = seed;
    const Recording rec = simulate(c);
    EXPECT_NEAR(rec.q_imu_lidar.angularDistance(rec.q_imu_lidar_nominal) / kDeg, 0.5, 1e-9);
    EXPECT_NEAR((rec.p_imu_lidar_nominal - rec.p_imu_lidar).norm(), 0.01, 1e-12);
  }
  c.extrinsic_rotation_error_deg = 2.0;
  c.extrinsic_translation_error_m = 0.05;
  const Recording big = simulate(c);
  EXPECT_NEAR(big.q_imu_lidar.angularDistance(big.q_imu_lidar_nominal) / kDeg, 2.0, 1e-9);
  EXPECT_NEAR((big.p_imu_lidar_nominal - big.p_imu_lidar).norm(), 0.05, 1e-12);
  setIdeal(c);
  const Recording ideal = simulate(c);
  EXPECT_EQ(ideal.p_imu_lidar_nominal, ideal.p_imu_lidar);
  EXPECT_LT(ideal.q_imu_lidar.angularDistance(ideal.q_imu_lidar_nominal), 1e-12);
  EXPECT_EQ(ideal.config.lidar_time_offset_s, 0.0);
}

TEST(Imperfections, SameSeedSameDrawsOtherSeedOthers) {
  SimConfig c = shortScan("campus", "handheld", 1.0);
  c.lidar_enabled = false;
  const Recording a = simulate(c), b = simulate(c);
  c.seed = 7;
  const Recording other = simulate(c);
  EXPECT_EQ(a.lidar_truth.beam_elevation_error_rad, b.lidar_truth.beam_elevation_error_rad);
  EXPECT_EQ(a.q_imu_lidar_nominal.coeffs(), b.q_imu_lidar_nominal.coeffs());
  EXPECT_EQ(a.imu_truth.gyro_error_matrix, b.imu_truth.gyro_error_matrix);
  EXPECT_NE(a.lidar_truth.beam_elevation_error_rad, other.lidar_truth.beam_elevation_error_rad);
  EXPECT_NE(a.lidar_truth.beam_range_offset_m, other.lidar_truth.beam_range_offset_m);
  EXPECT_NE(a.q_imu_lidar_nominal.coeffs(), other.q_imu_lidar_nominal.coeffs());
  EXPECT_NE(a.imu_truth.gyro_error_matrix, other.imu_truth.gyro_error_matrix);
  EXPECT_NE(a.lidar_truth.movers[0].speed_m_s, other.lidar_truth.movers[0].speed_m_s);
  // The per-beam errors have the configured spread (16 beams x 3 seeds).
  double el2 = 0.0, az2 = 0.0;
  int n = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    c.seed = seed;
    const LidarTruth t = simulate(c).lidar_truth;
    for (std::size_t r = 0; r < t.beam_elevation_error_rad.size(); ++r, ++n) {
      el2 += std::pow(t.beam_elevation_error_rad[r] / kDeg, 2);
      az2 += std::pow(t.beam_azimuth_error_rad[r] / kDeg, 2);
    }
  }
  EXPECT_NEAR(std::sqrt(el2 / n), 0.06, 0.02);
  EXPECT_NEAR(std::sqrt(az2 / n), 0.06, 0.02);
}

// Movers: their points lie on a mover's surface at the point's own time, and they move
// between scans while the static points stay.
TEST(Movers, PointsOnMoversAtTheirTimesAndMovingBetweenScans) {
  const SimConfig c = exactWith(shortScan("warehouse", "legged", 2.5), LidarErrorModel::ideal());
  SimConfig with_movers = c;
  with_movers.lidar_errors.movers = true;
  const Recording rec = simulate(with_movers);
  const std::vector<Mover> movers = makeMovers(makeScene(c.scene), true, c.seed);
  ASSERT_FALSE(movers.empty());
  std::size_t mover_points = 0;
  double worst = 0.0;
  std::vector<std::vector<Eigen::Vector3d>> per_scan(rec.scans.size());
  const WorldFrame world(rec);
  for (std::size_t k = 0; k < rec.scans.size(); ++k) {
    const WorldPoints w = world.scan(k, 1, isMover);
    for (std::size_t i = 0; i < w.p.size(); ++i) {
      if (w.source[i] != PointSource::kMover) continue;
      double nearest = 1e9;
      for (const Mover& m : movers) {
        Eigen::Vector3d p;
        double yaw = 0.0;
        m.pose(w.t[i], p, yaw);
        const Eigen::Vector3d local =
            Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * (w.p[i] - p);
        for (const Primitive& part : m.parts) {
          nearest = std::min(nearest, std::abs(part.signedDistance(local)));
        }
      }
      worst = std::max(worst, nearest);
      per_scan[k].push_back(w.p[i]);
      ++mover_points;
    }
  }
  EXPECT_GT(mover_points, 500u);
  // 1 ms pose table: a 3 m/s forklift is within 1.5 mm of where it was at the ray's time
  // (measured 1.05 mm).
  EXPECT_LT(worst, 2e-3);
  // Between scans 1 s apart the mover points moved: the median nearest-neighbour distance of
  // a scan's mover points to those of a scan 1 s earlier.
  std::vector<double> moved;
  for (std::size_t k = 10; k < per_scan.size(); ++k) {
    for (const Eigen::Vector3d& p : per_scan[k]) {
      double d = 1e9;
      for (const Eigen::Vector3d& q : per_scan[k - 10]) d = std::min(d, (p - q).norm());
      if (!per_scan[k - 10].empty()) moved.push_back(d);
    }
  }
  ASSERT_GT(moved.size(), 100u);
  std::nth_element(moved.begin(), moved.begin() + moved.size() / 2, moved.end());
  std::printf("mover points %zu, worst off-surface %.2e m, median moved in 1 s %.2f m\n",
              mover_points, worst, moved[moved.size() / 2]);
  EXPECT_GT(moved[moved.size() / 2], 0.3);
}

// Rays into a tree crown scatter inside it (exponential depth, mean vegetation_scatter_m) or
// pass through; with scatter 0 the crown is a hard surface.
TEST(Vegetation, RaysThroughACrownScatterInsideIt) {
  LidarErrorModel errors = LidarErrorModel::ideal();
  errors.vegetation_scatter_m = 0.5;
  const Recording rec = simulate(exactWith(shortScan("campus", "handheld", 2.0), errors));
  const Scene scene = makeScene("campus");
  std::size_t foliage = 0, inside = 0, total = 0;
  double depth_sum = 0.0;
  const WorldFrame world(rec);
  for (std::size_t k = 0; k < rec.scans.size(); k += 4) {
    const WorldPoints w = world.scan(k, 1, isFoliage);
    total += rec.scans[k].points.size();
    for (std::size_t i = 0; i < w.p.size(); ++i) {
      if (w.source[i] != PointSource::kVegetation) continue;
      ++foliage;
      const double d = scene.signedDistance(w.p[i]);
      inside += d < -0.02;
      depth_sum += -d;
    }
  }
  ASSERT_GT(foliage, 200u);
  std::printf("foliage %zu of %zu points, %.0f %% deeper than 2 cm, mean depth %.2f m\n", foliage,
              total, 100.0 * inside / foliage, depth_sum / foliage);
  EXPECT_GT(inside, 0.8 * foliage);
  // Depth below the crown's surface (not along the ray): measured 0.22 m for a 0.5 m mean.
  EXPECT_GT(depth_sum / foliage, 0.11);
  EXPECT_LT(depth_sum / foliage, 0.44);
  errors.vegetation_scatter_m = 0.0;
  const Recording hard = simulate(exactWith(shortScan("campus", "handheld", 2.0), errors));
  EXPECT_EQ(hard.lidar_truth.vegetation_points, 0u);
}

// Near clutter and far outliers at their configured rates; clutter within 3 m, outliers
// beyond the surface the ray hit.
TEST(Clutter, NearClutterAndFarOutliersAtTheirRates) {
  LidarErrorModel errors = LidarErrorModel::ideal();
  errors.near_clutter_probability = 0.002;
  errors.far_outlier_probability = 0.002;
  const Recording rec = simulate(exactWith(shortScan("warehouse", "handheld", 2.0), errors));
  const double points = static_cast<double>(rec.point_count);
  const LidarTruth& t = rec.lidar_truth;
  EXPECT_NEAR(t.clutter_points / points, 0.002, 0.0005);
  EXPECT_NEAR(t.outlier_points / points, 0.002, 0.0005);
  const Scene scene = makeScene("warehouse");
  const WorldFrame world(rec);
  for (std::size_t k = 0; k < rec.scans.size(); k += 5) {
    const WorldPoints w = world.scan(k, 1, isClutterOrOutlier);
    for (std::size_t i = 0; i < w.p.size(); ++i) {
      if (w.source[i] == PointSource::kClutter) {
        EXPECT_LT(w.range[i], 3.0 + 1e-3);
      } else if (w.source[i] == PointSource::kOutlier) {
        EXPECT_GT(std::abs(scene.signedDistance(w.p[i])), 1e-3) << "not on a surface";
      }
    }
  }
}

// Beam angle errors put points off the surfaces by about range x angle; range scale and offset
// by their amount.
TEST(BeamErrors, MovePointsOffTheSurfacesByTheirSize) {
  const Scene scene = makeScene("warehouse");
  auto rmsOff = [&](const LidarErrorModel& errors) {
    const Recording rec = simulate(exactWith(shortScan("warehouse", "handheld", 1.0), errors));
    double sum2 = 0.0, range2 = 0.0;
    std::size_t n = 0;
    const WorldFrame world(rec);
    for (std::size_t k = 0; k < rec.scans.size(); k += 3) {
      const WorldPoints w = world.scan(k, 13);
      for (std::size_t i = 0; i < w.p.size(); ++i, ++n) {
        sum2 += std::pow(scene.signedDistance(w.p[i]), 2);
        range2 += w.range[i] * w.range[i];
      }
    }
    return std::make_pair(std::sqrt(sum2 / n), std::sqrt(range2 / n));
  };
  EXPECT_LT(rmsOff(LidarErrorModel::ideal()).first, 1e-4);
  LidarErrorModel beams = LidarErrorModel::ideal();
  beams.beam_elevation_error_deg = beams.beam_azimuth_error_deg = 0.06;
  const auto [beam_rms, range_rms] = rmsOff(beams);
  std::printf("beam errors 0.06 deg: %.1f mm rms off the surfaces at %.1f m rms range\n",
              beam_rms * 1e3, range_rms);
  // Measured 0.65 x range x angle (the error is partly along the surfaces).
  EXPECT_GT(beam_rms, 0.33 * range_rms * 0.06 * kDeg);
  EXPECT_LT(beam_rms, 1.3 * range_rms * 0.06 * kDeg);
  LidarErrorModel range = LidarErrorModel::ideal();
  range.range_scale_error = 0.001;
  range.range_offset_m = 0.005;
  const double range_off = rmsOff(range).first;
  EXPECT_GT(range_off, 0.002);
  EXPECT_LT(range_off, 0.02);
}

}  // namespace
}  // namespace pointwise_lio::sim
