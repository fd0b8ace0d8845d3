#include "pointwise_lio/core/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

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
  if (voxel_m <= 0.0 || points.empty()) return points;
  const float voxel = static_cast<float>(voxel_m);
  const float inv_voxel = 1.0f / voxel;
  // Open-addressing hash table (linear probing, load <= 0.5): voxel key -> best point so far.
  std::size_t capacity = 64;
  while (capacity < 2 * points.size()) capacity *= 2;
  const std::size_t mask = capacity - 1;
  constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  struct Slot {
    std::uint64_t key;
    std::uint32_t index;
    float squared_distance;
  };
  std::vector<Slot> table(capacity, Slot{kEmpty, 0, 0.0f});
  Eigen::Vector3f centre;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint64_t key = voxelKey(points[i].p_lidar, inv_voxel, centre, voxel);
    const float d2 = (points[i].p_lidar - centre).squaredNorm();
    std::size_t slot = (key * 0x9E3779B97F4A7C15ull) >> 20 & mask;
    while (table[slot].key != kEmpty && table[slot].key != key) slot = (slot + 1) & mask;
    Slot& entry = table[slot];
    if (entry.key == kEmpty) {
      entry = Slot{key, static_cast<std::uint32_t>(i), d2};
    } else if (d2 < entry.squared_distance) {
      entry.index = static_cast<std::uint32_t>(i);
      entry.squared_distance = d2;
    }
  }
  std::vector<char> keep(points.size(), 0);
  for (const Slot& entry : table) {
    if (entry.key != kEmpty) keep[entry.index] = 1;
  }
  std::vector<TimedPoint> out;
  out.reserve(points.size() / 2);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (keep[i]) out.push_back(points[i]);
  }
  return out;
}

std::vector<TimedPoint> evenSubset(std::vector<TimedPoint> points, std::size_t max_points) {
  if (max_points == 0 || points.size() <= max_points) return points;
  // Keep index i when floor(i * max / n) steps: max points spread evenly over the input order.
  const std::size_t n = points.size();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if ((i * max_points) / n != ((i + 1) * max_points) / n) points[kept++] = points[i];
  }
  points.resize(kept);
  return points;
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
  result.points = evenSubset(voxelDownsample(valid, config.downsample_voxel_m),
                             static_cast<std::size_t>(config.max_points_per_scan));
  std::stable_sort(result.points.begin(), result.points.end(),
                   [](const TimedPoint& a, const TimedPoint& b) { return a.t < b.t; });
  return result;
}

}  // namespace pointwise_lio::core
