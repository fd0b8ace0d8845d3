// Throughput of the incremental k-d tree (IkdTree) for the LIO map workload, against brute force
// and against rebuilding a static nanoflann tree every scan. Prints figures; no thresholds.
//
//   bench_ikd_tree_bench [scans=300] [points_per_scan=4000] [voxel_m=0.5] [balance_alpha=0.7]
//                        [delete_alpha=0.5] [min_rebuild_size=32]
//
// Scene: ground plane, two walls and a ceiling-free street, scanned by a sensor that moves 1 m per
// scan along x (a 10 Hz, 10 m/s drive); the map is voxel-thinned (0.5 m by default) and windowed
// to a 200 m cube around the sensor, as the pipeline does.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <nanoflann.hpp>
#include <random>
#include <vector>

#include "pointwise_lio/core/ikd_tree.hpp"

namespace {

using pointwise_lio::core::Box3;
using pointwise_lio::core::IkdTree;
using pointwise_lio::core::IkdTreeConfig;
using pointwise_lio::core::Neighbor;
using Cloud = std::vector<Eigen::Vector3f>;

// Thread CPU time: the machine is shared, wall time would measure the neighbours too.
double nowS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One scan: rays from the sensor at height 1.5 m hit the ground z=0 or walls at y=+-12 m.
Cloud scanAt(float x, std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<float> azimuth(-M_PI, M_PI), elev(-0.4f, 0.3f);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  const Eigen::Vector3f origin(x, 0.0f, 1.5f);
  Cloud c;
  while (c.size() < n) {
    const float a = azimuth(rng), e = elev(rng);
    const Eigen::Vector3f d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    float t = 1e9f;
    if (d.z() < -1e-3f) t = std::min(t, -origin.z() / d.z());
    if (std::abs(d.y()) > 1e-3f) t = std::min(t, (d.y() > 0 ? 12.0f : -12.0f) / d.y());
    if (t > 60.0f) continue;
    c.push_back(origin + (t + noise(rng)) * d);
  }
  return c;
}

struct CloudAdaptor {
  const Cloud* pts;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*pts)[i][dim]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using StaticTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>,
                                        CloudAdaptor, 3, std::uint32_t>;

void bruteKnn(const Cloud& map, const Eigen::Vector3f& q, int k, std::vector<float>& d2) {
  d2.clear();
  for (const auto& p : map) d2.push_back((p - q).squaredNorm());
  std::partial_sort(d2.begin(), d2.begin() + std::min<std::size_t>(k, d2.size()), d2.end());
}

struct Timer {
  double total = 0.0, start = 0.0;
  void begin() { start = nowS(); }
  void end() { total += nowS() - start; }
};

}  // namespace

int main(int argc, char** argv) {
  const int scans = argc > 1 ? std::atoi(argv[1]) : 300;
  const std::size_t per_scan = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 4000;
  const int k = 5;
  const float max_d = 1.5f;  // FilterConfig::max_neighbor_distance_m
  std::mt19937 rng(7);
  IkdTreeConfig config;
  config.voxel_size_m = argc > 3 ? std::atof(argv[3]) : 0.5;
  if (argc > 4) config.balance_alpha = std::atof(argv[4]);
  if (argc > 5) config.delete_alpha = std::atof(argv[5]);
  if (argc > 6) config.min_rebuild_size = std::strtoul(argv[6], nullptr, 10);
  config.validate();
  IkdTree tree(config);
  Timer insert_t, window_t, search_t, ordered_t, nano_build_t, nano_search_t;
  std::size_t inserted = 0, offered = 0, removed = 0, queries = 0, nano_queries = 0;
  std::size_t max_nodes = 0, window_moves = 0;
  Box3 window;
  std::vector<Neighbor> out;
  std::vector<std::uint32_t> idx(k);
  std::vector<float> dist(k);
  for (int s = 0; s < scans; ++s) {
    const float x = static_cast<float>(s);
    const Cloud scan = scanAt(x, per_scan, rng);
    // The LIO step: search every point of the new scan, then insert it, then move the window.
    if (s > 0) {
      search_t.begin();
      for (const auto& q : scan) tree.knn(q, k, max_d, out);
      search_t.end();
      queries += scan.size();
      // The same queries in a spinning LiDAR's order (by azimuth), as the pipeline issues them:
      // consecutive queries are close and find the tree's upper levels in the cache.
      Cloud ordered = scan;
      std::sort(ordered.begin(), ordered.end(),
                [x](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
                  return std::atan2(a.y(), a.x() - x) < std::atan2(b.y(), b.x() - x);
                });
      ordered_t.begin();
      for (const auto& q : ordered) tree.knn(q, k, max_d, out);
      ordered_t.end();
    }
    insert_t.begin();
    inserted += tree.insert(scan);
    insert_t.end();
    offered += scan.size();
    // Local-map window as the pipeline moves it (MapConfig defaults): a 200 m cube re-centred on
    // the sensor when the sensor comes within 20 m of a face.
    if (s == 0 || x + 20.0f > window.max.x()) {
      window.min = Eigen::Vector3f(x - 100.0f, -100.0f, -100.0f);
      window.max = Eigen::Vector3f(x + 100.0f, 100.0f, 100.0f);
      window_t.begin();
      removed += tree.deleteOutside(window);
      window_t.end();
      ++window_moves;
    }
    max_nodes = std::max(max_nodes, tree.nodeCount());
    // Baseline: a static nanoflann tree rebuilt over the same live map every 10th scan (the map
    // copy is not timed, which favours nanoflann), searched with the same queries.
    if (s % 10 == 9) {
      const Cloud map = tree.points();
      CloudAdaptor adaptor{&map};
      nano_build_t.begin();
      StaticTree nano(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
      nano_build_t.end();
      nano_search_t.begin();
      for (const auto& q : scan) nano.knnSearch(q.data(), k, idx.data(), dist.data());
      nano_search_t.end();
      nano_queries += scan.size();
    }
  }
  const double nano_builds = scans / 10;
  std::printf("workload: %d scans x %zu points, voxel %.2f m, window 200 m, k=%d, bound %.1f m\n",
              scans, per_scan, config.voxel_size_m, k, max_d);
  std::printf("tree: balance_alpha %.2f, delete_alpha %.2f, min_rebuild_size %zu\n",
              config.balance_alpha, config.delete_alpha, config.min_rebuild_size);
  const double bytes = static_cast<double>(tree.memoryBytes());
  std::printf(
      "map: %zu live points, %zu stored (max %zu), %zu partial rebuilds, "
      "%.1f MB (%.0f B/pt)\n",
      tree.size(), tree.nodeCount(), max_nodes, tree.rebuildCount(), 1e-6 * bytes,
      bytes / static_cast<double>(std::max<std::size_t>(tree.size(), 1)));
  std::printf("ikd insert (thinned):  %8.3f ms/scan  %6.2f Mpts/s offered, %zu kept\n",
              1e3 * insert_t.total / scans, 1e-6 * offered / insert_t.total, inserted);
  std::printf("ikd window delete:     %8.3f ms/move  %zu moves, %zu points removed\n",
              1e3 * window_t.total / window_moves, window_moves, removed);
  std::printf("ikd knn:               %8.3f us/query %6.2f Mq/s (random order)\n",
              1e6 * search_t.total / queries, 1e-6 * queries / search_t.total);
  std::printf("ikd knn, scan order:   %8.3f us/query %6.2f Mq/s (sorted by azimuth)\n",
              1e6 * ordered_t.total / queries, 1e-6 * queries / ordered_t.total);
  std::printf("ikd incremental total: %8.3f ms/scan (insert + window moves)\n",
              1e3 * (insert_t.total + window_t.total) / scans);
  std::printf("nanoflann rebuild:     %8.3f ms/scan (static tree over the live map)\n",
              1e3 * nano_build_t.total / nano_builds);
  std::printf("nanoflann knn:         %8.3f us/query (exact k, no distance bound)\n",
              1e6 * nano_search_t.total / nano_queries);

  // Static comparison on the final map, same probes for every method.
  const Cloud map = tree.points();
  const Cloud probe = scanAt(static_cast<float>(scans - 1), 20000, rng);
  IkdTree fresh(config);
  Timer fresh_build_t, fresh_t, incr_t, nano_t, nano_one_t, brute_t;
  fresh_build_t.begin();
  fresh.build(map);
  fresh_build_t.end();
  CloudAdaptor adaptor{&map};
  nano_one_t.begin();
  StaticTree nano(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  nano_one_t.end();
  incr_t.begin();
  for (const auto& q : probe) tree.knn(q, k, max_d, out);
  incr_t.end();
  fresh_t.begin();
  for (const auto& q : probe) fresh.knn(q, k, max_d, out);
  fresh_t.end();
  nano_t.begin();
  for (const auto& q : probe) nano.knnSearch(q.data(), k, idx.data(), dist.data());
  nano_t.end();
  std::vector<float> d2;
  const std::size_t brute_queries = 200;
  brute_t.begin();
  for (std::size_t j = 0; j < brute_queries; ++j) bruteKnn(map, probe[j], k, d2);
  brute_t.end();
  const double n_probe = static_cast<double>(probe.size());
  std::printf("final map (%zu points), %zu probes:\n", map.size(), probe.size());
  std::printf("  build: ikd %.3f ms, nanoflann %.3f ms\n", 1e3 * fresh_build_t.total,
              1e3 * nano_one_t.total);
  std::printf(
      "  knn us/query: ikd incremental %.3f, ikd freshly built %.3f, nanoflann %.3f, "
      "brute force %.1f\n",
      1e6 * incr_t.total / n_probe, 1e6 * fresh_t.total / n_probe, 1e6 * nano_t.total / n_probe,
      1e6 * brute_t.total / brute_queries);

  // Box delete throughput on a fresh copy of the map: 1000 random 4 m boxes.
  IkdTree boxes(config);
  boxes.build(map);
  std::uniform_real_distribution<float> ux(scans - 100.0f, scans + 20.0f), uy(-14.0f, 14.0f);
  std::size_t box_deleted = 0;
  Timer box_t;
  box_t.begin();
  for (int j = 0; j < 1000; ++j) {
    Box3 b;
    b.min = Eigen::Vector3f(ux(rng), uy(rng), -1.0f);
    b.max = b.min + Eigen::Vector3f(4.0f, 4.0f, 4.0f);
    box_deleted += boxes.deleteBox(b);
  }
  box_t.end();
  std::printf("ikd deleteBox (4 m):   %8.3f us/box   %zu points deleted, %zu rebuilds\n",
              1e6 * box_t.total / 1000, box_deleted, boxes.rebuildCount());
  return 0;
}
