// The real core::Pipeline on simulated campus runs with the Backend fed what process() returns
// (unthreaded: deterministic): on the closed 304 m lap (trajectory "loop") at least one loop is
// accepted and the corrected trajectory is no worse than the odometry (the simulated odometry
// barely drifts: 1-2 cm over the lap); on a run that never comes back (handheld along 40% of
// the track) no loop is accepted. Figures printed as [figures] lines.
#include <gtest/gtest.h>

#include <cstdio>

#include "../regression/sim_run.hpp"
#include "pointwise_lio/backend/backend.hpp"

namespace pointwise_lio::backend {
namespace {

struct BackendRun {
  double ate_odometry_m = 0.0, ate_corrected_m = 0.0;
  double gap_odometry_m = 0.0, gap_corrected_m = 0.0;  ///< |p(end) - p(start)|
  double final_odometry_m = 0.0, final_corrected_m = 0.0;  ///< unaligned end-point errors
  BackendStats stats;
  std::vector<LoopClosure> loops;
};

Eigen::Isometry3d poseOf(const core::Odometry& o) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = o.q_world_imu.toRotationMatrix();
  T.translation() = o.p_world_imu;
  return T;
}

/// Runs the pipeline as sim_run.hpp does, feeding the back-end; scores both trajectories.
BackendRun runWithBackend(const sim::Recording& rec, const BackendConfig& config) {
  core::Pipeline pipeline(regression::configFor(rec));
  Backend backend(config);
  std::vector<core::Odometry> odometry;
  auto take = [&](core::ProcessOutput&& out) {
    backend.add(out);
    odometry.insert(odometry.end(), out.odometry.begin(), out.odometry.end());
  };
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
  return r;
}

void printRun(const char* name, const BackendRun& r) {
  const BackendStats& s = r.stats;
  std::printf("[figures] %s: %zu keyframes (%zu points, %.1f MB), %zu loops, %zu optimisations "
              "(last %.1f ms); ATE odometry %.4f m -> corrected %.4f m; end-to-start gap %.4f -> "
              "%.4f m; final error %.4f -> %.4f m\n",
              name, s.keyframes, s.keyframe_points, s.keyframe_points * 12e-6, s.loops_accepted,
              s.optimizations, s.last_solve_ms, r.ate_odometry_m, r.ate_corrected_m,
              r.gap_odometry_m, r.gap_corrected_m, r.final_odometry_m, r.final_corrected_m);
  std::printf("[figures] %s loop search: %zu queries, %zu radius + %zu Scan Context candidates, "
              "%zu ICP runs, %zu rejected (fitness), %zu rejected (correction), %.0f ms total\n",
              name, s.loop.queries, s.loop.candidates_radius, s.loop.candidates_scan_context,
              s.loop.icp_runs, s.loop.rejected_fitness, s.loop.rejected_correction,
              s.loop.total_detect_ms);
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
  for (const LoopClosure& l : r.loops) {
    EXPECT_GE(l.query_id - l.match_id, 200) << "a loop to the start of the lap, not nearby";
  }
  // No worse than the odometry, within 5 mm (both are at the centimetre level).
  EXPECT_LE(r.ate_corrected_m, r.ate_odometry_m + 0.005);
  EXPECT_LE(r.gap_corrected_m, r.gap_odometry_m + 0.005);
  EXPECT_LT(r.ate_corrected_m, 0.03);
  EXPECT_GE(r.stats.keyframes, 250u);  // 304 m at 1 m spacing
  EXPECT_LE(r.stats.keyframes, 310u);
}

TEST(BackendPipelineSim, RunThatNeverRevisitsHasNoLoop) {
  // Handheld at 1.3 m/s for 90 s: 115 m along the 304 m campus track, never back.
  const sim::Recording rec = campus("handheld", 90.0);
  const BackendRun r = runWithBackend(rec, backendConfig());
  printRun("campus handheld 90 s", r);
  EXPECT_GE(r.stats.keyframes, 80u);
  EXPECT_GT(r.stats.loop.queries, 50u);
  EXPECT_EQ(r.stats.loops_accepted, 0u);
  EXPECT_TRUE(r.stats.optimizations == 0u);
  EXPECT_LE(r.ate_corrected_m, r.ate_odometry_m + 1e-9) << "no loop: no correction";
}

}  // namespace
}  // namespace pointwise_lio::backend
