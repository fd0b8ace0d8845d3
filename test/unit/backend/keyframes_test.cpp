// KeyframeSelector: distance / rotation thresholds, the points' frame, voxel thinning, the
// point cap and the config checks.
#include "pointwise_lio/backend/keyframes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "pointwise_lio/core/config.hpp"

namespace pointwise_lio::backend {
namespace {

/// A 10 x 10 x 10 grid of points with spacing `step` starting at `origin`.
std::vector<Eigen::Vector3f> grid(float step, const Eigen::Vector3f& origin) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) pts.push_back(origin + step * Eigen::Vector3f(i, j, k));
  return pts;
}

Eigen::Isometry3d pose(double x, double yaw_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0.0, 0.0);
  T.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).matrix();
  return T;
}

KeyframeConfig noThinning() {
  KeyframeConfig c;
  c.voxel_m = 0.0;
  c.max_points = 0;
  c.min_points = 10;
  return c;
}

TEST(KeyframeSelector, FirstScanThenEveryDistance) {
  KeyframeSelector sel(noThinning());
  const auto pts = grid(0.5f, Eigen::Vector3f::Zero());
  std::vector<int> ids;
  std::vector<double> xs;
  for (int i = 0; i <= 100; ++i) {
    const double x = 0.05 * i;  // 5 m in 5 cm steps
    auto kf = sel.consider(i, pose(x, 0.0), Matrix6d::Identity(), pts);
    if (kf) {
      ids.push_back(kf->id);
      xs.push_back(x);
    }
  }
  ASSERT_EQ(ids.size(), 6u);  // 0, 1, 2, 3, 4, 5 m
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(ids[i], static_cast<int>(i));
    EXPECT_NEAR(xs[i], double(i), 0.051);
  }
}

TEST(KeyframeSelector, RotationAloneMakesAKeyframe) {
  KeyframeSelector sel(noThinning());
  const auto pts = grid(0.5f, Eigen::Vector3f::Zero());
  ASSERT_TRUE(sel.consider(0, pose(0, 0), Matrix6d::Identity(), pts));
  EXPECT_FALSE(sel.consider(1, pose(0, 14.0), Matrix6d::Identity(), pts));
  EXPECT_TRUE(sel.consider(2, pose(0, 15.5), Matrix6d::Identity(), pts));
  EXPECT_FALSE(sel.consider(3, pose(0.5, 20.0), Matrix6d::Identity(), pts));
}

TEST(KeyframeSelector, TooFewPointsNeverAKeyframe) {
  KeyframeConfig c = noThinning();
  c.min_points = 2000;
  KeyframeSelector sel(c);
  const auto pts = grid(0.5f, Eigen::Vector3f::Zero());  // 1000 points
  EXPECT_FALSE(sel.consider(0, pose(0, 0), Matrix6d::Identity(), pts));
  EXPECT_FALSE(sel.consider(1, pose(5, 0), Matrix6d::Identity(), pts));
}

TEST(KeyframeSelector, PointsInKeyframeImuFrameAndPoseKept) {
  KeyframeSelector sel(noThinning());
  Eigen::Isometry3d T_odom_imu = pose(3.0, 90.0);
  T_odom_imu.translation().z() = 1.0;
  Matrix6d cov = Matrix6d::Identity() * 0.01;
  cov(2, 2) = 0.5;
  const auto pts_odom = grid(0.3f, Eigen::Vector3f(-1, -2, 0));
  auto kf = sel.consider(12.5, T_odom_imu, cov, pts_odom);
  ASSERT_TRUE(kf);
  EXPECT_DOUBLE_EQ(kf->t, 12.5);
  EXPECT_TRUE(kf->T_odom_imu.isApprox(T_odom_imu));
  EXPECT_DOUBLE_EQ(kf->pose_covariance(2, 2), 0.5);
  ASSERT_EQ(kf->points_imu.size(), pts_odom.size());
  for (std::size_t i = 0; i < pts_odom.size(); ++i) {
    const Eigen::Vector3d back = T_odom_imu * kf->points_imu[i].cast<double>();
    EXPECT_LT((back - pts_odom[i].cast<double>()).norm(), 1e-5);
  }
}

TEST(KeyframeSelector, VoxelAndMaxPointsBoundTheStoredPoints) {
  KeyframeConfig c;
  c.voxel_m = 1.0;
  c.max_points = 20;
  c.min_points = 10;
  KeyframeSelector sel(c);
  // 0.25 m grid over 2.5 m: the points of 3 x 3 x 3 voxels.
  auto kf = sel.consider(0, Eigen::Isometry3d::Identity(), Matrix6d::Identity(),
                         grid(0.25f, Eigen::Vector3f(0.01f, 0.01f, 0.01f)));
  ASSERT_TRUE(kf);
  EXPECT_EQ(kf->points_imu.size(), 20u);  // 27 voxels, capped at 20
  std::set<std::tuple<int, int, int>> voxels;
  for (const auto& p : kf->points_imu) {
    voxels.emplace(int(std::floor(p.x())), int(std::floor(p.y())), int(std::floor(p.z())));
  }
  EXPECT_EQ(voxels.size(), 20u) << "one point per voxel";
}

TEST(VoxelDownsamplePoints, KeepsThePointNearestEachVoxelCentre) {
  const std::vector<Eigen::Vector3f> pts = {{0.1f, 0.1f, 0.1f},
                                            {0.45f, 0.55f, 0.5f},
                                            {0.9f, 0.9f, 0.9f},
                                            {1.2f, 0.2f, 0.2f},
                                            {-0.5f, -0.5f, -0.5f}};
  const auto out = voxelDownsamplePoints(pts, 1.0);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_TRUE(out[0].isApprox(pts[1]));  // nearest (0.5, 0.5, 0.5)
  EXPECT_TRUE(out[1].isApprox(pts[3]));
  EXPECT_TRUE(out[2].isApprox(pts[4]));
  EXPECT_EQ(voxelDownsamplePoints(pts, 0.0).size(), pts.size());
}

TEST(EvenSubsetPoints, SpreadsOverTheWholeRange) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 1000; ++i) pts.emplace_back(float(i), 0.f, 0.f);
  const auto out = evenSubsetPoints(pts, 10);
  ASSERT_EQ(out.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_FLOAT_EQ(out[i].x(), 100.f * i);
  EXPECT_EQ(evenSubsetPoints(pts, 0).size(), 1000u);
}

TEST(KeyframeSelector, ResetRestartsIdsAndTheFirstKeyframe) {
  KeyframeSelector sel(noThinning());
  const auto pts = grid(0.5f, Eigen::Vector3f::Zero());
  ASSERT_TRUE(sel.consider(0, pose(0, 0), Matrix6d::Identity(), pts));
  ASSERT_TRUE(sel.consider(1, pose(2, 0), Matrix6d::Identity(), pts));
  sel.reset();
  auto kf = sel.consider(2, pose(2.1, 0), Matrix6d::Identity(), pts);
  ASSERT_TRUE(kf);
  EXPECT_EQ(kf->id, 0);
}

TEST(KeyframeConfig, ValidateNamesTheParameter) {
  KeyframeConfig c;
  EXPECT_NO_THROW(c.validate());
  c.distance_m = 0.0;
  try {
    c.validate();
    FAIL() << "distance 0 accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("backend/keyframe/distance"), std::string::npos);
  }
  c = KeyframeConfig();
  c.rotation_deg = -1;
  EXPECT_THROW(c.validate(), core::ConfigError);
  c = KeyframeConfig();
  c.voxel_m = std::nan("");
  EXPECT_THROW(c.validate(), core::ConfigError);
  c = KeyframeConfig();
  c.max_points = 50;  // below min_points 100
  EXPECT_THROW(c.validate(), core::ConfigError);
  EXPECT_THROW(KeyframeSelector{c}, core::ConfigError);
}

}  // namespace
}  // namespace pointwise_lio::backend
