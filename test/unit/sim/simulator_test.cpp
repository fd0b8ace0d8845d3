// simulate(): the same seed gives the same recording, another seed another one; bad
// configurations are rejected naming the field; ground truth is at the IMU rate.
#include "pointwise_lio/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace pointwise_lio::sim {
namespace {

SimConfig small() {
  SimConfig c;
  c.scene = "corridor";
  c.trajectory = "legged";
  c.lidar = "velodyne_vlp16";
  c.duration_s = 3.2;
  return c;
}

bool sameRecording(const Recording& a, const Recording& b) {
  if (a.imu.size() != b.imu.size() || a.scans.size() != b.scans.size()) return false;
  for (size_t k = 0; k < a.imu.size(); ++k) {
    if (a.imu[k].t != b.imu[k].t || a.imu[k].gyro_imu != b.imu[k].gyro_imu ||
        a.imu[k].accel_imu != b.imu[k].accel_imu)
      return false;
  }
  for (size_t k = 0; k < a.scans.size(); ++k) {
    const auto& pa = a.scans[k].points;
    const auto& pb = b.scans[k].points;
    if (pa.size() != pb.size()) return false;
    for (size_t i = 0; i < pa.size(); ++i) {
      if (pa[i].t != pb[i].t || pa[i].p_lidar != pb[i].p_lidar) return false;
    }
  }
  return true;
}

TEST(Simulator, SameSeedSameRecordingOtherSeedOtherNoise) {
  const Recording a = simulate(small());
  const Recording b = simulate(small());
  EXPECT_TRUE(sameRecording(a, b));
  SimConfig other = small();
  other.seed = 2;
  const Recording c = simulate(other);
  EXPECT_FALSE(sameRecording(a, c));
  // The ground truth does not depend on the seed.
  ASSERT_EQ(a.ground_truth.size(), c.ground_truth.size());
  EXPECT_EQ(a.ground_truth.back().p_world_imu, c.ground_truth.back().p_world_imu);
}

TEST(Simulator, StreamedScansEqualStoredScans) {
  const Recording stored = simulate(small());
  size_t k = 0;
  bool same = true;
  const Recording streamed = simulate(
      small(), [&](const Recording& so_far, const core::Scan& scan, const ScanChannels& ch) {
        EXPECT_EQ(so_far.imu.size(), stored.imu.size()) << "IMU complete before the scans";
        same = same && k < stored.scans.size() &&
               scan.points.size() == stored.scans[k].points.size() &&
               ch.ring == stored.channels[k].ring &&
               scan.points.back().p_lidar == stored.scans[k].points.back().p_lidar;
        ++k;
      });
  EXPECT_TRUE(same);
  EXPECT_EQ(k, stored.scans.size());
  EXPECT_TRUE(streamed.scans.empty());
  EXPECT_EQ(streamed.scan_count, stored.scan_count);
  EXPECT_EQ(streamed.point_count, stored.point_count);
  EXPECT_GT(stored.point_count, 10000u);
}

// simulateStream(): every pose, sample and scan of the stored recording, in record-time order
// (all IMU samples stamped before a sweep's end arrive before its scan), with IMU dropouts,
// time jitter and a LiDAR clock offset; nothing is stored.
TEST(Simulator, StreamedRecordingEqualsStoredInRecordTimeOrder) {
  SimConfig c = small();
  c.imu_dropout_probability = 0.05;
  c.imu_time_jitter_s = 0.002;
  c.lidar_time_offset_s = 0.03;
  const Recording stored = simulate(c);
  Recording stream_rec;
  std::vector<core::ImuSample> imu;
  std::vector<GroundTruthPose> truth;
  std::size_t scans = 0, order_errors = 0, points = 0;
  bool started = false;
  RecordingStream stream;
  stream.on_start = [&](const Recording& h) {
    started = h.imu.empty() && h.ground_truth.empty();
    stream_rec = h;
  };
  stream.on_imu = [&](const GroundTruthPose& g, const core::ImuSample* s) {
    truth.push_back(g);
    if (s) imu.push_back(*s);
  };
  stream.on_scan = [&](const core::Scan& scan, const ScanChannels& ch) {
    const double sweep_end = scan.stamp - c.lidar_time_offset_s + stored.scan_period_s;
    for (const core::ImuSample& s : stored.imu) {  // every earlier sample already delivered
      if (s.t <= sweep_end && (imu.empty() || imu.back().t < s.t)) ++order_errors;
    }
    EXPECT_EQ(ch.ring, stored.channels[scans].ring);
    points += scan.points.size();
    ++scans;
  };
  const Recording streamed = simulateStream(c, stream);
  EXPECT_TRUE(started);
  EXPECT_EQ(stream_rec.gyro_bias_initial, stored.gyro_bias_initial);
  EXPECT_EQ(order_errors, 0u);
  ASSERT_EQ(imu.size(), stored.imu.size());
  ASSERT_LT(imu.size(), truth.size()) << "the dropouts must drop samples";
  for (std::size_t k = 0; k < imu.size(); ++k) {
    EXPECT_EQ(imu[k].t, stored.imu[k].t);
    EXPECT_EQ(imu[k].gyro_imu, stored.imu[k].gyro_imu);
  }
  ASSERT_EQ(truth.size(), stored.ground_truth.size());
  EXPECT_EQ(truth.back().p_world_imu, stored.ground_truth.back().p_world_imu);
  EXPECT_EQ(scans, stored.scans.size());
  EXPECT_EQ(points, stored.point_count);
  EXPECT_EQ(streamed.imu_count, stored.imu.size());
  EXPECT_EQ(streamed.scan_count, stored.scan_count);
  EXPECT_TRUE(streamed.imu.empty() && streamed.ground_truth.empty() && streamed.scans.empty());
}

TEST(Simulator, GroundTruthAtImuRate) {
  SimConfig c = small();
  c.imu_rate_hz = 250.0;
  c.lidar_enabled = false;
  const Recording r = simulate(c);
  ASSERT_EQ(r.ground_truth.size(), static_cast<size_t>(3.2 * 250) + 1);
  for (size_t k = 1; k < r.ground_truth.size(); ++k) {
    EXPECT_NEAR(r.ground_truth[k].t - r.ground_truth[k - 1].t, 1.0 / 250.0, 1e-9);
  }
  EXPECT_EQ(r.ground_truth.front().t, c.start_time_s);
}

void expectRejected(SimConfig c, const char* field) {
  try {
    simulate(c);
    ADD_FAILURE() << "accepted a bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::strstr(e.what(), field), nullptr) << e.what();
  }
}

TEST(Simulator, RejectsBadConfigurationsNamingTheField) {
  SimConfig c = small();
  c.imu_rate_hz = 1000;
  expectRejected(c, "imu_rate");
  c = small();
  c.duration_s = 1.2;
  expectRejected(c, "duration");
  c = small();
  c.lidar_errors.dropout_probability = 1.0;
  expectRejected(c, "dropout");
  c = small();
  c.imu_model = imuPreset("quiet");
  c.imu_model->gyro_noise_density = -1;
  expectRejected(c, "gyro_noise_density");
  c = small();
  c.scene = "mars";
  expectRejected(c, "scene");
  c = small();
  c.lidar = "kinect";
  expectRejected(c, "lidar");
  c = small();
  c.trajectory = "orbit";
  expectRejected(c, "trajectory");
}

}  // namespace
}  // namespace pointwise_lio::sim
