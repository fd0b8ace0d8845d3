// Scan Context: the descriptor of a rotated view finds the rotation; the same place is near, a
// different place far; the ring key is rotation invariant; config checks.
#include "pointwise_lio/backend/scan_context.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "loop_detector_test_scene.hpp"
#include "pointwise_lio/core/config.hpp"

namespace pointwise_lio::backend {
namespace {

using test::pose;

constexpr double kDeg = M_PI / 180.0;

std::vector<Eigen::Vector3f> town(unsigned seed) {
  const auto boxes = test::randomBoxes(seed, 30, 45.0, {Eigen::Vector2d::Zero()}, 5.0);
  return test::sampleScene(boxes, 45.0, 0.4, seed + 100);
}

/// View of `world` from (x, y, 1.5 m high, yaw), 40 m around.
std::vector<Eigen::Vector3f> view(const std::vector<Eigen::Vector3f>& world, double x, double y,
                                  double yaw, unsigned seed) {
  return test::viewFrom(world, pose(x, y, 1.5, yaw), 40.0, 0.7, 0.02, seed);
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

TEST(ScanContext, BinsHoldTheHighestPointPlusOffset) {
  ScanContextConfig config;  // 20 rings x 60 sectors, 40 m: rings 2 m, sectors 6 deg
  const std::vector<Eigen::Vector3f> points = {
      {3.0f, 0.1f, 1.0f}, {3.0f, 0.1f, 2.5f}, {1.0f, -0.01f, -3.0f}, {50.0f, 0.0f, 1.0f}};
  const ScanContextDescriptor d = computeScanContext(points, config);
  ASSERT_EQ(d.bins.rows(), 20);
  ASSERT_EQ(d.bins.cols(), 60);
  EXPECT_FLOAT_EQ(d.bins(1, 0), 4.5f);  // r = 3 m -> ring 1, azimuth ~2 deg -> sector 0
  EXPECT_GT(d.bins(0, 59), 0.0f);       // below the offset: still occupied
  EXPECT_LT(d.bins(0, 59), 0.01f);
  EXPECT_EQ((d.bins.array() > 0.0f).count(), 2);  // the 50 m point is beyond max_radius
  EXPECT_FLOAT_EQ(d.ring_key(1), 1.0f / 60.0f);
}

TEST(ScanContext, FindsTheYawOfARotatedView) {
  const ScanContextConfig config;
  const auto world = town(1);
  const auto reference = computeScanContext(view(world, 0.0, 0.0, 0.0, 1), config);
  for (double yaw_deg : {-150.0, -90.0, -33.0, 0.0, 25.0, 75.0, 180.0}) {
    const auto query = computeScanContext(view(world, 0.3, -0.2, yaw_deg * kDeg, 2), config);
    double yaw = 0.0;
    const double distance = scanContextDistance(query, reference, &yaw);
    EXPECT_LT(distance, 0.15) << yaw_deg;
    // The query frame is the reference frame rotated by yaw_deg: a query azimuth a is
    // a + yaw_deg in the reference. One sector (6 deg) of quantisation.
    EXPECT_LE(std::abs(wrap(yaw - yaw_deg * kDeg)), 6.0 * kDeg) << yaw_deg << " got " << yaw;
    EXPECT_LT((query.ring_key - reference.ring_key).norm(), 0.5) << yaw_deg;
  }
}

TEST(ScanContext, SamePlaceIsNearDifferentPlaceIsFar) {
  const ScanContextConfig config;
  const auto world = town(1);
  const auto reference = computeScanContext(view(world, 0.0, 0.0, 0.0, 1), config);
  const auto same = computeScanContext(view(world, 1.0, 0.5, 1.0, 3), config);
  double same_distance = scanContextDistance(same, reference, nullptr);
  double worst_other = 1.0;
  for (unsigned seed : {2u, 3u, 4u, 5u}) {
    const auto other = computeScanContext(view(town(seed), 0.0, 0.0, 0.0, 4), config);
    worst_other = std::min(worst_other, scanContextDistance(other, reference, nullptr));
  }
  std::printf("same place %.3f, nearest other place %.3f\n", same_distance, worst_other);
  EXPECT_LT(same_distance, 0.15);
  EXPECT_GT(worst_other, config.max_distance);
  EXPECT_GT(worst_other, 2.0 * same_distance);
  // 20 m away in the same town: a different place as well.
  const auto moved = computeScanContext(view(world, 20.0, 0.0, 0.0, 5), config);
  EXPECT_GT(scanContextDistance(moved, reference, nullptr), config.max_distance);
}

TEST(ScanContext, DistanceIsSymmetricInItsYaw) {
  const ScanContextConfig config;
  const auto world = town(7);
  const auto a = computeScanContext(view(world, 0.0, 0.0, 0.0, 1), config);
  const auto b = computeScanContext(view(world, 0.0, 0.0, 60.0 * kDeg, 2), config);
  double yaw_ab = 0.0, yaw_ba = 0.0;
  const double d_ab = scanContextDistance(a, b, &yaw_ab);
  const double d_ba = scanContextDistance(b, a, &yaw_ba);
  EXPECT_NEAR(d_ab, d_ba, 1e-6);
  EXPECT_NEAR(wrap(yaw_ab + yaw_ba), 0.0, 1e-9);
  EXPECT_NEAR(yaw_ba, 60.0 * kDeg, 6.0 * kDeg);
}

TEST(ScanContext, EmptyOrMismatchedDescriptorsAreFar) {
  ScanContextConfig config;
  const auto empty = computeScanContext({}, config);
  const auto full = computeScanContext(view(town(1), 0.0, 0.0, 0.0, 1), config);
  EXPECT_DOUBLE_EQ(scanContextDistance(empty, full, nullptr), 1.0);
  config.sectors = 30;
  const auto coarse = computeScanContext(view(town(1), 0.0, 0.0, 0.0, 1), config);
  EXPECT_DOUBLE_EQ(scanContextDistance(coarse, full, nullptr), 1.0);
  EXPECT_DOUBLE_EQ(scanContextDistance(ScanContextDescriptor{}, full, nullptr), 1.0);
}

TEST(ScanContext, ValidateNamesTheParameter) {
  EXPECT_NO_THROW(ScanContextConfig{}.validate());
  ScanContextConfig bad;
  bad.rings = 0;
  EXPECT_THROW(bad.validate(), core::ConfigError);
  bad = ScanContextConfig{};
  bad.max_distance = 1.5;
  try {
    bad.validate();
    FAIL() << "max_distance 1.5 accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_distance"), std::string::npos);
  }
  bad = ScanContextConfig{};
  bad.max_radius_m = -1.0;
  EXPECT_THROW(bad.validate(), core::ConfigError);
}

}  // namespace
}  // namespace pointwise_lio::backend
