// Per-scan preprocessing: range and NaN filters, stride, time offset, voxel downsampling that
// keeps the point nearest each voxel centre with its own time, output sorted by time.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pointwise_lio/core/preprocess.hpp"

namespace pointwise_lio::core {
namespace {

TimedPoint point(double t, float x, float y, float z) {
  TimedPoint p;
  p.t = t;
  p.p_lidar = Eigen::Vector3f(x, y, z);
  return p;
}

TEST(Preprocess, VoxelKeepsPointNearestCentreWithItsTime) {
  // Voxel [1, 2)^3 centre (1.5, 1.5, 1.5): the point at 1.45 wins.
  const std::vector<TimedPoint> in = {point(3.0, 1.1f, 1.1f, 1.1f), point(1.0, 1.45f, 1.5f, 1.5f),
                                      point(2.0, 1.9f, 1.9f, 1.9f), point(0.5, 5.2f, 1.2f, 1.1f)};
  const std::vector<TimedPoint> out = voxelDownsample(in, 1.0);
  ASSERT_EQ(out.size(), 2u);
  bool found = false;
  for (const TimedPoint& p : out) {
    if (p.t == 1.0) {
      found = true;
      EXPECT_FLOAT_EQ(p.p_lidar.x(), 1.45f);
    }
    EXPECT_NE(p.t, 3.0);
    EXPECT_NE(p.t, 2.0);
  }
  EXPECT_TRUE(found);
}

TEST(Preprocess, FiltersRangesNansAppliesOffsetAndSorts) {
  Scan scan;
  scan.stamp = 10.0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  scan.points = {point(10.05, 5, 0, 0), point(10.01, 0.1f, 0, 0), point(10.02, nan, 0, 0),
                 point(10.00, 0, 8, 0), point(10.03, 500, 0, 0),  point(10.04, 0, 0, -3)};
  LidarConfig c;
  c.downsample_voxel_m = 0.0;
  c.time_offset_s = 0.5;
  const PreprocessResult r = preprocessScan(scan, c);
  EXPECT_EQ(r.points_in, 6u);
  EXPECT_EQ(r.points_invalid, 1u);
  EXPECT_EQ(r.points_filtered, 3u);  // NaN, too near, too far
  ASSERT_EQ(r.points.size(), 3u);
  EXPECT_DOUBLE_EQ(r.points[0].t, 10.5);
  EXPECT_DOUBLE_EQ(r.points[1].t, 10.54);
  EXPECT_DOUBLE_EQ(r.points[2].t, 10.55);
  EXPECT_DOUBLE_EQ(r.t_first, 10.5);
  EXPECT_DOUBLE_EQ(r.t_last, 10.55);
}

TEST(Preprocess, StrideKeepsEveryNthPoint) {
  Scan scan;
  for (int i = 0; i < 100; ++i) scan.points.push_back(point(i * 1e-3, 2.0f + 0.1f * i, 0, 0));
  LidarConfig c;
  c.downsample_voxel_m = 0.0;
  c.point_stride = 4;
  EXPECT_EQ(preprocessScan(scan, c).points.size(), 25u);
  c.downsample_voxel_m = 1.0;  // 0.1 m spacing along x: about 10 points per voxel
  const std::size_t n = preprocessScan(scan, c).points.size();
  EXPECT_GE(n, 9u);
  EXPECT_LE(n, 12u);
}

}  // namespace
}  // namespace pointwise_lio::core

namespace pointwise_lio::core {
namespace {

TEST(Preprocess, EvenSubsetKeepsExactlyTheBudgetSpreadOverTheScan) {
  std::vector<TimedPoint> in;
  for (int i = 0; i < 1000; ++i) in.push_back(point(i * 1e-4, static_cast<float>(i), 0, 0));
  const std::vector<TimedPoint> out = evenSubset(in, 300);
  ASSERT_EQ(out.size(), 300u);
  EXPECT_LT(out.front().p_lidar.x(), 5.0f);
  EXPECT_GT(out.back().p_lidar.x(), 995.0f);
  for (std::size_t i = 1; i < out.size(); ++i) {
    const float gap = out[i].p_lidar.x() - out[i - 1].p_lidar.x();
    EXPECT_GE(gap, 3.0f);
    EXPECT_LE(gap, 4.0f);
  }
  EXPECT_EQ(evenSubset(in, 0).size(), 1000u);
  EXPECT_EQ(evenSubset(in, 5000).size(), 1000u);
}

}  // namespace
}  // namespace pointwise_lio::core
