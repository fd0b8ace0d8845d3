// GPS fixes: the antenna (IMU pose + lever arm) rotated into ENU and converted to WGS84,
// round-tripped through GeographicLib; the noise statistics; outages (listed and random); the
// other sensors unchanged when GPS is enabled; the same stream order as the stored recording.
#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

#include "pointwise_lio/sim/simulator.hpp"

namespace pointwise_lio::sim {
namespace {

SimConfig gpsConfig(double duration_s = 40.0) {
  SimConfig c;
  c.scene = "park";
  c.trajectory = "long_loop";
  c.duration_s = duration_s;
  c.lidar_enabled = false;
  c.gps.enable = true;
  c.gps.rate_hz = 5.0;
  c.gps.horizontal_noise_m = 0.4;
  c.gps.vertical_noise_m = 0.9;
  c.gps.yaw_enu_world_rad = 0.7;
  c.gps.lever_arm_imu = Eigen::Vector3d(0.3, -0.2, 0.5);
  return c;
}

GroundTruthPose truthAt(const Recording& rec, double t) {
  for (const GroundTruthPose& g : rec.ground_truth) {
    if (std::abs(g.t - t) < 1e-9) return g;
  }
  ADD_FAILURE() << "no ground-truth pose at " << t;
  return GroundTruthPose();
}

TEST(Gps, NoiseFreeFixIsTheAntennaInEnu) {
  SimConfig c = gpsConfig(20.0);
  c.gps.horizontal_noise_m = 0.0;
  c.gps.vertical_noise_m = 0.0;
  const Recording rec = simulate(c);
  ASSERT_EQ(rec.gps.size(), 101u);  // 20 s at 5 Hz, both ends
  GeographicLib::LocalCartesian enu(c.gps.origin_latitude_deg, c.gps.origin_longitude_deg,
                                    c.gps.origin_altitude_m);
  const Eigen::AngleAxisd R_enu_world(c.gps.yaw_enu_world_rad, Eigen::Vector3d::UnitZ());
  for (const GpsSample& fix : rec.gps) {
    const GroundTruthPose g = truthAt(rec, fix.t);
    const Eigen::Vector3d p_enu =
        R_enu_world * (g.p_world_imu + g.q_world_imu * c.gps.lever_arm_imu);
    double e = 0, n = 0, u = 0;
    enu.Forward(fix.latitude_deg, fix.longitude_deg, fix.altitude_m, e, n, u);
    EXPECT_LT((Eigen::Vector3d(e, n, u) - p_enu).norm(), 1e-6) << "t " << fix.t;
    EXPECT_LT((fix.p_enu_true - p_enu).norm(), 1e-9);
  }
  // The origin is the world origin: the park's track is ~100 m from it, at ~47.4 deg N.
  EXPECT_NEAR(rec.gps.front().latitude_deg, c.gps.origin_latitude_deg, 0.01);
}

TEST(Gps, NoiseHasTheConfiguredStd) {
  const SimConfig c = gpsConfig(200.0);
  const Recording rec = simulate(c);
  GeographicLib::LocalCartesian enu(c.gps.origin_latitude_deg, c.gps.origin_longitude_deg,
                                    c.gps.origin_altitude_m);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  for (const GpsSample& fix : rec.gps) {
    double e = 0, n = 0, u = 0;
    enu.Forward(fix.latitude_deg, fix.longitude_deg, fix.altitude_m, e, n, u);
    const Eigen::Vector3d d = Eigen::Vector3d(e, n, u) - fix.p_enu_true;
    sum += d;
    sum2 += d.cwiseAbs2();
    EXPECT_DOUBLE_EQ(fix.covariance_enu(0, 0), 0.16);
    EXPECT_DOUBLE_EQ(fix.covariance_enu(2, 2), 0.81);
    EXPECT_EQ(fix.covariance_enu(0, 1), 0.0);
  }
  const double n = static_cast<double>(rec.gps.size());
  ASSERT_EQ(n, 1001.0);
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d std = (sum2 / n - mean.cwiseAbs2()).cwiseSqrt();
  EXPECT_NEAR(std.x(), 0.4, 0.04);
  EXPECT_NEAR(std.y(), 0.4, 0.04);
  EXPECT_NEAR(std.z(), 0.9, 0.09);
  EXPECT_LT(mean.head<2>().norm(), 0.06);
}

TEST(Gps, NoFixesInsideListedOutages) {
  SimConfig c = gpsConfig(60.0);
  c.gps.outages = {{10.0, 20.0}, {35.5, 41.0}};
  const Recording rec = simulate(c);
  for (const GpsSample& fix : rec.gps) {
    const double t = fix.t - c.start_time_s;
    EXPECT_FALSE(t >= 10.0 && t <= 20.0) << t;
    EXPECT_FALSE(t >= 35.5 && t <= 41.0) << t;
  }
  // 301 epochs, 51 + 28 inside the outages.
  EXPECT_EQ(rec.gps.size(), 301u - 51u - 28u);
  // The fixes outside the outages are the same as without them (noise drawn for every epoch).
  SimConfig no_outage = c;
  no_outage.gps.outages.clear();
  const Recording full = simulate(no_outage);
  EXPECT_EQ(rec.gps.back().latitude_deg, full.gps.back().latitude_deg);
}

TEST(Gps, RandomOutagesLastTheirDuration) {
  SimConfig c = gpsConfig(300.0);
  c.gps.outage_rate_per_s = 0.02;
  c.gps.outage_duration_s = 8.0;
  const Recording rec = simulate(c);
  int gaps = 0;
  for (std::size_t i = 1; i < rec.gps.size(); ++i) {
    const double gap = rec.gps[i].t - rec.gps[i - 1].t;
    if (gap > 0.2 + 1e-6) {
      ++gaps;
      EXPECT_GE(gap, 8.0 - 1e-6);
    }
  }
  EXPECT_GE(gaps, 2) << "about 6 outages expected in 300 s";
  EXPECT_LE(gaps, 12);
}

TEST(Gps, OtherSensorsUnchangedAndStreamInOrder) {
  SimConfig c = gpsConfig(10.0);
  SimConfig off = c;
  off.gps.enable = false;
  const Recording with = simulate(c), without = simulate(off);
  ASSERT_EQ(with.imu.size(), without.imu.size());
  EXPECT_EQ(with.imu.back().gyro_imu, without.imu.back().gyro_imu);
  EXPECT_TRUE(without.gps.empty());
  // Streamed: each fix before the first pose at or after it, same fixes as stored.
  std::vector<GpsSample> streamed;
  double last_pose_t = -1.0;
  RecordingStream stream;
  stream.on_imu = [&](const GroundTruthPose& g, const core::ImuSample*) { last_pose_t = g.t; };
  stream.on_gps = [&](const GpsSample& fix) {
    EXPECT_LT(last_pose_t, fix.t);
    streamed.push_back(fix);
  };
  const Recording header = simulateStream(c, stream);
  ASSERT_EQ(streamed.size(), with.gps.size());
  EXPECT_EQ(header.gps_count, with.gps.size());
  EXPECT_EQ(streamed.back().longitude_deg, with.gps.back().longitude_deg);
}

TEST(Gps, InvalidOptionsThrow) {
  SimConfig c = gpsConfig();
  c.gps.rate_hz = 0.0;
  EXPECT_THROW(simulate(c), std::invalid_argument);
  c = gpsConfig();
  c.gps.outages = {{5.0, 2.0}};
  EXPECT_THROW(simulate(c), std::invalid_argument);
  c = gpsConfig();
  c.gps.horizontal_noise_m = -1.0;
  EXPECT_THROW(simulate(c), std::invalid_argument);
}

}  // namespace
}  // namespace pointwise_lio::sim
