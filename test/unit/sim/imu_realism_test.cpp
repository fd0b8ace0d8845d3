// IMU realism: the presets' per-sample std (white noise as a density, vibration) at 100, 200
// and 400 Hz at rest and moving; the vibration is zero-mean with a bounded integral; the
// noise-free IMU mounted upside down and yawed dead-reckons onto the ground truth; scale,
// misalignment and drift are drawn per seed.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>

#include "pointwise_lio/sim/simulator.hpp"

namespace pointwise_lio::sim {
namespace {

/// A standing start of `standing_s`, then `moving_s` of motion; IMU only, no clipping.
SimConfig imuRecording(const std::string& trajectory, double rate_hz, double standing_s,
                       double moving_s) {
  SimConfig c;
  c.scene = "campus";
  c.trajectory = trajectory;
  c.lidar_enabled = false;
  c.imu_rate_hz = rate_hz;
  c.static_start_s = standing_s;
  c.duration_s = standing_s + moving_s;
  c.gyro_range_rad_s = 1e3;
  c.accel_range_m_s2 = 1e4;
  return c;
}

/// rms over the axes of the per-axis std of samples in [t0, t1) (s after the start).
struct SpreadOf {
  double gyro = 0.0, accel = 0.0;
};
SpreadOf standingSpread(const Recording& rec, double t0, double t1) {
  Eigen::Vector3d sg = Eigen::Vector3d::Zero(), sg2 = sg, sa = sg, sa2 = sg;
  int n = 0;
  for (const core::ImuSample& s : rec.imu) {
    const double t = s.t - rec.config.start_time_s;
    if (t < t0 || t >= t1) continue;
    sg += s.gyro_imu, sg2 += s.gyro_imu.cwiseAbs2();
    sa += s.accel_imu, sa2 += s.accel_imu.cwiseAbs2();
    ++n;
  }
  auto rms = [n](const Eigen::Vector3d& sum, const Eigen::Vector3d& sum2) {
    return std::sqrt((sum2 / n - (sum / n).cwiseAbs2()).mean());
  };
  return {rms(sg, sg2), rms(sa, sa2)};
}

class StandingStdAtRate : public ::testing::TestWithParam<double> {};

// The standing Spot: ~0.07 rad/s and ~0.7 m/s^2 per sample at 200 Hz, also at rest.
TEST_P(StandingStdAtRate, LeggedDefaultWithin15PercentOfThePreset) {
  const double rate = GetParam();
  const Recording rec = simulate(imuRecording("legged", rate, 20.0, 0.5));
  ASSERT_EQ(rec.imu_truth.preset, "legged_vibrating");
  const ImuErrorModel& m = rec.imu_truth.model;
  const SpreadOf spread = standingSpread(rec, 0.5, 19.5);
  const double gyro = expectedGyroStd(m, rate, false), accel = expectedAccelStd(m, rate, false);
  std::printf("legged %3.0f Hz standing: gyro %.4f (preset %.4f) accel %.3f (preset %.3f)\n", rate,
              spread.gyro, gyro, spread.accel, accel);
  EXPECT_NEAR(spread.gyro, gyro, 0.15 * gyro);
  EXPECT_NEAR(spread.accel, accel, 0.15 * accel);
  EXPECT_NEAR(rec.imu_truth.standing_gyro_std, spread.gyro, 0.02 * spread.gyro) << "meta.yaml's";
  if (rate == 200.0) {
    EXPECT_NEAR(gyro, 0.07, 0.007);
    EXPECT_NEAR(accel, 0.7, 0.07);
  }
}

INSTANTIATE_TEST_SUITE_P(Rates, StandingStdAtRate, ::testing::Values(100.0, 200.0, 400.0));

/// Every preset on its platform's trajectory: at rest and at full speed within 15 % (the
/// drone's rotors are above 100 Hz: at 100 Hz they alias, and keep their rms).
TEST(ImuPresets, MeasuredStdsMatchThePresetsAtRestAndMoving) {
  const std::pair<const char*, const char*> platforms[] = {
      {"quiet", "handheld"}, {"handheld", "handheld"}, {"drone", "drone"},
      {"legged", "legged"},  {"legged_vibrating", "legged"}};
  for (const auto& [preset, trajectory] : platforms) {
    for (double rate : {100.0, 200.0, 400.0}) {
      SimConfig c = imuRecording(trajectory, rate, 10.0, 30.0);
      c.imu_preset = preset;
      const ImuTruth t = simulate(c).imu_truth;
      for (bool moving : {false, true}) {
        const double g = expectedGyroStd(t.model, rate, moving);
        const double a = expectedAccelStd(t.model, rate, moving);
        const double mg = moving ? t.moving_gyro_std : t.standing_gyro_std;
        const double ma = moving ? t.moving_accel_std : t.standing_accel_std;
        EXPECT_NEAR(mg, g, 0.15 * g) << preset << " " << rate << " Hz moving " << moving;
        EXPECT_NEAR(ma, a, 0.15 * a) << preset << " " << rate << " Hz moving " << moving;
      }
    }
  }
}

TEST(ImuPresets, DefaultsFollowThePlatformAndCoverTheRange) {
  EXPECT_EQ(defaultImuPreset("legged"), "legged_vibrating");
  EXPECT_EQ(defaultImuPreset("drone"), "drone");
  EXPECT_EQ(defaultImuPreset("long_loop"), "vehicle");
  EXPECT_EQ(defaultImuPreset("long_open"), "vehicle");
  EXPECT_EQ(defaultImuPreset("handheld"), "handheld");
  EXPECT_EQ(defaultImuPreset("aggressive"), "handheld");
  for (const std::string& name : imuPresetNames()) {
    const ImuErrorModel m = imuPreset(name);
    for (bool moving : {false, true}) {
      EXPECT_GE(expectedGyroStd(m, 200.0, moving), 0.002 - 1e-9) << name;
      EXPECT_LE(expectedGyroStd(m, 200.0, moving), 0.1) << name;
      EXPECT_GE(expectedAccelStd(m, 200.0, moving), 0.02 - 1e-9) << name;
      EXPECT_LE(expectedAccelStd(m, 200.0, moving), 1.0) << name;
    }
  }
  EXPECT_THROW(imuPreset("spot"), std::invalid_argument);
}

/// Only the vibration of `preset` (no white noise, bias, scale or misalignment).
SimConfig vibrationOnly(const std::string& trajectory, const std::string& preset) {
  SimConfig c = imuRecording(trajectory, 200.0, 10.0, 10.0);
  ImuErrorModel m = imuPreset(preset);
  const VibrationModel vibration = m.vibration;
  m = imuPreset("quiet");
  m.gyro_noise_density = m.accel_noise_density = 0.0;
  m.gyro_bias_walk = m.accel_bias_walk = m.gyro_bias_initial = m.accel_bias_initial = 0.0;
  m.vibration = vibration;
  c.imu_model = m;
  return c;
}

// Integrated over 10 s at rest and 10 s walking, the vibration's velocity stays within a few
// cm/s, its displacement (velocity mean removed) sub-millimetre and its rotation a few mrad
// (measured 0.027 m/s, 0.32 mm, 3.0 mrad at the peaks of the footfall shocks; it does not grow:
// 0.3-1.3 mrad every 10 s over 120 s of walking).
TEST(ImuVibration, ZeroMeanWithBoundedIntegral) {
  for (const char* preset : {"legged_vibrating", "handheld"}) {
    const SimConfig c = vibrationOnly(preset == std::string("handheld") ? "handheld" : "legged",
                                      preset);
    SimConfig exact_config = c;
    exact_config.noise_free = true;
    const Recording rec = simulate(c), exact = simulate(exact_config);
    ASSERT_EQ(rec.imu.size(), exact.imu.size());
    for (int part = 0; part < 2; ++part) {  // 0: standing, 1: walking
      const std::size_t begin = part == 0 ? 0 : static_cast<std::size_t>(12.0 * 200.0);
      const std::size_t end = part == 0 ? static_cast<std::size_t>(10.0 * 200.0) : rec.imu.size();
      const double dt = 1.0 / c.imu_rate_hz;
      Eigen::Vector3d v = Eigen::Vector3d::Zero(), angle = Eigen::Vector3d::Zero();
      Eigen::Vector3d v_sum = Eigen::Vector3d::Zero(), mean = Eigen::Vector3d::Zero();
      double worst_v = 0.0, worst_angle = 0.0;
      std::vector<Eigen::Vector3d> velocity;
      for (std::size_t k = begin; k < end; ++k) {
        const Eigen::Vector3d a = rec.imu[k].accel_imu - exact.imu[k].accel_imu;
        mean += a / static_cast<double>(end - begin);
        v += a * dt;
        angle += (rec.imu[k].gyro_imu - exact.imu[k].gyro_imu) * dt;
        velocity.push_back(v);
        v_sum += v;
        worst_v = std::max(worst_v, v.norm());
        worst_angle = std::max(worst_angle, angle.norm());
      }
      const Eigen::Vector3d v_mean = v_sum / static_cast<double>(velocity.size());
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      double worst_x = 0.0;
      for (const Eigen::Vector3d& vk : velocity) {
        x += (vk - v_mean) * dt;
        worst_x = std::max(worst_x, x.norm());
      }
      std::printf("%s %s: mean %.2e m/s^2, |v| <= %.4f m/s, |x| <= %.3f mm, angle <= %.2f mrad\n",
                  preset, part ? "walking" : "standing", mean.norm(), worst_v, worst_x * 1e3,
                  worst_angle * 1e3);
      EXPECT_LT(mean.norm(), 2e-3) << preset << " part " << part;
      EXPECT_LT(worst_v, 0.05) << preset << " part " << part;
      EXPECT_LT(worst_x, 0.6e-3) << preset << " part " << part;
      EXPECT_LT(worst_angle, 5e-3) << preset << " part " << part;
    }
  }
}

Eigen::Quaterniond expq(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, w / a));
}

// The trajectory moves the body; an IMU mounted upside down and yawed 90 deg (a VectorNav on a
// Spot) measures in its own frame, and the ground truth is that frame's pose.
TEST(ImuMount, NoiseFreeUpsideDownImuDeadReckonsOntoTheGroundTruth) {
  for (const char* trajectory : {"legged", "handheld", "drone"}) {
    SimConfig c = imuRecording(trajectory, 400.0, 1.0, 9.0);
    c.noise_free = true;
    c.imu_mount = "upside_down_yaw90";
    const Recording rec = simulate(c);
    EXPECT_NEAR(rec.imu.front().accel_imu.norm(), 9.81, 1e-6);
    EXPECT_LT(rec.imu.front().accel_imu.z(), -9.6) << "upside down: gravity reads -z";
    Eigen::Quaterniond q = rec.ground_truth[0].q_world_imu;
    Eigen::Vector3d p = rec.ground_truth[0].p_world_imu, v = Eigen::Vector3d::Zero();
    double worst_p = 0.0, worst_q = 0.0;
    for (size_t k = 0; k + 1 < rec.imu.size(); ++k) {
      const double dt = rec.imu[k + 1].t - rec.imu[k].t;
      const Eigen::Vector3d w = 0.5 * (rec.imu[k].gyro_imu + rec.imu[k + 1].gyro_imu);
      const Eigen::Quaterniond q_next = q * expq(w * dt);
      const Eigen::Vector3d a0 = q * rec.imu[k].accel_imu + gravityWorld();
      const Eigen::Vector3d a1 = q_next * rec.imu[k + 1].accel_imu + gravityWorld();
      p += v * dt + (2.0 * a0 + a1) / 6.0 * dt * dt;
      v += 0.5 * (a0 + a1) * dt;
      q = q_next.normalized();
      const GroundTruthPose& gt = rec.ground_truth[k + 1];
      worst_p = std::max(worst_p, (p - gt.p_world_imu).norm());
      worst_q = std::max(worst_q, Eigen::AngleAxisd(gt.q_world_imu.conjugate() * q).angle());
    }
    std::printf("%s upside_down_yaw90: worst %.2e m, %.2e rad\n", trajectory, worst_p, worst_q);
    EXPECT_LT(worst_p, 1e-3) << trajectory;
    EXPECT_LT(worst_q, 1e-4) << trajectory;
  }
  const Eigen::Matrix3d R = rotationFromRpyDeg(imuMountRpyDeg("upside_down_yaw90"));
  EXPECT_TRUE(R.isApprox(Eigen::Matrix3d((Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) *
                                          Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                                             .toRotationMatrix()),
                         1e-12));
  EXPECT_EQ(imuMountRpyDeg("10,-5,90"), Eigen::Vector3d(10, -5, 90));
  EXPECT_THROW(imuMountRpyDeg("sideways"), std::invalid_argument);
}

// Scale factor (~0.3 %), misalignment (~0.1 deg) and the thermal drift are drawn per seed.
TEST(ImuErrors, ScaleMisalignmentAndDriftDrawnPerSeed) {
  SimConfig c = imuRecording("handheld", 200.0, 1.0, 1.0);
  const ImuTruth a = simulate(c).imu_truth;
  c.seed = 2;
  const ImuTruth b = simulate(c).imu_truth;
  EXPECT_NE(a.gyro_error_matrix, b.gyro_error_matrix);
  EXPECT_NE(a.accel_bias_drift, b.accel_bias_drift);
  double scale2 = 0.0, cross2 = 0.0;
  for (const ImuTruth* t : {&a, &b}) {
    for (const Eigen::Matrix3d* M : {&t->gyro_error_matrix, &t->accel_error_matrix}) {
      const Eigen::Matrix3d E = *M - Eigen::Matrix3d::Identity();
      scale2 += E.diagonal().squaredNorm() / 12.0;
      cross2 += (E.squaredNorm() - E.diagonal().squaredNorm()) / 24.0;
    }
  }
  EXPECT_NEAR(std::sqrt(scale2), 0.003, 0.0015) << "about 0.3 % per axis";
  EXPECT_NEAR(std::sqrt(cross2), 0.1 * M_PI / 180.0, 0.001) << "about 0.1 deg per term";
  EXPECT_GT(a.accel_bias_drift.norm(), 0.0);
  c.imu_preset = "quiet";
  EXPECT_EQ(simulate(c).imu_truth.gyro_error_matrix, Eigen::Matrix3d::Identity());
}

}  // namespace
}  // namespace pointwise_lio::sim
