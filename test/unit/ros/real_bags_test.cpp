// The adapters on real Ouster recordings ($PWLIO_REAL_DATA/ouster, see its README): every cloud
// parses with the right counts and per-point times, and the clock mismatch of
// os1_64_driver_2scans.bag (IMU on the sensor clock, clouds on Unix time) is detected.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cstdlib>

#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/imu_adapter.hpp"
#include "real_data.hpp"

namespace pointwise_lio::ros1 {
namespace {

struct BagCase {
  std::string file;
  std::string cloud_topic;
  std::string imu_topic;
  std::string frame_id;
  std::size_t scans;
  std::uint32_t rings;
  std::uint32_t columns;
};

const std::vector<BagCase> kBags = {
    {"os1_64_driver_2scans.bag", "/os1_cloud_node/points", "/os1_cloud_node/imu", "os1_lidar", 2,
     64, 2048},
    {"os0_32_1scan.bag", "/os_cloud_node/points", "/os_cloud_node/imu", "os_lidar", 1, 32, 1024},
    {"os0_128_1scan.bag", "/os_cloud_node/points", "/os_cloud_node/imu", "os_lidar", 1, 128, 1024},
    {"os2_128_1scan.bag", "/os_cloud_node/points", "/os_cloud_node/imu", "os_lidar", 1, 128, 1024},
    {"os1_128_3scans.bag", "/os_cloud_node/points", "/os_cloud_node/imu", "os_lidar", 3, 128,
     1024},
};

std::string bagPath(const BagCase& c) { return test::realDataDir() + "/ouster/" + c.file; }

/// Ends the test (a failure in CI, a skip elsewhere) unless every clip of kBags is there.
#define REQUIRE_ALL_CLIPS()                                                   \
  for (const BagCase& c : kBags) {                                          \
    PWLIO_REQUIRE_REAL_CLIP(clip_path, "ouster/" + c.file);                 \
  }

// Checks one converted cloud against the raw message: same valid points in the same order, times
// = header + t ns, non-decreasing along each row (ring), within one 0.1 s sweep.
void checkCloud(const sensor_msgs::PointCloud2& msg, const CloudResult& r) {
  sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x"), y(msg, "y"), z(msg, "z");
  sensor_msgs::PointCloud2ConstIterator<std::uint32_t> t(msg, "t");
  const double header = msg.header.stamp.toSec();
  std::size_t k = 0, valid = 0, non_monotonic = 0;
  double row_last = -1.0, t_min = 1e300, t_max = -1e300;
  for (std::size_t i = 0; i < msg.width * msg.height; ++i, ++x, ++y, ++z, ++t) {
    if (i % msg.width == 0) row_last = -1.0;
    const Eigen::Vector3f p(*x, *y, *z);
    if (!p.allFinite() || p.squaredNorm() <= 1e-12f) continue;
    ++valid;
    ASSERT_LT(k, r.scan.points.size());
    const auto& point = r.scan.points[k++];
    ASSERT_EQ(point.p_lidar, p) << "point " << i;
    ASSERT_NEAR(point.t, header + 1e-9 * *t, 1e-6) << "point " << i;
    if (point.t < row_last) ++non_monotonic;
    row_last = point.t;
    t_min = std::min(t_min, point.t);
    t_max = std::max(t_max, point.t);
  }
  EXPECT_EQ(k, r.scan.points.size());
  EXPECT_EQ(valid, r.scan.points.size());
  EXPECT_EQ(non_monotonic, 0u);
  EXPECT_GT(valid, msg.width * msg.height / 4) << "most returns are valid in these scans";
  EXPECT_GT(t_max - t_min, 0.09);
  EXPECT_LT(t_max - t_min, 0.105);
  EXPECT_GE(t_min, header - 1e-9);
}

TEST(RealOusterBags, EveryCloudParsesWithRelativeNanosecondTimes) {
  REQUIRE_ALL_CLIPS();
  for (const auto& c : kBags) {
    SCOPED_TRACE(c.file);
    rosbag::Bag bag(bagPath(c), rosbag::bagmode::Read);
    CloudAdapter adapter(CloudInputConfig{});
    ImuAdapter imu(ImuInputConfig{});
    std::size_t scans = 0, imu_ok = 0;
    for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
      if (m.getTopic() == c.cloud_topic) {
        const auto msg = m.instantiate<sensor_msgs::PointCloud2>();
        ASSERT_TRUE(msg);
        EXPECT_EQ(msg->header.frame_id, c.frame_id);
        EXPECT_EQ(msg->height, c.rings);
        EXPECT_EQ(msg->width, c.columns);
        const CloudResult r = adapter.convert(*msg);
        ASSERT_TRUE(r.ok) << r.error;
        EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
        EXPECT_EQ(r.decision.field, "t");
        EXPECT_EQ(r.decision.datatype, "uint32");
        EXPECT_EQ(r.decision.unit, "ns");
        EXPECT_FALSE(r.decision.absolute);
        EXPECT_EQ(r.decision_changed, scans == 0);
        EXPECT_EQ(r.points_in, c.rings * c.columns);
        checkCloud(*msg, r);
        ++scans;
      } else if (m.getTopic() == c.imu_topic) {
        const auto msg = m.instantiate<sensor_msgs::Imu>();
        const ImuResult r = imu.convert(*msg);
        ASSERT_TRUE(r.ok) << r.error;
        EXPECT_NEAR(r.sample.accel_imu.norm(), 9.81, 2.0);  // m/s^2 (in g it would be ~1)
        EXPECT_LT(r.sample.gyro_imu.norm(), 0.3);  // rad/s, handheld at most
        ++imu_ok;
      }
    }
    EXPECT_EQ(scans, c.scans);
    EXPECT_GE(imu_ok, 10u);
  }
}

// Runs the clock checker over a bag with header stamps or with record times.
ClockCheck clockCheck(const BagCase& c, bool record_time) {
  rosbag::Bag bag(bagPath(c), rosbag::bagmode::Read);
  ClockChecker checker(2.0, c.imu_topic, c.cloud_topic);
  ClockCheck last;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    if (m.getTopic() == c.imu_topic) {
      const auto msg = m.instantiate<sensor_msgs::Imu>();
      const ClockCheck check =
          checker.addImuStamp(record_time ? m.getTime().toSec() : msg->header.stamp.toSec());
      if (check.decided) last = check;
    } else if (m.getTopic() == c.cloud_topic) {
      const auto msg = m.instantiate<sensor_msgs::PointCloud2>();
      const ClockCheck check =
          checker.addCloudStamp(record_time ? m.getTime().toSec() : msg->header.stamp.toSec());
      if (check.decided) last = check;
    }
  }
  return last;
}

TEST(RealOusterBags, ClockMismatchIsDetectedAndReceiveTimeFixesIt) {
  REQUIRE_ALL_CLIPS();
  const ClockCheck header = clockCheck(kBags[0], false);
  ASSERT_TRUE(header.decided);
  EXPECT_TRUE(header.mismatch);
  EXPECT_GT(header.offset_s, 1.5e9);  // Unix time vs ~1622 s since boot
  EXPECT_NE(header.message.find("time_source: receive"), std::string::npos);
  const ClockCheck receive = clockCheck(kBags[0], true);
  ASSERT_TRUE(receive.decided);
  EXPECT_FALSE(receive.mismatch) << receive.message;
  for (std::size_t i = 1; i < kBags.size(); ++i) {
    const ClockCheck same = clockCheck(kBags[i], false);
    EXPECT_TRUE(same.decided) << kBags[i].file;
    EXPECT_FALSE(same.mismatch) << kBags[i].file << ": " << same.message;
  }
}

}  // namespace
}  // namespace pointwise_lio::ros1
