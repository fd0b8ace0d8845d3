// voxelDownsample against a plain reference (std::map per voxel): the representative of each
// voxel is its point nearest the voxel centre, the earliest such point on a tie, each with its
// own time, output in input order; also many voxels (hash table growth) and negative cells.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "pointwise_lio/core/preprocess.hpp"

namespace pointwise_lio::core {
namespace {

// Indices of the expected representatives, in input order.
std::vector<std::size_t> reference(const std::vector<TimedPoint>& points, float voxel) {
  std::map<std::tuple<long, long, long>, std::pair<float, std::size_t>> best;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f cell = (points[i].p_lidar / voxel).array().floor();
    const Eigen::Vector3f centre = (cell.array() + 0.5f) * voxel;
    const float d2 = (points[i].p_lidar - centre).squaredNorm();
    const auto key = std::make_tuple(long(cell.x()), long(cell.y()), long(cell.z()));
    auto it = best.find(key);
    if (it == best.end()) {
      best.emplace(key, std::make_pair(d2, i));
    } else if (d2 < it->second.first) {
      it->second = {d2, i};
    }
  }
  std::vector<std::size_t> kept;
  for (const auto& entry : best) kept.push_back(entry.second.second);
  std::sort(kept.begin(), kept.end());
  return kept;
}

void expectMatchesReference(const std::vector<TimedPoint>& in, float voxel) {
  const std::vector<TimedPoint> out = voxelDownsample(in, voxel);
  const std::vector<std::size_t> ref = reference(in, voxel);
  ASSERT_EQ(out.size(), ref.size());
  for (std::size_t j = 0; j < ref.size(); ++j) {
    EXPECT_EQ(out[j].t, in[ref[j]].t) << "representative " << j;
    EXPECT_EQ(out[j].p_lidar, in[ref[j]].p_lidar);
    EXPECT_EQ(out[j].intensity, in[ref[j]].intensity);
  }
}

std::vector<TimedPoint> randomPoints(std::size_t n, float extent, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<TimedPoint> pts(n);
  for (std::size_t i = 0; i < n; ++i) {
    pts[i].t = 100.0 + 1e-5 * double(i);
    pts[i].p_lidar = {u(rng), u(rng), u(rng)};
    pts[i].intensity = float(i % 255);
  }
  return pts;
}

TEST(PreprocessVoxel, DenseCloudMatchesTheReference) {
  std::mt19937 rng(1);
  expectMatchesReference(randomPoints(30000, 3.0f, rng), 0.5f);  // ~7 points per voxel
}

TEST(PreprocessVoxel, SparseCloudGrowsTheTableAndMatches) {
  std::mt19937 rng(2);
  // Nearly one point per voxel: 4x more voxels than the table is first sized for.
  expectMatchesReference(randomPoints(20000, 200.0f, rng), 0.5f);
}

TEST(PreprocessVoxel, TiesGoToTheEarliestPointAndRunsOfOneVoxelAreHandled) {
  std::vector<TimedPoint> in;
  // The same position three times with different times, in a run of points of one voxel, then
  // an exact tie at mirrored positions around the centre (0.25, 0.25, 0.25) of a 0.5 m voxel.
  for (int j = 0; j < 3; ++j) {
    TimedPoint p;
    p.t = 1.0 + j;
    p.p_lidar = {-0.3f, -0.3f, -0.3f};
    in.push_back(p);
  }
  TimedPoint a, b;
  a.t = 5.0;
  a.p_lidar = {0.2f, 0.25f, 0.25f};
  b.t = 6.0;
  b.p_lidar = {0.3f, 0.25f, 0.25f};
  in.push_back(a);
  in.push_back(b);
  const std::vector<TimedPoint> out = voxelDownsample(in, 0.5);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].t, 1.0);
  expectMatchesReference(in, 0.5f);
}

TEST(PreprocessVoxel, ScanOrderedRunsAndNonFinitePoints) {
  // A spinning-LiDAR-like order (many consecutive points in one voxel, then revisits).
  std::vector<TimedPoint> in;
  for (int c = 0; c < 200; ++c)
    for (int r = 0; r < 16; ++r) {
      TimedPoint p;
      p.t = c * 1e-3 + r * 1e-5;
      const float a = 0.03f * c;
      p.p_lidar = {(4.0f + 0.05f * r) * std::cos(a), (4.0f + 0.05f * r) * std::sin(a), -1.0f};
      in.push_back(p);
    }
  expectMatchesReference(in, 0.5f);
  TimedPoint bad;
  bad.p_lidar = {NAN, 0.0f, 0.0f};
  in.push_back(bad);
  const std::size_t finite = voxelDownsample(in, 0.5).size();
  in.pop_back();
  EXPECT_EQ(finite, voxelDownsample(in, 0.5).size()) << "a non-finite point is dropped";
}

TEST(PreprocessVoxel, UnsortedScanComesOutSortedByTime) {
  Scan scan;
  std::mt19937 rng(3);
  std::vector<TimedPoint> pts = randomPoints(2000, 20.0f, rng);
  std::shuffle(pts.begin(), pts.end(), rng);
  scan.points = pts;
  LidarConfig c;
  c.min_range_m = 0.0;
  const PreprocessResult r = preprocessScan(scan, c);
  ASSERT_GT(r.points.size(), 1000u);
  for (std::size_t i = 1; i < r.points.size(); ++i) EXPECT_LE(r.points[i - 1].t, r.points[i].t);
}

}  // namespace
}  // namespace pointwise_lio::core
