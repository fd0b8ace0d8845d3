// Loop detection on simulated runs through the campus scene (the simulator's scene, trajectory
// and LiDAR models). Only the keyframe scans are ray cast: one scan every ~2 m of path, each
// ray from the LiDAR pose at its own firing time, the hits taken into the IMU frame at the scan
// end (exact de-skew), voxel-downsampled as the back-end's keyframes are. The odometry drifts
// (yaw 1 deg per 100 m about the start, 1 % scale). Ground-truth revisits: keyframes whose TRUE
// positions are within 3 m and at least min_time_gap apart. Precision must be 1 (every accepted
// loop within 0.1 m / 0.5 deg of the true relative pose), recall is printed and has a floor.
// Measured (seed 7): VLP-16 lap 6/6 loops correct, max error 0.092 m 0.18 deg; handheld OS1-64
// 1.25 laps recall 45/45, 50/50 correct, 0.086 m 0.05 deg; Scan Context alone recall 19/45.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <unordered_set>

#include "pointwise_lio/backend/loop_detector.hpp"
#include "pointwise_lio/sim/lidar_model.hpp"
#include "pointwise_lio/sim/scene.hpp"
#include "pointwise_lio/sim/trajectory.hpp"

namespace pointwise_lio::backend {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct SimRun {
  std::vector<Keyframe> keyframes;
  std::vector<Eigen::Isometry3d> T_true;  ///< world <- imu
  std::vector<Eigen::Isometry3d> T_odom;  ///< drifting odometry (the corrected poses here)
  std::vector<double> travelled_m;
};

Eigen::Isometry3d truePose(const sim::Trajectory& trajectory, double t) {
  Eigen::Quaterniond q;
  Eigen::Vector3d p;
  trajectory.pose(t, q, p);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = p;
  return T;
}

/// One point per 0.4 m voxel, then at most 6000 chosen evenly (KeyframeConfig's defaults).
std::vector<Eigen::Vector3f> downsample(const std::vector<Eigen::Vector3f>& points) {
  std::unordered_set<std::uint64_t> seen;
  std::vector<Eigen::Vector3f> kept;
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3i v = (p / 0.4f).array().floor().cast<int>();
    const std::uint64_t key = (std::uint64_t(v.x() & 0x1FFFFF) << 42) |
                              (std::uint64_t(v.y() & 0x1FFFFF) << 21) |
                              std::uint64_t(v.z() & 0x1FFFFF);
    if (seen.insert(key).second) kept.push_back(p);
  }
  if (kept.size() <= 6000) return kept;
  std::vector<Eigen::Vector3f> even;
  for (std::size_t i = 0; i < 6000; ++i) even.push_back(kept[i * kept.size() / 6000]);
  return even;
}

/// The scan that ends at t_end, de-skewed into the IMU frame at t_end.
std::vector<Eigen::Vector3f> castScan(const sim::Scene& scene, const sim::Trajectory& trajectory,
                                      const sim::LidarModel& lidar, double t_end,
                                      std::mt19937& rng) {
  const sim::LidarSpec& spec = lidar.spec();
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  T_imu_lidar.linear() = spec.R_imu_lidar;
  T_imu_lidar.translation() = spec.p_imu_lidar;
  const Eigen::Isometry3d T_imu_world = truePose(trajectory, t_end).inverse();
  std::normal_distribution<double> range_noise(0.0, 0.01);
  std::vector<sim::LidarRay> rays;
  lidar.scanRays(0, rays);
  std::vector<Eigen::Vector3f> points;
  for (const sim::LidarRay& ray : rays) {
    const Eigen::Isometry3d T_world_lidar =
        truePose(trajectory, t_end - spec.scan_period_s + ray.time_in_scan_s) * T_imu_lidar;
    const Eigen::Vector3d origin = T_world_lidar.translation();
    const Eigen::Vector3d direction = T_world_lidar.linear() * ray.direction_lidar;
    const auto hit = scene.castRay(origin, direction, spec.min_range_m, spec.max_range_m);
    if (!hit) continue;
    const Eigen::Vector3d p_world = origin + (hit->range + range_noise(rng)) * direction;
    points.push_back((T_imu_world * p_world).cast<float>());
  }
  return downsample(points);
}

/// Odometry: yaw drift of 1 deg per 100 m about the start and a 1 % scale error.
Eigen::Isometry3d drifted(const Eigen::Isometry3d& T_true, double travelled_m) {
  const Eigen::Matrix3d D =
      Eigen::AngleAxisd(0.01 * kDeg * travelled_m, Eigen::Vector3d::UnitZ()).matrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = D * T_true.linear();
  T.translation() = D * (1.01 * T_true.translation());
  return T;
}

/// Keyframes every `spacing_m` of path over [0, duration] of `trajectory` in the campus.
SimRun simulateRun(const std::string& trajectory_name, double duration_s,
                   const std::string& lidar_name, double spacing_m) {
  const sim::Scene scene = sim::makeScene("campus");
  sim::TrajectoryOptions options;
  options.duration_s = duration_s;
  const sim::Trajectory trajectory = sim::makeTrajectory(trajectory_name, scene.track(), options);
  const sim::LidarModel lidar(lidar_name);
  std::mt19937 rng(7);
  SimRun run;
  double travelled = 0.0, since_last = spacing_m;
  Eigen::Vector3d previous = truePose(trajectory, 0.1).translation();
  for (double t = 0.1; t <= duration_s; t += 0.05) {
    const Eigen::Isometry3d T = truePose(trajectory, t);
    const double step = (T.translation() - previous).norm();
    travelled += step;
    since_last += step;
    previous = T.translation();
    if (since_last < spacing_m) continue;
    since_last = 0.0;
    Keyframe kf;
    kf.id = static_cast<int>(run.keyframes.size());
    kf.t = t;
    kf.T_odom_imu = drifted(T, travelled);
    kf.points_imu = castScan(scene, trajectory, lidar, t, rng);
    run.keyframes.push_back(std::move(kf));
    run.T_true.push_back(T);
    run.T_odom.push_back(drifted(T, travelled));
    run.travelled_m.push_back(travelled);
  }
  return run;
}

struct Evaluation {
  std::size_t revisits = 0;  ///< ground-truth revisit queries
  std::size_t detected = 0;  ///< revisit queries with an accepted loop
  std::size_t accepted = 0;
  std::size_t correct = 0;  ///< accepted within 0.1 m / 0.5 deg of the truth
  double max_translation_error_m = 0.0, max_rotation_error_deg = 0.0;
  double ms_per_detect = 0.0, max_ms = 0.0;
  LoopDetectorStats stats;
};

bool isRevisit(const SimRun& run, int q, double min_time_gap_s) {
  for (int m = 0; m < q; ++m) {
    if (run.keyframes[q].t - run.keyframes[m].t < min_time_gap_s) continue;
    if ((run.T_true[q].translation() - run.T_true[m].translation()).norm() <= 3.0) return true;
  }
  return false;
}

Evaluation evaluate(const SimRun& run, std::size_t count, const LoopConfig& config) {
  LoopDetector detector(config);
  Evaluation ev;
  std::vector<Keyframe> so_far;
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t i = 0; i < count; ++i) {
    so_far.push_back(run.keyframes[i]);
    poses.push_back(run.T_odom[i]);
    detector.addKeyframe(run.keyframes[i]);
    const auto loop = detector.detect(so_far, poses);
    ev.max_ms = std::max(ev.max_ms, detector.stats().last_detect_ms);
    const bool revisit = isRevisit(run, static_cast<int>(i), config.min_time_gap_s);
    ev.revisits += revisit;
    if (!loop) continue;
    ++ev.accepted;
    ev.detected += revisit;
    const Eigen::Isometry3d truth =
        run.T_true[loop->match_id].inverse() * run.T_true[loop->query_id];
    const double dt = (loop->T_match_query.translation() - truth.translation()).norm();
    const double dr =
        Eigen::AngleAxisd(loop->T_match_query.linear().transpose() * truth.linear()).angle() / kDeg;
    ev.max_translation_error_m = std::max(ev.max_translation_error_m, dt);
    ev.max_rotation_error_deg = std::max(ev.max_rotation_error_deg, dr);
    ev.correct += dt <= 0.1 && dr <= 0.5;
  }
  ev.stats = detector.stats();
  ev.ms_per_detect = ev.stats.total_detect_ms / std::max<std::size_t>(1, ev.stats.queries);
  return ev;
}

void print(const char* name, const SimRun& run, std::size_t count, const Evaluation& ev) {
  std::printf(
      "%s: %zu keyframes over %.0f m; revisits %zu, detected %zu (recall %.2f); accepted %zu, "
      "correct %zu (precision %.2f); max error %.3f m %.3f deg; detect %.1f ms mean, %.1f ms "
      "max; candidates radius %zu sc %zu, icp %zu, rejected fitness %zu structure %zu "
      "correction %zu\n",
      name, count, run.travelled_m[count - 1], ev.revisits, ev.detected,
      ev.revisits ? double(ev.detected) / ev.revisits : 0.0, ev.accepted, ev.correct,
      ev.accepted ? double(ev.correct) / ev.accepted : 1.0, ev.max_translation_error_m,
      ev.max_rotation_error_deg, ev.ms_per_detect, ev.max_ms, ev.stats.candidates_radius,
      ev.stats.candidates_scan_context, ev.stats.icp_runs, ev.stats.rejected_fitness,
      ev.stats.rejected_structure, ev.stats.rejected_correction);
}

LoopConfig simConfig() {
  LoopConfig config;
  config.min_interval_s = 0.0;  // measure every keyframe (the default 2 s thins accepted loops)
  // Keyframes are 2 m apart here (the back-end default is 1 m): +-5 is the same +-10 m of path.
  config.submap_keyframes = 5;
  return config;
}

TEST(LoopDetectionSim, CampusLoopClosesWithPrecisionOne) {
  // One lap of the 304 m campus track in 130 s (2.4 m/s), VLP-16.
  const SimRun run = simulateRun("loop", 130.0, "velodyne_vlp16", 2.0);
  ASSERT_GT(run.keyframes.size(), 140u);
  const Evaluation ev = evaluate(run, run.keyframes.size(), simConfig());
  print("campus loop vlp16", run, run.keyframes.size(), ev);
  // The lap ends where it started: the last keyframe is the one true (3 m) revisit; loops
  // against the first keyframes are accepted from ~10 m before the end on (search radius).
  EXPECT_GE(ev.revisits, 1u);
  EXPECT_EQ(ev.correct, ev.accepted);  // precision 1
  EXPECT_EQ(ev.detected, ev.revisits);
  EXPECT_GE(ev.accepted, 3u);
  EXPECT_LE(ev.max_translation_error_m, 0.1);
  EXPECT_LE(ev.max_rotation_error_deg, 0.5);
  // No revisit: the same run cut 45 m before it closes gives no loop at all.
  std::size_t open = 0;
  while (open < run.keyframes.size() && run.travelled_m[open] < run.travelled_m.back() - 45.0) {
    ++open;
  }
  const Evaluation none = evaluate(run, open, simConfig());
  print("campus loop vlp16, open part", run, open, none);
  EXPECT_EQ(none.revisits, 0u);
  EXPECT_EQ(none.accepted, 0u);
}

TEST(LoopDetectionSim, HandheldSecondLapRecall) {
  // Handheld (1.3 m/s, head turns) around the track 1.25 times: a quarter lap of revisits.
  const SimRun run = simulateRun("handheld", 300.0, "ouster_os1_64", 2.0);
  const Evaluation ev = evaluate(run, run.keyframes.size(), simConfig());
  print("campus handheld os1-64", run, run.keyframes.size(), ev);
  EXPECT_GE(ev.revisits, 20u);
  EXPECT_EQ(ev.correct, ev.accepted);  // precision 1
  EXPECT_GE(double(ev.detected) / ev.revisits, 0.6);
  EXPECT_LE(ev.max_translation_error_m, 0.1);
  EXPECT_LE(ev.max_rotation_error_deg, 0.5);
  // Scan Context alone (no radius search): what is left when the drift exceeds the radius.
  LoopConfig sc_only = simConfig();
  sc_only.search_radius_m = 0.0;
  const Evaluation sc = evaluate(run, run.keyframes.size(), sc_only);
  print("campus handheld os1-64, Scan Context only", run, run.keyframes.size(), sc);
  EXPECT_EQ(sc.correct, sc.accepted);                  // precision 1
  EXPECT_GE(double(sc.detected) / sc.revisits, 0.25);  // measured 0.42
}

}  // namespace
}  // namespace pointwise_lio::backend
