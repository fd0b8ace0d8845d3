// InputMonitor: the node's timing and frame checks (issue 7's node-side faults), one test per
// fault, each on stamps as a driver or a looped bag produces them.
#include "pointwise_lio/ros/input_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pointwise_lio::ros1 {
namespace {

constexpr double kT0 = 1700000000.0;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct Feed {
  std::vector<InputVerdict> warnings;  ///< verdicts with a message
  std::size_t accepted = 0, dropped = 0, resets = 0;
  double last_t = 0.0;
};

// IMU samples at `rate_hz` in [t_begin, t_end).
Feed feedImu(InputMonitor& monitor, double t_begin, double t_end, double rate_hz) {
  Feed feed;
  const long count = std::lround((t_end - t_begin) * rate_hz);
  for (long i = 0; i < count; ++i) {
    const double t = t_begin + static_cast<double>(i) / rate_hz;
    feed.last_t = t;
    const InputVerdict v = monitor.checkImu(t, "imu_link");
    if (!v.message.empty()) feed.warnings.push_back(v);
    feed.accepted += v.action == InputAction::kAccept;
    feed.dropped += v.action == InputAction::kDrop;
    feed.resets += v.action == InputAction::kReset;
  }
  return feed;
}

TEST(InputMonitor, SteadyStreamsPassSilently) {
  InputMonitor monitor{InputMonitorConfig{}};
  for (int s = 0; s < 50; ++s) {
    const Feed imu = feedImu(monitor, kT0 + 0.1 * s, kT0 + 0.1 * (s + 1), 200.0);
    EXPECT_TRUE(imu.warnings.empty()) << imu.warnings.front().message;
    EXPECT_EQ(imu.accepted, 20u);
    const InputVerdict scan = monitor.checkCloud(kT0 + 0.1 * s, "lidar_link");
    EXPECT_EQ(scan.action, InputAction::kAccept);
    EXPECT_EQ(scan.message + scan.note, "");
  }
  const InputMonitorCounters& c = monitor.counters();
  EXPECT_NEAR(c.imu_rate_hz, 200.0, 1.0);
  EXPECT_NEAR(c.imu_nominal_rate_hz, 200.0, 1.0);
  EXPECT_EQ(c.clock_jumps + c.imu_gaps + c.imu_backwards + c.scans_off_clock, 0u);
  EXPECT_EQ(c.frames, "");
}

TEST(InputMonitor, ImuTimeGoingBackIsDroppedAndNamed) {
  InputMonitor monitor{InputMonitorConfig{}};
  const double last = feedImu(monitor, kT0, kT0 + 1.0, 200.0).last_t;
  InputVerdict v = monitor.checkImu(last - 0.003, "imu_link");
  EXPECT_EQ(v.action, InputAction::kDrop);
  EXPECT_TRUE(contains(v.message, "IMU stamp on /imu went back by 0.003000 s")) << v.message;
  v = monitor.checkImu(last, "imu_link");  // repeated stamp
  EXPECT_EQ(v.action, InputAction::kDrop);
  EXPECT_TRUE(contains(v.message, "repeated")) << v.message;
  EXPECT_EQ(monitor.counters().imu_backwards, 2u);
  // The dropped samples did not move the reference: the stream goes on normally.
  EXPECT_EQ(monitor.checkImu(last + 0.005, "imu_link").action, InputAction::kAccept);
}

TEST(InputMonitor, ClockJumpBackResetsOnceAndCarriesOn) {
  InputMonitor monitor{InputMonitorConfig{}};
  feedImu(monitor, kT0, kT0 + 3.0, 200.0);
  monitor.checkCloud(kT0 + 2.9, "lidar_link");
  // The bag loops: stamps start again 3 s earlier.
  InputVerdict v = monitor.checkImu(kT0, "imu_link");
  ASSERT_EQ(v.action, InputAction::kReset);
  EXPECT_TRUE(contains(v.message, "clock jumped back by 2.995 s on /imu")) << v.message;
  EXPECT_TRUE(contains(v.message, "health/clock_jump_back")) << v.message;
  monitor.restart();  // what the node does after resetting the pipeline
  EXPECT_EQ(monitor.checkImu(kT0, "imu_link").action, InputAction::kAccept);
  const Feed after = feedImu(monitor, kT0 + 0.005, kT0 + 2.0, 200.0);
  EXPECT_EQ(after.resets + after.dropped, 0u);
  EXPECT_EQ(monitor.checkCloud(kT0 + 0.1, "lidar_link").action, InputAction::kAccept);
  EXPECT_EQ(monitor.counters().clock_jumps, 1u);
  // A jump seen first on the LiDAR topic resets too.
  v = monitor.checkCloud(kT0 - 5.0, "lidar_link");
  EXPECT_EQ(v.action, InputAction::kReset);
  EXPECT_TRUE(contains(v.message, "on /points")) << v.message;
}

TEST(InputMonitor, ImuGapsWarnAt500msAndResetAt5s) {
  InputMonitor monitor{InputMonitorConfig{}};
  const double last = feedImu(monitor, kT0, kT0 + 2.0, 200.0).last_t;
  InputVerdict v = monitor.checkImu(last + 0.5, "imu_link");
  EXPECT_EQ(v.action, InputAction::kAccept);
  EXPECT_TRUE(contains(v.message, "IMU gap of 0.500 s on /imu")) << v.message;
  EXPECT_TRUE(contains(v.message, "node/imu_gap_warn")) << v.message;
  const double resumed = feedImu(monitor, last + 0.505, last + 2.5, 200.0).last_t;
  v = monitor.checkImu(resumed + 5.0, "imu_link");
  EXPECT_EQ(v.action, InputAction::kReset);
  EXPECT_TRUE(contains(v.message, "no IMU data on /imu for 5.00 s")) << v.message;
  EXPECT_TRUE(contains(v.message, "health/max_imu_gap = 2.0 s")) << v.message;
  const InputMonitorCounters& c = monitor.counters();
  EXPECT_EQ(c.imu_gaps, 1u);
  EXPECT_EQ(c.imu_gap_resets, 1u);
  EXPECT_NEAR(c.largest_imu_gap_s, 5.0, 1e-5);  // stamps near 1.7e9 s hold ~0.2 us
  EXPECT_EQ(c.imu_rate_drops, 0u) << "a gap is not a rate drop";
}

TEST(InputMonitor, RateDropIsReportedOncePerEpisode) {
  InputMonitor monitor{InputMonitorConfig{}};
  Feed feed = feedImu(monitor, kT0, kT0 + 3.0, 200.0);
  EXPECT_TRUE(feed.warnings.empty());
  feed = feedImu(monitor, kT0 + 3.0, kT0 + 6.0, 50.0);  // driver falls back to 50 Hz
  ASSERT_EQ(feed.warnings.size(), 1u);
  EXPECT_TRUE(contains(feed.warnings[0].message, "IMU rate on /imu dropped to"))
      << feed.warnings[0].message;
  EXPECT_TRUE(contains(feed.warnings[0].message, "(nominal 200.0 Hz")) << feed.warnings[0].message;
  EXPECT_EQ(feed.accepted, 150u) << "a low rate is reported, not dropped";
  feed = feedImu(monitor, kT0 + 6.0, kT0 + 9.0, 200.0);
  ASSERT_EQ(feed.warnings.size(), 1u);
  EXPECT_TRUE(contains(feed.warnings[0].message, "recovered")) << feed.warnings[0].message;
  EXPECT_EQ(monitor.counters().imu_rate_drops, 1u);
  EXPECT_NEAR(monitor.counters().imu_rate_hz, 200.0, 2.0);
}

TEST(InputMonitor, ScanSecondsAwayFromTheImuIsDropped) {
  InputMonitor monitor{InputMonitorConfig{}};
  feedImu(monitor, kT0, kT0 + 1.0, 200.0);
  EXPECT_EQ(monitor.checkCloud(kT0 + 0.9, "lidar_link").action, InputAction::kAccept);
  InputVerdict v = monitor.checkCloud(kT0 + 6.0, "lidar_link");
  EXPECT_EQ(v.action, InputAction::kDrop);
  EXPECT_TRUE(contains(v.message,
                       "scan on /points stamped +5.005 s from the latest IMU sample on "
                       "/imu"))
      << v.message;
  EXPECT_TRUE(contains(v.message, "clock_mismatch_s")) << v.message;
  // A scan stamped before the previous one (by less than a clock jump) is dropped as well.
  v = monitor.checkCloud(kT0 + 0.8, "lidar_link");
  EXPECT_EQ(v.action, InputAction::kDrop);
  EXPECT_TRUE(contains(v.message, "before the previous one")) << v.message;
  EXPECT_EQ(monitor.checkCloud(kT0 + 0.99, "lidar_link").action, InputAction::kAccept);
  EXPECT_EQ(monitor.counters().scans_off_clock, 1u);
  EXPECT_EQ(monitor.counters().scans_backwards, 1u);
}

TEST(InputMonitor, FrameMismatchIsNotedOnceNamingBoth) {
  InputMonitor monitor{InputMonitorConfig{}};
  InputVerdict v = monitor.checkCloud(kT0, "velodyne");
  EXPECT_EQ(v.action, InputAction::kAccept);
  EXPECT_TRUE(contains(v.note, "'velodyne' on /points vs node/lidar_frame 'lidar_link'")) << v.note;
  EXPECT_TRUE(contains(v.note, "set node/lidar_frame: velodyne")) << v.note;
  EXPECT_EQ(monitor.checkCloud(kT0 + 0.1, "velodyne").note, "") << "noted once";
  EXPECT_EQ(monitor.checkCloud(kT0 + 0.2, "").note, "") << "empty frame_id: nothing to compare";
  v = monitor.checkImu(kT0 + 0.2, "imu");
  EXPECT_TRUE(contains(v.note, "'imu' on /imu vs node/imu_frame 'imu_link'")) << v.note;
  EXPECT_TRUE(contains(monitor.counters().frames, "velodyne")) << monitor.counters().frames;

  InputMonitorConfig quiet;
  quiet.check_frames = false;
  InputMonitor off{quiet};
  EXPECT_EQ(off.checkCloud(kT0, "velodyne").note, "");
}

}  // namespace
}  // namespace pointwise_lio::ros1
