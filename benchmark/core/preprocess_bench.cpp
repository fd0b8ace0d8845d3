// Per-scan preprocessing cost (voxelDownsample and the whole preprocessScan) on a synthetic
// spinning-LiDAR scan in the sensor's own point order. Prints figures; no thresholds.
//
//   bench_preprocess_bench [scans=200] [rings=64] [columns=512] [voxel_m=0.5]
//
// Scene: the sensor 1.5 m above a ground plane in a 20 m x 30 m courtyard of walls; points
// column by column (the order of an Ouster / Velodyne packet stream), times increasing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>

#include "pointwise_lio/core/preprocess.hpp"

namespace {

namespace core = pointwise_lio::core;

double cpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

core::Scan makeScan(int rings, int columns, double t0, std::mt19937& rng) {
  std::normal_distribution<float> noise(0.0f, 0.01f);
  core::Scan scan;
  scan.stamp = t0;
  scan.points.reserve(static_cast<std::size_t>(rings) * columns);
  const float z0 = 1.5f, half_x = 10.0f, half_y = 15.0f;
  for (int c = 0; c < columns; ++c) {
    const float a = 2.0f * static_cast<float>(M_PI) * c / columns;
    for (int r = 0; r < rings; ++r) {
      const float e = -0.39f + 0.78f * r / std::max(1, rings - 1);  // +-22.5 deg
      const Eigen::Vector3f d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
      float t = 1e9f;
      if (d.z() < -1e-3f) t = std::min(t, -z0 / d.z());
      if (std::abs(d.x()) > 1e-3f) t = std::min(t, half_x / std::abs(d.x()));
      if (std::abs(d.y()) > 1e-3f) t = std::min(t, half_y / std::abs(d.y()));
      core::TimedPoint p;
      p.t = t0 + 0.1 * c / columns;
      p.p_lidar = (t + noise(rng)) * d;
      scan.points.push_back(p);
    }
  }
  return scan;
}

}  // namespace

int main(int argc, char** argv) {
  const int scans = argc > 1 ? std::atoi(argv[1]) : 200;
  const int rings = argc > 2 ? std::atoi(argv[2]) : 64;
  const int columns = argc > 3 ? std::atoi(argv[3]) : 512;
  core::LidarConfig config;
  config.downsample_voxel_m = argc > 4 ? std::atof(argv[4]) : 0.5;
  std::mt19937 rng(3);
  double voxel_s = 0.0, pre_s = 0.0;
  std::size_t in = 0, kept = 0;
  for (int s = 0; s < scans; ++s) {
    const core::Scan scan = makeScan(rings, columns, 0.1 * s, rng);
    double t = cpuS();
    const std::vector<core::TimedPoint> down =
        core::voxelDownsample(scan.points, config.downsample_voxel_m);
    voxel_s += cpuS() - t;
    t = cpuS();
    const core::PreprocessResult r = core::preprocessScan(scan, config);
    pre_s += cpuS() - t;
    in += scan.points.size();
    kept += down.size();
    if (r.points.empty()) return 1;
  }
  std::printf("preprocess bench: %d scans x %d x %d points, voxel %.2f m, %.0f kept/scan\n", scans,
              rings, columns, config.downsample_voxel_m, static_cast<double>(kept) / scans);
  std::printf("voxelDownsample: %7.3f ms/scan  %6.1f ns/point\n", 1e3 * voxel_s / scans,
              1e9 * voxel_s / static_cast<double>(in));
  std::printf("preprocessScan:  %7.3f ms/scan  %6.1f ns/point (filters, voxel, budget, sort)\n",
              1e3 * pre_s / scans, 1e9 * pre_s / static_cast<double>(in));
  return 0;
}
