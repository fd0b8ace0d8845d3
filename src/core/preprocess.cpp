#include "pointwise_lio/core/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace pointwise_lio::core {
namespace {

std::uint64_t voxelKey(const Eigen::Vector3f& p, float inv_voxel, Eigen::Vector3f& centre_out,
                       float voxel) {
  const Eigen::Vector3f cell = (p * inv_voxel).array().floor();
  centre_out = (cell.array() + 0.5f) * voxel;
  // 21 bits per axis (+-1e6 voxels) packed into one key.
  const auto pack = [](float c) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(c) + (1 << 20)) & 0x1FFFFF;
  };
  return pack(cell.x()) | (pack(cell.y()) << 21) | (pack(cell.z()) << 42);
}

}  // namespace

std::vector<TimedPoint> voxelDownsample(const std::vector<TimedPoint>& points, double voxel_m) {
  if (voxel_m <= 0.0) return points;
  const float voxel = static_cast<float>(voxel_m);
  const float inv_voxel = 1.0f / voxel;
  struct Best {
    std::size_t index;
    float squared_distance;
  };
  std::unordered_map<std::uint64_t, Best> best;
  best.reserve(points.size() / 4 + 16);
  Eigen::Vector3f centre;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint64_t key = voxelKey(points[i].p_lidar, inv_voxel, centre, voxel);
    const float d2 = (points[i].p_lidar - centre).squaredNorm();
    auto [it, inserted] = best.try_emplace(key, Best{i, d2});
    if (!inserted && d2 < it->second.squared_distance) it->second = Best{i, d2};
  }
  std::vector<std::size_t> kept;
  kept.reserve(best.size());
  for (const auto& entry : best) kept.push_back(entry.second.index);
  std::sort(kept.begin(), kept.end());
  std::vector<TimedPoint> out;
  out.reserve(kept.size());
  for (std::size_t i : kept) out.push_back(points[i]);
  return out;
}

PreprocessResult preprocessScan(const Scan& scan, const LidarConfig& config) {
  PreprocessResult result;
  result.points_in = scan.points.size();
  const float min2 = static_cast<float>(config.min_range_m * config.min_range_m);
  const float max2 = static_cast<float>(config.max_range_m * config.max_range_m);
  double t_first = std::numeric_limits<double>::infinity();
  double t_last = -std::numeric_limits<double>::infinity();
  std::vector<TimedPoint> valid;
  valid.reserve(scan.points.size() / static_cast<std::size_t>(config.point_stride) + 1);
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    TimedPoint p = scan.points[i];
    if (!p.p_lidar.allFinite() || !std::isfinite(p.t)) {
      ++result.points_invalid;
      continue;
    }
    p.t += config.time_offset_s;
    t_first = std::min(t_first, p.t);
    t_last = std::max(t_last, p.t);
    const float r2 = p.p_lidar.squaredNorm();
    if (r2 < min2 || r2 > max2) {
      ++result.points_filtered;
      continue;
    }
    if (i % static_cast<std::size_t>(config.point_stride) != 0) continue;
    valid.push_back(p);
  }
  result.points_filtered += result.points_invalid;
  result.t_first = std::isfinite(t_first) ? t_first : scan.stamp + config.time_offset_s;
  result.t_last = std::isfinite(t_last) ? t_last : result.t_first;
  result.points = voxelDownsample(valid, config.downsample_voxel_m);
  std::stable_sort(result.points.begin(), result.points.end(),
                   [](const TimedPoint& a, const TimedPoint& b) { return a.t < b.t; });
  return result;
}

}  // namespace pointwise_lio::core
