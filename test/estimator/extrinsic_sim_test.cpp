// Online LiDAR-IMU extrinsic estimation on the simulator's recordings (links pointwise_lio_sim):
// a start from an extrinsic 3 deg and 5 cm off the one the simulator used converges, and the
// trajectory error stays close to that of the run with the true extrinsic.
#include <gtest/gtest.h>

#include <cstdio>

#include "../regression/sim_run.hpp"

namespace pointwise_lio::regression {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct ExtrinsicScore {
  RunScore run;
  double rotation_error_deg = 0.0;
  double translation_error_m = 0.0;
  double rotation_std_deg = 0.0;  ///< largest axis std of the final estimate
  double translation_std_m = 0.0;
};

core::PipelineConfig withExtrinsic(core::PipelineConfig c, const Eigen::Matrix3d& R,
                                   const Eigen::Vector3d& p, bool estimate) {
  c.lidar.extrinsic_translation = {p.x(), p.y(), p.z()};
  c.lidar.extrinsic_rotation = {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
                                R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
  c.filter.estimate_extrinsic = estimate;
  return c;
}

// runPipeline() and then the final extrinsic of a second, identical pipeline run would double
// the cost; instead this feeds the data like runPipeline and scores with its helpers.
ExtrinsicScore runAndScore(const sim::Recording& rec, const core::PipelineConfig& config) {
  core::Pipeline pipeline(config);
  std::vector<Eigen::Vector3d> est, truth;
  const sim::GroundTruthPose g0 = rec.ground_truth.front();
  auto collect = [&](const core::ProcessOutput& out) {
    for (const core::Odometry& o : out.odometry) {
      est.push_back(o.p_world_imu);
      truth.push_back(groundTruthAt(rec.ground_truth, o.t).p_world_imu - g0.p_world_imu);
    }
  };
  feedRecording(rec, pipeline, collect);
  ExtrinsicScore score;
  score.run.ate_m = alignedRms(est, truth, &score.run.max_error_m);
  const Eigen::Isometry3d T = pipeline.T_imu_lidar();
  score.rotation_error_deg =
      core::so3::Log(rec.q_imu_lidar.toRotationMatrix().transpose() * T.linear()).norm() / kDeg;
  score.translation_error_m = (T.translation() - rec.p_imu_lidar).norm();
  const Eigen::Matrix<double, 6, 1> var = pipeline.extrinsicCovariance().diagonal();
  score.rotation_std_deg = std::sqrt(var.head<3>().maxCoeff()) / kDeg;
  score.translation_std_m = std::sqrt(var.tail<3>().maxCoeff());
  return score;
}

void print(const char* name, const ExtrinsicScore& s) {
  std::printf(
      "[figures] %s: ATE %.4f m (max %.4f), extrinsic error %.3f deg (std %.3f), "
      "%.2f cm (std %.2f)\n",
      name, s.run.ate_m, s.run.max_error_m, s.rotation_error_deg, s.rotation_std_deg,
      100 * s.translation_error_m, 100 * s.translation_std_m);
}

sim::Recording recording(const std::string& trajectory, double duration_s) {
  sim::SimConfig sc;
  sc.scene = "campus";
  sc.trajectory = trajectory;
  sc.lidar = "ouster_os1_64";
  sc.lidar_columns = 512;
  sc.duration_s = duration_s;
  sc.gyro_range_rad_s = 100.0;  // the spins of "aggressive" stay unclipped here
  return sim::simulate(sc);
}

void checkConvergence(const sim::Recording& rec, double max_rot_deg, double max_trans_m,
                      double ate_margin_m) {
  const core::PipelineConfig base = configFor(rec);
  const Eigen::Matrix3d R_true = rec.q_imu_lidar.toRotationMatrix();
  const Eigen::Matrix3d R_off =
      R_true * core::so3::Exp(3.0 * kDeg * Eigen::Vector3d(1, -1, 1).normalized());
  const Eigen::Vector3d p_off = rec.p_imu_lidar + Eigen::Vector3d(0.03, -0.03, 0.03);
  const ExtrinsicScore truth =
      runAndScore(rec, withExtrinsic(base, R_true, rec.p_imu_lidar, false));
  const ExtrinsicScore wrong = runAndScore(rec, withExtrinsic(base, R_off, p_off, false));
  const ExtrinsicScore estimated = runAndScore(rec, withExtrinsic(base, R_off, p_off, true));
  print("true extrinsic, fixed", truth);
  print("3 deg / 5.2 cm off, fixed", wrong);
  print("3 deg / 5.2 cm off, estimated", estimated);
  EXPECT_LT(estimated.rotation_error_deg, max_rot_deg);
  EXPECT_LT(estimated.translation_error_m, max_trans_m);
  EXPECT_LT(estimated.run.ate_m, truth.run.ate_m + ate_margin_m);
  EXPECT_LT(estimated.run.ate_m, wrong.run.ate_m);
}

TEST(ExtrinsicSim, HandheldOusterConverges) {
  // Realistic defaults, measured: 0.111 deg, 1.76 cm; ATE 0.0168 m (true extrinsic 0.0102 m,
  // the 3 deg / 5.2 cm error fixed 0.0194 m).
  checkConvergence(recording("handheld", 30.0), 0.22, 0.035, 0.01);
}

TEST(ExtrinsicSim, AggressiveRotationOusterConverges) {
  // Realistic defaults, measured: 0.076 deg, 1.10 cm (the Ouster's beam calibration errors
  // bias the translation); the 3 deg / 5.2 cm start error fixed: ATE 3.7 m, estimated: 0.030 m.
  checkConvergence(recording("aggressive", 30.0), 0.15, 0.02, 0.01);
}

}  // namespace
}  // namespace pointwise_lio::regression
