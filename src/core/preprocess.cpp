#include "pointwise_lio/core/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace pointwise_lio::core {
namespace {

// floor(x) as an integer for |x| < 2^63, without the libm call's large-value handling.
std::int64_t floorToInt(float x) {
  const auto i = static_cast<std::int64_t>(x);  // truncates toward zero
  return i - static_cast<std::int64_t>(x < static_cast<float>(i));
}

// 21 bits per axis (+-1e6 voxels) packed into one key; centre_out is the voxel's centre.
std::uint64_t voxelKey(const Eigen::Vector3f& p, float inv_voxel, Eigen::Vector3f& centre_out,
                       float voxel) {
  const Eigen::Vector3f scaled = p * inv_voxel;
  std::uint64_t key = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const std::int64_t cell = floorToInt(scaled[axis]);
    centre_out[axis] = (static_cast<float>(cell) + 0.5f) * voxel;
    key |= (static_cast<std::uint64_t>(cell + (1 << 20)) & 0x1FFFFF) << (21 * axis);
  }
  return key;
}

// Open-addressing hash table (linear probing, load <= 0.7, Fibonacci hashing): voxel key ->
// the index and squared centre distance of the best point so far. Sized for an expected number
// of voxels and doubled when it fills, so a scan's table stays small enough for the cache.
class VoxelTable {
 public:
  struct Entry {
    std::uint64_t key;
    std::uint32_t index;
    float squared_distance;
  };
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

  explicit VoxelTable(std::size_t expected_voxels) {
    std::size_t capacity = 64;
    while (7 * capacity < 10 * expected_voxels) capacity *= 2;
    resize(capacity);
  }
  VoxelTable(const VoxelTable&) = delete;  // last_ points into the table or at none_
  VoxelTable& operator=(const VoxelTable&) = delete;

  /// Keeps point `index` for voxel `key` if the voxel is new or `d2` beats its best so far
  /// (the earlier point wins a tie). Branch-free apart from the probe: which point is nearer
  /// the centre is a coin toss the branch predictor cannot learn.
  void offer(std::uint64_t key, std::uint32_t index, float d2) {
    if (10 * used_ >= 7 * entries_.size()) grow();
    // Consecutive points of a scan often share a voxel: skip the probe then.
    Entry* e = last_->key == key ? last_ : find(key);
    used_ += e->key == kEmpty;
    e->key = key;
    const bool better = d2 < e->squared_distance;  // an empty entry holds +inf
    e->index = better ? index : e->index;
    e->squared_distance = better ? d2 : e->squared_distance;
    last_ = e;
  }

  const std::vector<Entry>& entries() const { return entries_; }
  std::size_t size() const { return used_; }  ///< occupied voxels

 private:
  Entry* find(std::uint64_t key) {
    std::size_t slot = (key * 0x9E3779B97F4A7C15ull) >> shift_;
    while (entries_[slot].key != kEmpty && entries_[slot].key != key) slot = (slot + 1) & mask_;
    return &entries_[slot];
  }
  void resize(std::size_t capacity) {
    entries_.assign(capacity, Entry{kEmpty, 0, std::numeric_limits<float>::infinity()});
    last_ = &none_;
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c /= 2) --shift_;
  }
  void grow() {
    std::vector<Entry> old;
    old.swap(entries_);
    resize(2 * old.size());
    for (const Entry& e : old)
      if (e.key != kEmpty) *find(e.key) = e;
  }

  std::vector<Entry> entries_;
  Entry none_{kEmpty, 0, 0.0f};  ///< matches no key
  Entry* last_ = &none_;         ///< entry of the previous offer
  std::size_t mask_ = 0, used_ = 0;
  int shift_ = 64;
};

}  // namespace

std::vector<TimedPoint> voxelDownsample(const std::vector<TimedPoint>& points, double voxel_m) {
  if (voxel_m <= 0.0 || points.empty()) return points;
  const float voxel = static_cast<float>(voxel_m);
  const float inv_voxel = 1.0f / voxel;
  // A LiDAR scan has a few points per voxel at typical sizes; the table doubles if not.
  VoxelTable table(points.size() / 4);
  Eigen::Vector3f centre;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].p_lidar.allFinite()) continue;
    const std::uint64_t key = voxelKey(points[i].p_lidar, inv_voxel, centre, voxel);
    table.offer(key, static_cast<std::uint32_t>(i), (points[i].p_lidar - centre).squaredNorm());
  }
  std::vector<char> keep(points.size(), 0);
  for (const VoxelTable::Entry& e : table.entries())
    if (e.key != VoxelTable::kEmpty) keep[e.index] = 1;
  std::vector<TimedPoint> out;
  out.reserve(table.size());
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
  // Scans usually arrive in time order already: check in O(n) before sorting.
  const auto by_time = [](const TimedPoint& a, const TimedPoint& b) { return a.t < b.t; };
  if (!std::is_sorted(result.points.begin(), result.points.end(), by_time))
    std::stable_sort(result.points.begin(), result.points.end(), by_time);
  return result;
}

}  // namespace pointwise_lio::core
