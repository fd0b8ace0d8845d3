// Runs the Pipeline on a simulated recording the way a driver delivers data (IMU as it comes,
// each scan once its last point is in the past) and scores it against the exact ground truth:
// ATE (rms position error after the rigid SE(3) alignment of Horn/Umeyama, no scale) and NEES.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pointwise_lio/core/pipeline.hpp"
#include "pointwise_lio/core/so3.hpp"
#include "pointwise_lio/sim/simulator.hpp"
#include "rigid_alignment.hpp"

namespace pointwise_lio::regression {

struct RunScore {
  double ate_m = 0.0;               ///< rms after SE(3) alignment
  double max_error_m = 0.0;         ///< max after alignment
  double final_error_m = 0.0;       ///< end-point error without alignment
  double mean_pose_nees = 0.0;      ///< mean 6-dof NEES of [rotation, position], unaligned
  std::size_t odometry = 0;
  std::size_t scans = 0;
  std::size_t points_fused = 0;
  std::size_t saturated_gyro = 0;
  double cpu_ms_per_scan = 0.0;
  double cpu_s_total = 0.0;
};

inline sim::GroundTruthPose groundTruthAt(const std::vector<sim::GroundTruthPose>& gt, double t) {
  auto it = std::lower_bound(gt.begin(), gt.end(), t,
                             [](const sim::GroundTruthPose& g, double v) { return g.t < v; });
  if (it == gt.begin()) return gt.front();
  if (it == gt.end()) return gt.back();
  const sim::GroundTruthPose& b = *it;
  const sim::GroundTruthPose& a = *(it - 1);
  const double u = (t - a.t) / std::max(1e-12, b.t - a.t);
  sim::GroundTruthPose out;
  out.t = t;
  out.p_world_imu = (1 - u) * a.p_world_imu + u * b.p_world_imu;
  out.q_world_imu = a.q_world_imu.slerp(u, b.q_world_imu);
  return out;
}

using eval::alignedRms;  // rigid alignment + rms residual (test/common/rigid_alignment.hpp)

/// Fills the accuracy figures of `score` (odometry count, ATE, max, final error, NEES) from a
/// trajectory against the ground truth. `errors_out` (optional): (t, unaligned error).
inline void scoreTrajectory(const std::vector<sim::GroundTruthPose>& ground_truth,
                            const std::vector<core::Odometry>& odometry, RunScore& score,
                            std::vector<std::pair<double, double>>* errors_out = nullptr) {
  score.odometry = odometry.size();
  if (odometry.empty()) return;
  // The estimator's world is gravity-aligned at the first pose with zero yaw; express the
  // ground truth in that frame via the first odometry instant for the unaligned figures.
  const sim::GroundTruthPose g0 = groundTruthAt(ground_truth, odometry.front().t);
  const Eigen::Matrix3d R0 = g0.q_world_imu.toRotationMatrix();
  const double yaw0 = std::atan2(R0(1, 0), R0(0, 0));
  const Eigen::Matrix3d Ryaw = Eigen::AngleAxisd(-yaw0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3d> est, truth;
  double nees_sum = 0.0;
  for (const core::Odometry& o : odometry) {
    const sim::GroundTruthPose g = groundTruthAt(ground_truth, o.t);
    const Eigen::Vector3d p_gt = Ryaw * (g.p_world_imu - g0.p_world_imu);
    const Eigen::Matrix3d R_gt = Ryaw * g.q_world_imu.toRotationMatrix();
    est.push_back(o.p_world_imu);
    truth.push_back(p_gt);
    if (errors_out) errors_out->emplace_back(o.t, (p_gt - o.p_world_imu).norm());
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = core::so3::Log(R_gt * o.q_world_imu.toRotationMatrix().transpose());
    e.tail<3>() = p_gt - o.p_world_imu;
    nees_sum += e.dot(o.pose_covariance.ldlt().solve(e));
  }
  score.mean_pose_nees = nees_sum / odometry.size();
  score.final_error_m = (est.back() - truth.back()).norm();
  score.ate_m = alignedRms(est, truth, &score.max_error_m);
}

/// `errors_out` (optional) receives (t, unaligned position error) per odometry.
/// `scan_cpu_ms_out` (optional) receives each scan's cpu_ms.
/// Feeds a recording to the pipeline in arrival order: each scan once the IMU covers its last
/// point, then flush(); every ProcessOutput goes to `take`.
template <class Take>
void feedRecording(const sim::Recording& rec, core::Pipeline& pipeline, Take&& take) {
  std::size_t next_scan = 0;
  for (const core::ImuSample& s : rec.imu) {
    pipeline.addImu(s);
    while (next_scan < rec.scans.size() && !rec.scans[next_scan].points.empty() &&
           rec.scans[next_scan].points.back().t <= s.t) {
      pipeline.addScan(rec.scans[next_scan++]);
    }
    take(pipeline.process());
  }
  while (next_scan < rec.scans.size()) pipeline.addScan(rec.scans[next_scan++]);
  take(pipeline.flush());
}

inline RunScore runPipeline(const sim::Recording& rec, const core::PipelineConfig& config,
                            std::vector<std::pair<double, double>>* errors_out = nullptr,
                            std::vector<double>* scan_cpu_ms_out = nullptr) {
  core::Pipeline pipeline(config);
  std::vector<core::Odometry> odometry;
  RunScore score;
  auto collect = [&](core::ProcessOutput&& out) {
    odometry.insert(odometry.end(), out.odometry.begin(), out.odometry.end());
    for (const core::ScanReport& s : out.scans) {
      ++score.scans;
      score.points_fused += s.points_fused;
      score.saturated_gyro += s.saturated_gyro_channels;
      score.cpu_ms_per_scan += s.cpu_ms;
      if (scan_cpu_ms_out) scan_cpu_ms_out->push_back(s.cpu_ms);
    }
  };
  feedRecording(rec, pipeline, collect);
  score.cpu_s_total = score.cpu_ms_per_scan * 1e-3;
  score.cpu_ms_per_scan /= std::max<std::size_t>(1, score.scans);
  scoreTrajectory(rec.ground_truth, odometry, score, errors_out);
  return score;
}

/// The estimator configuration a user of these sensors would write: the NOMINAL extrinsic
/// (what the user is given, not the true one), the datasheet IMU ranges and the accel unit; no
/// noise and no clock offset (the user does not know them; the truth is for scoring only).
inline core::PipelineConfig configFor(const sim::Recording& rec) {
  const sim::SimConfig& sc = rec.config;
  core::PipelineConfig c;
  const Eigen::Matrix3d R = rec.q_imu_lidar_nominal.toRotationMatrix();
  const Eigen::Vector3d& p = rec.p_imu_lidar_nominal;
  c.lidar.extrinsic_translation = {p.x(), p.y(), p.z()};
  c.lidar.extrinsic_rotation = {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
                                R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
  c.imu.gyro_range_rad_s = sc.gyro_range_rad_s;
  c.imu.accel_range_m_s2 = sc.accel_range_m_s2;
  c.imu.accel_unit = sc.accel_in_g ? "g" : "m/s^2";
  return c;
}

/// The simulation seed of a regression run: PWLIO_REGRESSION_SEED (default 1), so that the
/// thresholds can be checked against other realisations of the same recording.
inline std::uint64_t regressionSeed() {
  const char* text = std::getenv("PWLIO_REGRESSION_SEED");
  return text && *text ? std::strtoull(text, nullptr, 10) : 1u;
}

/// Drift figures of a run along a loop (from runPipeline's per-odometry unaligned errors).
struct LoopFigures {
  double path_length_m = 0.0;   ///< ground-truth path length
  double return_time_s = 0.0;   ///< s after the first pose when the path is back at its start
  double return_error_m = 0.0;  ///< unaligned error then (the end-point error if it never is)
  double worst_error_m = 0.0;   ///< largest unaligned error
  /// Loop-closure gap at the end: the last pose relative to the pose of the first pass nearest
  /// to the same place (at least `away_m` of path earlier), estimate vs truth (m). A rigid
  /// rotation of the whole estimate (e.g. a tilted world frame) does not change it; drift
  /// between the two visits does. -1 when the path never comes back near its end point.
  double revisit_error_m = -1.0;
  double revisit_distance_m = 0.0;  ///< truth distance between the two poses compared
};

/// The return to the start: the first pose within `radius_m` of the first pose after the
/// path has been more than `away_m` from it.
inline void revisitError(const sim::Recording& rec, const std::vector<core::Odometry>& estimate,
                         double away_m, LoopFigures& out) {
  if (estimate.size() < 2) return;
  const core::Odometry& last = estimate.back();
  const Eigen::Vector3d g_last = groundTruthAt(rec.ground_truth, last.t).p_world_imu;
  // The first pass: poses before the path had come `away_m` back towards the end.
  double best = 1e300, path = 0.0;
  std::size_t match = 0;
  std::vector<double> path_at(estimate.size(), 0.0);
  Eigen::Vector3d prev = groundTruthAt(rec.ground_truth, estimate.front().t).p_world_imu;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const Eigen::Vector3d g = groundTruthAt(rec.ground_truth, estimate[i].t).p_world_imu;
    path += (g - prev).norm();
    prev = g;
    path_at[i] = path;
  }
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    if (path - path_at[i] < 2.0 * away_m) break;
    const double d =
        (groundTruthAt(rec.ground_truth, estimate[i].t).p_world_imu - g_last).norm();
    if (d < best) best = d, match = i;
  }
  if (best > 10.0) return;
  const Eigen::Vector3d g_match = groundTruthAt(rec.ground_truth, estimate[match].t).p_world_imu;
  // Truth displacement in the estimator's frame: the yaw of the first pose removed.
  const Eigen::Matrix3d R0 =
      groundTruthAt(rec.ground_truth, estimate.front().t).q_world_imu.toRotationMatrix();
  const Eigen::Matrix3d Ryaw =
      Eigen::AngleAxisd(-std::atan2(R0(1, 0), R0(0, 0)), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  const Eigen::Vector3d d_est = last.p_world_imu - estimate[match].p_world_imu;
  out.revisit_error_m = (d_est - Ryaw * (g_last - g_match)).norm();
  out.revisit_distance_m = best;
}

/// `estimate` (optional): the trajectory, for the revisit error.
inline LoopFigures loopFigures(const sim::Recording& rec,
                               const std::vector<std::pair<double, double>>& errors,
                               const std::vector<core::Odometry>& estimate = {},
                               double radius_m = 1.0, double away_m = 50.0) {
  LoopFigures out;
  const auto& gt = rec.ground_truth;
  if (gt.empty() || errors.empty()) return out;
  double t_return = gt.back().t;
  bool away = false, returned = false;
  for (std::size_t i = 1; i < gt.size(); ++i) {
    out.path_length_m += (gt[i].p_world_imu - gt[i - 1].p_world_imu).norm();
    const double d = (gt[i].p_world_imu - gt.front().p_world_imu).norm();
    away = away || d > away_m;
    if (away && !returned && d < radius_m) {
      t_return = gt[i].t;
      returned = true;
    }
  }
  out.return_time_s = t_return - gt.front().t;
  revisitError(rec, estimate, away_m, out);
  out.return_error_m = errors.back().second;
  for (const auto& [t, e] : errors) {
    out.worst_error_m = std::max(out.worst_error_m, e);
    if (t <= t_return) out.return_error_m = e;
  }
  return out;
}

/// One line of measured figures (in the test log, to re-measure the thresholds).
inline void printScore(const std::string& name, const RunScore& s) {
  std::printf("[figures] %s seed %llu: ATE %.4f m, max %.4f m, final %.4f m, NEES %.2f, "
              "%zu scans, %.0f fused/scan, %.2f cpu ms/scan\n",
              name.c_str(), static_cast<unsigned long long>(regressionSeed()), s.ate_m,
              s.max_error_m, s.final_error_m, s.mean_pose_nees, s.scans,
              double(s.points_fused) / std::max<std::size_t>(1, s.scans), s.cpu_ms_per_scan);
}

}  // namespace pointwise_lio::regression
