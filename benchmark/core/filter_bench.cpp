// Per-measurement cost of the point-wise EKF: covariance propagation, IMU update, the scalar
// point update alone, and a full point fusion (map knn + plane fit + update) on a map of
// planes. Prints ns per call; not a timed test.
#include <ctime>
#include <cstdio>
#include <random>
#include <vector>

#include "pointwise_lio/core/filter.hpp"
#include "pointwise_lio/core/ikd_tree.hpp"
#include "pointwise_lio/core/lidar_update.hpp"

namespace core = pointwise_lio::core;

namespace {

double threadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

// Thread CPU time per call (robust to other processes sharing the cores).
template <class F>
double nsPerCall(int calls, F&& f) {
  const double t0 = threadCpuNs();
  for (int i = 0; i < calls; ++i) f(i);
  return (threadCpuNs() - t0) / calls;
}

// Floor and four walls of a 40 m room, points every 0.25 m.
std::vector<Eigen::Vector3f> roomMap() {
  std::vector<Eigen::Vector3f> points;
  for (float a = -20; a <= 20; a += 0.25f) {
    for (float b = -20; b <= 20; b += 0.25f) points.emplace_back(a, b, -1.5f);
    for (float z = -1.5f; z <= 4; z += 0.25f) {
      points.emplace_back(a, -20, z);
      points.emplace_back(a, 20, z);
      points.emplace_back(-20, a, z);
      points.emplace_back(20, a, z);
    }
  }
  return points;
}

core::PointwiseEkf freshFilter() {
  core::PointwiseEkf ekf;
  core::State x;
  x.omega_imu = Eigen::Vector3d(0.1, -0.2, 0.3);
  x.acc_imu = Eigen::Vector3d(0.2, 0.1, 9.81);
  ekf.reset(x, core::StateCovariance::Identity() * 1e-2);
  return ekf;
}

}  // namespace

int main() {
  const int n = 200000;
  core::ProcessNoise noise;
  core::PointwiseEkf ekf = freshFilter();
  const double propagate = nsPerCall(n, [&](int) { ekf.propagate(1e-4, noise); });
  core::ImuMeasurementModel imu_model;
  const Eigen::Vector3d gyro(0.1, -0.2, 0.3), accel(0.2, 0.1, 9.81);
  const double imu = nsPerCall(n, [&](int) { ekf.updateImu(gyro, accel, imu_model); });
  ekf = freshFilter();
  Eigen::Matrix<double, 6, 1> h;
  h << 0.3, -1.2, 0.4, 0.0, 0.0, 1.0;
  const double point_update =
      nsPerCall(n, [&](int i) { ekf.updatePoseScalar(h, 1e-3 * (i % 7 - 3), 4e-4); });

  core::IkdTreeConfig tree_config;
  tree_config.voxel_size_m = 0.25;
  core::IkdTree map(tree_config);
  map.build(roomMap());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-19.0f, 19.0f);
  std::vector<Eigen::Vector3d> queries;
  for (int i = 0; i < 20000; ++i) {
    switch (i % 3) {
      case 0: queries.emplace_back(u(rng), u(rng), -1.51); break;
      case 1: queries.emplace_back(u(rng), 19.99, 0.5 * u(rng) / 19.0 + 1.0); break;
      default: queries.emplace_back(-20.01, u(rng), 2.0); break;
    }
  }
  core::Extrinsic extrinsic;
  core::PointUpdateConfig point_config;
  std::vector<core::Neighbor> scratch;
  Eigen::Vector3d p_world;
  ekf = freshFilter();
  int fused = 0;
  const double fuse = nsPerCall(static_cast<int>(queries.size()), [&](int i) {
    fused += core::fusePoint(ekf, map, extrinsic, point_config, queries[i], scratch, p_world) ==
             core::PointOutcome::kFused;
  });
  const double knn = nsPerCall(static_cast<int>(queries.size()), [&](int i) {
    map.knn(queries[i].cast<float>(), point_config.knn, 1.5f, scratch);
  });

  // The same with the extrinsic estimated (30-dim error state, 12-entry point rows).
  core::PointwiseEkf ekf_x = freshFilter();
  ekf_x.estimateExtrinsic(extrinsic, core::ExtrinsicModel{});
  const double propagate_x = nsPerCall(n, [&](int) { ekf_x.propagate(1e-4, noise); });
  const double imu_x = nsPerCall(n, [&](int) { ekf_x.updateImu(gyro, accel, imu_model); });
  core::PoseExtrinsicJacobian h12;
  h12 << h, 0.2, -0.5, 0.1, 0.0, 0.3, 0.9;
  ekf_x = freshFilter();
  ekf_x.estimateExtrinsic(extrinsic, core::ExtrinsicModel{});
  const double point_update_x = nsPerCall(
      n, [&](int i) { ekf_x.updatePoseExtrinsicScalar(h12, 1e-3 * (i % 7 - 3), 4e-4); });
  ekf_x = freshFilter();
  ekf_x.estimateExtrinsic(extrinsic, core::ExtrinsicModel{});
  int fused_x = 0;
  const double fuse_x = nsPerCall(static_cast<int>(queries.size()), [&](int i) {
    fused_x += core::fusePoint(ekf_x, map, extrinsic, point_config, queries[i], scratch,
                               p_world) == core::PointOutcome::kFused;
  });

  std::printf("filter_bench (thread CPU ns per call; map of %zu points)\n", map.size());
  std::printf("  propagate (state + sparse covariance) : %8.0f\n", propagate);
  std::printf("  IMU update (6 scalar channels)        : %8.0f\n", imu);
  std::printf("  point update (scalar, 24x6 + rank-1)  : %8.0f\n", point_update);
  std::printf("  map knn (k=%d, 1.5 m bound)            : %8.0f\n", point_config.knn, knn);
  std::printf("  full point fusion (knn+plane+update)  : %8.0f  (%d of %zu fused)\n", fuse, fused,
              queries.size());
  std::printf("with filter/estimate_extrinsic (30-dim error state):\n");
  std::printf("  propagate                             : %8.0f\n", propagate_x);
  std::printf("  IMU update (6 scalar channels)        : %8.0f\n", imu_x);
  std::printf("  point update (scalar, 30x12 + rank-1) : %8.0f\n", point_update_x);
  std::printf("  full point fusion (knn+plane+update)  : %8.0f  (%d of %zu fused)\n", fuse_x,
              fused_x, queries.size());
  return 0;
}
