// The real core::Pipeline on simulated campus runs with the Backend fed what process() returns
// (unthreaded: deterministic): on the closed 304 m lap (trajectory "loop") at least one loop is
// accepted and the corrected trajectory is no worse than the odometry (the simulated odometry
// barely drifts: 1-2 cm over the lap); on a run that never comes back (handheld along 40% of
// the track) no loop is accepted. Figures printed as [figures] lines.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <utility>

#include "../regression/sim_run.hpp"
#include "pointwise_lio/backend/backend.hpp"

namespace pointwise_lio::backend {
namespace {

struct BackendRun {
  double ate_odometry_m = 0.0, ate_corrected_m = 0.0;
  double gap_odometry_m = 0.0, gap_corrected_m = 0.0;      ///< |p(end) - p(start)|
  double final_odometry_m = 0.0, final_corrected_m = 0.0;  ///< unaligned end-point errors
  BackendStats stats;
  std::vector<LoopClosure> loops;
  std::vector<CorrectedPose> keyframes;
};

Eigen::Isometry3d poseOf(const core::Odometry& o) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = o.q_world_imu.toRotationMatrix();
  T.translation() = o.p_world_imu;
  return T;
}

BackendRun score(const sim::Recording& rec, const std::vector<core::Odometry>& odometry,
                 Backend& backend);

/// Runs the pipeline as sim_run.hpp does, feeding one back-end per config; scores the odometry
/// and each corrected trajectory.
std::vector<BackendRun> runWithBackends(const sim::Recording& rec,
                                        const std::vector<BackendConfig>& configs) {
  core::Pipeline pipeline(regression::configFor(rec));
  std::vector<std::unique_ptr<Backend>> backends;
  for (const BackendConfig& c : configs) backends.push_back(std::make_unique<Backend>(c));
  std::vector<core::Odometry> odometry;
  auto take = [&](core::ProcessOutput&& out) {
    for (auto& backend : backends) backend->add(out);
    odometry.insert(odometry.end(), out.odometry.begin(), out.odometry.end());
  };
  regression::feedRecording(rec, pipeline, take);
  std::vector<BackendRun> runs;
  for (auto& backend : backends) runs.push_back(score(rec, odometry, *backend));
  return runs;
}

/// The odometry's and the back-end's trajectory against the ground truth.
BackendRun score(const sim::Recording& rec, const std::vector<core::Odometry>& odometry,
                 Backend& backend) {
  backend.waitIdle();
  // Ground truth in the odometry's frame (gravity-aligned, yaw 0 at the first pose).
  const sim::GroundTruthPose g0 = regression::groundTruthAt(rec.ground_truth, odometry.front().t);
  const Eigen::Matrix3d R0 = g0.q_world_imu.toRotationMatrix();
  const Eigen::Matrix3d Ryaw =
      Eigen::AngleAxisd(-std::atan2(R0(1, 0), R0(0, 0)), Eigen::Vector3d::UnitZ()).matrix();
  std::vector<Eigen::Vector3d> raw, corrected, truth;
  for (const core::Odometry& o : odometry) {
    const sim::GroundTruthPose g = regression::groundTruthAt(rec.ground_truth, o.t);
    truth.push_back(Ryaw * (g.p_world_imu - g0.p_world_imu));
    raw.push_back(o.p_world_imu);
    corrected.push_back(backend.correct(o.t, poseOf(o)).translation());
  }
  BackendRun r;
  r.ate_odometry_m = regression::alignedRms(raw, truth, nullptr);
  r.ate_corrected_m = regression::alignedRms(corrected, truth, nullptr);
  const Eigen::Vector3d gap_truth = truth.back() - truth.front();
  r.gap_odometry_m = (raw.back() - raw.front() - gap_truth).norm();
  r.gap_corrected_m = (corrected.back() - corrected.front() - gap_truth).norm();
  r.final_odometry_m = (raw.back() - truth.back()).norm();
  r.final_corrected_m = (corrected.back() - truth.back()).norm();
  r.stats = backend.stats();
  r.loops = backend.loops();
  r.keyframes = backend.keyframePoses();
  return r;
}

BackendRun runWithBackend(const sim::Recording& rec, const BackendConfig& config) {
  return runWithBackends(rec, {config}).front();
}

/// Largest disagreement of an accepted loop's T_match_query with the ground truth's relative
/// pose of the two keyframes: translation (m) and rotation (rad).
std::pair<double, double> worstLoopError(const sim::Recording& rec, const BackendRun& r) {
  auto truthAt = [&](double t) {
    const sim::GroundTruthPose g = regression::groundTruthAt(rec.ground_truth, t);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = g.q_world_imu.toRotationMatrix();
    T.translation() = g.p_world_imu;
    return T;
  };
  double worst_m = 0.0, worst_rad = 0.0;
  for (const LoopClosure& l : r.loops) {
    const Eigen::Isometry3d T_true =
        truthAt(r.keyframes[l.match_id].t).inverse() * truthAt(r.keyframes[l.query_id].t);
    const Eigen::Isometry3d E = T_true.inverse() * l.T_match_query;
    worst_m = std::max(worst_m, E.translation().norm());
    worst_rad = std::max(worst_rad, Eigen::AngleAxisd(E.linear()).angle());
  }
  return {worst_m, worst_rad};
}

void printRun(const char* name, const BackendRun& r) {
  const BackendStats& s = r.stats;
  std::printf(
      "[figures] %s: %zu keyframes (%zu points, %.1f MB), %zu loops, %zu optimisations "
      "(last %.1f ms); ATE odometry %.4f m -> corrected %.4f m; end-to-start gap %.4f -> "
      "%.4f m; final error %.4f -> %.4f m\n",
      name, s.keyframes, s.keyframe_points, s.keyframe_points * 12e-6, s.loops_accepted,
      s.optimizations, s.last_solve_ms, r.ate_odometry_m, r.ate_corrected_m, r.gap_odometry_m,
      r.gap_corrected_m, r.final_odometry_m, r.final_corrected_m);
  std::printf(
      "[figures] %s loop search: %zu queries, %zu radius + %zu Scan Context candidates, "
      "%zu ICP runs, %zu rejected (fitness), %zu rejected (correction), %.0f ms total\n",
      name, s.loop.queries, s.loop.candidates_radius, s.loop.candidates_scan_context,
      s.loop.icp_runs, s.loop.rejected_fitness, s.loop.rejected_correction, s.loop.total_detect_ms);
  for (const LoopClosure& l : r.loops) {
    std::printf("[figures]   loop %d -> %d (%s): rmse %.3f m, overlap %.2f\n", l.query_id,
                l.match_id, l.source.c_str(), l.fitness_rmse_m, l.overlap);
  }
}

sim::Recording campus(const std::string& trajectory, double duration_s) {
  sim::SimConfig sc;
  sc.scene = "campus";
  sc.trajectory = trajectory;
  sc.lidar = "ouster_os1_64";
  sc.lidar_columns = 512;
  sc.duration_s = duration_s;
  sc.seed = regression::regressionSeed();
  return sim::simulate(sc);
}

BackendConfig backendConfig() {
  BackendConfig c;
  c.enable = true;
  c.threaded = false;
  return c;
}

TEST(BackendPipelineSim, ClosedLapGetsALoopAndIsNoWorse) {
  const sim::Recording rec = campus("loop", 120.0);
  const BackendRun r = runWithBackend(rec, backendConfig());
  printRun("campus loop 120 s", r);
  ASSERT_GE(r.stats.loops_accepted, 1u);
  const auto [loop_m, loop_rad] = worstLoopError(rec, r);
  std::printf("[figures] campus loop: worst loop error against the truth %.4f m, %.3f deg\n",
              loop_m, loop_rad * 180 / M_PI);
  // Realistic defaults (beam calibration errors, nominal extrinsic 0.5 deg off), seed 1:
  // worst loop 0.093 m / 0.136 deg, ATE 0.0483 -> 0.0486 m, gap 0.020 -> 0.0057 m.
  EXPECT_LT(loop_m, 0.18);
  EXPECT_LT(loop_rad, 0.0045);
  for (const LoopClosure& l : r.loops) {
    EXPECT_GE(l.query_id - l.match_id, 200) << "a loop to the start of the lap, not nearby";
  }
  // No worse than the odometry, within 5 mm (both are at the centimetre level).
  EXPECT_LE(r.ate_corrected_m, r.ate_odometry_m + 0.005);
  EXPECT_LE(r.gap_corrected_m, r.gap_odometry_m + 0.005);
  EXPECT_LT(r.ate_corrected_m, 0.09);
  EXPECT_GE(r.stats.keyframes, 250u);  // 304 m at 1 m spacing
  EXPECT_LE(r.stats.keyframes, 310u);
}

TEST(BackendPipelineSim, RunThatNeverRevisitsHasNoLoop) {
  // Handheld at 1.3 m/s for 90 s: 115 m along the 304 m campus track, never back. A second
  // back-end with a permissive search (40 m radius, Scan Context distance up to 0.5) gets
  // candidates: whatever it accepts must agree with the ground truth (two keyframes that see
  // the same buildings from 30 m apart are a valid, not a false, loop).
  const sim::Recording rec = campus("handheld", 90.0);
  BackendConfig permissive = backendConfig();
  permissive.loop.search_radius_m = 40.0;
  permissive.loop.descriptor.max_distance = 0.5;
  const std::vector<BackendRun> runs = runWithBackends(rec, {backendConfig(), permissive});
  const BackendRun& r = runs[0];
  printRun("campus handheld 90 s", r);
  printRun("campus handheld 90 s, permissive search", runs[1]);
  const auto [loop_m, loop_rad] = worstLoopError(rec, runs[1]);
  std::printf("[figures] permissive: worst loop error against the truth %.4f m, %.3f deg\n", loop_m,
              loop_rad * 180 / M_PI);
  EXPECT_GT(runs[1].stats.loop.icp_runs, 20u) << "the permissive search verifies candidates";
  // Measured (realistic defaults, seed 1): 3 loops between keyframes ~30 m apart, worst 0.278 m /
  // 0.646 deg against the truth; ATE 0.0285 -> 0.0256 m.
  EXPECT_LT(loop_m, 0.5);
  EXPECT_LT(loop_rad, 0.02);
  EXPECT_LE(runs[1].ate_corrected_m, runs[1].ate_odometry_m + 0.005);
  EXPECT_GE(r.stats.keyframes, 80u);
  EXPECT_GT(r.stats.loop.queries, 50u);
  EXPECT_EQ(r.stats.loops_accepted, 0u);
  EXPECT_TRUE(r.stats.optimizations == 0u);
  EXPECT_LE(r.ate_corrected_m, r.ate_odometry_m + 1e-9) << "no loop: no correction";
}

}  // namespace
}  // namespace pointwise_lio::backend
