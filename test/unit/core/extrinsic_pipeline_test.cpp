// Online extrinsic estimation end to end on the synthetic room: a start from an extrinsic that is
// 3 deg and 5 cm off converges to the truth, and the trajectory is close to the run with the true
// extrinsic. (The same on the simulator's handheld Ouster run: test/estimator/.)
#include <gtest/gtest.h>

#include <cstdio>

#include "pointwise_lio/core/pipeline.hpp"
#include "pointwise_lio/core/so3.hpp"
#include "rigid_alignment.hpp"
#include "synthetic_world.hpp"

namespace pointwise_lio::core {
namespace {

const Eigen::Vector3d kTrueTranslation(0.0, 0.0, 0.1);  // makeScans' default, R = I

struct ExtrinsicRun {
  double ate = 0.0;                ///< m, rms position error after a rigid alignment
  double rotation_error = 0.0;     ///< rad, final extrinsic rotation error
  double translation_error = 0.0;  ///< m, final extrinsic translation error
  double rotation_std = 0.0;       ///< rad, largest axis std of the final estimate
  double translation_std = 0.0;    ///< m
};

test::SyntheticConfig worldConfig() {
  test::SyntheticConfig sc;
  sc.duration_s = 16.0;
  sc.motion_scale = 1.5;  // roll/pitch up to 0.3/0.2 rad, yaw 0.9 rad: rotation about all axes
  sc.gyro_noise = 0.002;
  sc.accel_noise = 0.02;
  sc.range_noise = 0.01;
  return sc;
}

PipelineConfig pipelineConfig(const Eigen::Matrix3d& R, const Eigen::Vector3d& p, bool estimate) {
  PipelineConfig c;
  c.lidar.extrinsic_translation = {p.x(), p.y(), p.z()};
  c.lidar.extrinsic_rotation = {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
                                R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
  c.imu.gyro_noise_rad_s = 0.005;
  c.imu.accel_noise_m_s2 = 0.05;
  c.filter.estimate_extrinsic = estimate;
  return c;
}

ExtrinsicRun run(const test::SyntheticConfig& sc, const PipelineConfig& pc) {
  const std::vector<ImuSample> imu = test::makeImu(sc);
  const std::vector<Scan> scans = test::makeScans(sc, kTrueTranslation);
  Pipeline pipeline(pc);
  ExtrinsicRun r;
  std::vector<Eigen::Vector3d> est, gt;
  auto score = [&](const ProcessOutput& out) {
    for (const Odometry& o : out.odometry) {
      est.push_back(o.p_world_imu);
      gt.push_back(test::truePose(sc, o.t - sc.t0).p_world_imu);
    }
  };
  std::size_t next_scan = 0;
  for (const ImuSample& s : imu) {
    pipeline.addImu(s);
    while (next_scan < scans.size() && scans[next_scan].stamp + sc.scan_period_s <= s.t) {
      pipeline.addScan(scans[next_scan++]);
    }
    score(pipeline.process());
  }
  score(pipeline.flush());
  r.ate = eval::alignedRms(est, gt);
  const Eigen::Isometry3d T = pipeline.T_imu_lidar();
  r.rotation_error = so3::Log(T.linear()).norm();
  r.translation_error = (T.translation() - kTrueTranslation).norm();
  const Eigen::Matrix<double, 6, 1> var = pipeline.extrinsicCovariance().diagonal();
  r.rotation_std = std::sqrt(var.head<3>().maxCoeff());
  r.translation_std = std::sqrt(var.tail<3>().maxCoeff());
  return r;
}

TEST(ExtrinsicEstimation, ConvergesFromThreeDegreesAndFiveCentimetres) {
  const test::SyntheticConfig sc = worldConfig();
  const double deg = M_PI / 180.0;
  const Eigen::Matrix3d R_off = so3::Exp(3.0 * deg * Eigen::Vector3d(1, -1, 1).normalized());
  const Eigen::Vector3d p_off = kTrueTranslation + Eigen::Vector3d(0.03, -0.03, 0.03);
  const ExtrinsicRun truth =
      run(sc, pipelineConfig(Eigen::Matrix3d::Identity(), kTrueTranslation, false));
  const ExtrinsicRun fixed_wrong = run(sc, pipelineConfig(R_off, p_off, false));
  const ExtrinsicRun estimated = run(sc, pipelineConfig(R_off, p_off, true));
  std::printf(
      "[figures] ATE true extrinsic %.4f m; fixed wrong %.4f m; estimated from "
      "3 deg / 5.2 cm: %.4f m, extrinsic error %.3f deg (std %.3f) / %.2f cm (std %.2f)\n",
      truth.ate, fixed_wrong.ate, estimated.ate, estimated.rotation_error / deg,
      estimated.rotation_std / deg, 100 * estimated.translation_error,
      100 * estimated.translation_std);
  EXPECT_LT(estimated.rotation_error, 0.5 * deg);
  EXPECT_LT(estimated.translation_error, 0.01);
  EXPECT_LT(estimated.ate, truth.ate + 0.01);
  EXPECT_LT(estimated.ate, 0.5 * fixed_wrong.ate);
  // The estimate's own uncertainty shrank well below the prior (0.05 rad, 0.05 m).
  EXPECT_LT(estimated.rotation_std, 0.01);
  EXPECT_LT(estimated.translation_std, 0.02);
}

}  // namespace
}  // namespace pointwise_lio::core
