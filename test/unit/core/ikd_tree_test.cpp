// The incremental k-d tree against brute force on several point distributions, after inserts,
// box deletes and partial rebuilds; voxel thinning, window deletes and memory bookkeeping.
#include "pointwise_lio/core/ikd_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "knn_reference.hpp"

namespace pointwise_lio::core {
namespace {

using Cloud = std::vector<Eigen::Vector3f>;

Cloud randomCloud(std::size_t n, float extent, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-extent, extent);
  Cloud c(n);
  for (auto& p : c) p = {u(rng), u(rng), u(rng)};
  return c;
}

Cloud clusteredCloud(std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<float> centre(-30.0f, 30.0f);
  std::normal_distribution<float> spread(0.0f, 0.4f);
  Cloud c;
  const std::size_t clusters = 12;
  for (std::size_t k = 0; k < clusters; ++k) {
    const Eigen::Vector3f m(centre(rng), centre(rng), centre(rng));
    for (std::size_t j = 0; j < n / clusters; ++j)
      c.push_back(m + Eigen::Vector3f(spread(rng), spread(rng), spread(rng)));
  }
  return c;
}

// Ground plane plus two walls: many equal coordinates, the hard case for median splits.
Cloud planarCloud(std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-20.0f, 20.0f);
  Cloud c;
  for (std::size_t j = 0; j < n; ++j) {
    const float a = u(rng), b = u(rng);
    switch (j % 3) {
      case 0: c.push_back({a, b, 0.0f}); break;
      case 1: c.push_back({a, 5.0f, std::abs(b) * 0.2f}); break;
      default: c.push_back({-8.0f, a, std::abs(b) * 0.2f}); break;
    }
  }
  return c;
}

using test::bruteKnn;

// Compares the tree's knn with brute force over the tree's own live points and `expected`.
void expectKnnMatches(const IkdTree& tree, const Cloud& expected, std::mt19937& rng, float extent,
                      int queries = 300) {
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<Neighbor> out;
  for (int j = 0; j < queries; ++j) {
    const Eigen::Vector3f q(u(rng), u(rng), u(rng));
    const int k = 1 + j % 8;
    const float max_d = (j % 2) ? 1e9f : 3.0f;
    tree.knn(q, k, max_d, out);
    const auto ref = bruteKnn(expected, q, k, max_d);
    ASSERT_EQ(out.size(), ref.size()) << "query " << j;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      EXPECT_FLOAT_EQ(out[i].squared_distance, ref[i]) << "query " << j << " rank " << i;
      EXPECT_FLOAT_EQ((out[i].point - q).squaredNorm(), out[i].squared_distance);
    }
  }
}

Cloud filterOutside(const Cloud& c, const Box3& box) {
  Cloud r;
  for (const auto& p : c)
    if (!box.contains(p)) r.push_back(p);
  return r;
}

IkdTreeConfig noThinning() {
  IkdTreeConfig c;
  c.voxel_size_m = 0.0;
  return c;
}

class DistributionTest : public ::testing::TestWithParam<int> {
 protected:
  Cloud make(std::size_t n, std::mt19937& rng) const {
    if (GetParam() == 0) return randomCloud(n, 25.0f, rng);
    if (GetParam() == 1) return clusteredCloud(n, rng);
    return planarCloud(n, rng);
  }
};

TEST_P(DistributionTest, KnnMatchesBruteForceAfterBuild) {
  std::mt19937 rng(1 + GetParam());
  const Cloud cloud = make(6000, rng);
  IkdTree tree(noThinning());
  tree.build(cloud);
  EXPECT_EQ(tree.size(), cloud.size());
  EXPECT_EQ(tree.nodeCount(), cloud.size());
  expectKnnMatches(tree, cloud, rng, 30.0f);
}

TEST_P(DistributionTest, KnnMatchesBruteForceAfterInsertsDeletesAndRebuilds) {
  std::mt19937 rng(11 + GetParam());
  Cloud all = make(3000, rng);
  IkdTree tree(noThinning());
  tree.build(all);
  // Incremental inserts in a sorted order: degenerates a naive tree, forces rebuilds.
  Cloud more = make(4000, rng);
  std::sort(more.begin(), more.end(),
            [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.x() < b.x(); });
  for (std::size_t j = 0; j < more.size(); j += 100) {
    const Cloud batch(more.begin() + j, more.begin() + std::min(more.size(), j + 100));
    EXPECT_EQ(tree.insert(batch), batch.size());
  }
  all.insert(all.end(), more.begin(), more.end());
  EXPECT_GT(tree.rebuildCount(), 0u);
  EXPECT_EQ(tree.size(), all.size());
  expectKnnMatches(tree, all, rng, 30.0f);

  const std::size_t rebuilds_before = tree.rebuildCount();
  std::uniform_real_distribution<float> u(-25.0f, 20.0f);
  for (int j = 0; j < 20; ++j) {
    Box3 box;
    box.min = {u(rng), u(rng), u(rng)};
    box.max = box.min + Eigen::Vector3f::Constant(12.0f);
    const Cloud kept = filterOutside(all, box);
    EXPECT_EQ(tree.deleteBox(box), all.size() - kept.size());
    all = kept;
    ASSERT_EQ(tree.size(), all.size());
  }
  EXPECT_GT(tree.rebuildCount(), rebuilds_before) << "deletes should trigger rebuilds";
  EXPECT_TRUE(tree.checkInvariants());
  expectKnnMatches(tree, all, rng, 30.0f);
  auto live = tree.points();
  EXPECT_EQ(live.size(), all.size());
}

std::string cloudName(const ::testing::TestParamInfo<int>& info) {
  static const char* const kNames[] = {"Random", "Clustered", "Planar"};
  return kNames[info.param];
}

INSTANTIATE_TEST_SUITE_P(Clouds, DistributionTest, ::testing::Values(0, 1, 2), cloudName);

// Reference model of the map: a plain vector with the same voxel rule as IkdTree::insert.
struct ReferenceMap {
  float voxel = 0.0f;
  Cloud pts;

  Eigen::Vector3f key(const Eigen::Vector3f& p) const { return (p / voxel).array().floor(); }
  bool insert(const Eigen::Vector3f& p) {  // true if p was stored
    if (voxel <= 0.0f) {
      pts.push_back(p);
      return true;
    }
    const Eigen::Vector3f k = key(p), centre = (k.array() + 0.5f) * voxel;
    const float d2 = (p - centre).squaredNorm();
    for (const auto& q : pts)
      if (key(q) == k && (q - centre).squaredNorm() <= d2) return false;
    pts.erase(std::remove_if(pts.begin(), pts.end(), [&](const auto& q) { return key(q) == k; }),
              pts.end());
    pts.push_back(p);
    return true;
  }
};

// Random interleaving of every mutation against the reference model, with tiny rebuild
// thresholds so that partial rebuilds, lazy tags and arena compaction all happen often.
TEST(IkdTree, RandomOperationsMatchAReferenceModel) {
  for (const float voxel : {0.0f, 0.7f}) {
    std::mt19937 rng(voxel > 0 ? 77 : 78);
    IkdTreeConfig config;
    config.voxel_size_m = voxel;
    config.min_rebuild_size = 4;
    IkdTree tree(config);
    ReferenceMap model{voxel, {}};
    std::uniform_real_distribution<float> u(-12.0f, 12.0f), edge(0.5f, 8.0f);
    std::uniform_int_distribution<int> op(0, 9);
    bool compacted = false;
    for (int step = 0; step < 400; ++step) {
      const int what = op(rng);
      const std::size_t bytes_before = tree.memoryBytes();
      if (what < 6) {
        const Cloud batch = randomCloud(1 + step % 150, 12.0f, rng);
        std::size_t stored = 0;
        for (const auto& p : batch) stored += model.insert(p);
        EXPECT_EQ(tree.insert(batch), stored) << "step " << step;
      } else {
        Box3 box;
        box.min = {u(rng), u(rng), u(rng)};
        box.max = box.min + Eigen::Vector3f(edge(rng), edge(rng), edge(rng));
        const bool outside = what == 9;
        Cloud kept;
        for (const auto& p : model.pts)
          if (box.contains(p) == outside) kept.push_back(p);
        const std::size_t expected = model.pts.size() - kept.size();
        EXPECT_EQ(outside ? tree.deleteOutside(box) : tree.deleteBox(box), expected);
        model.pts = kept;
      }
      compacted = compacted || tree.memoryBytes() < bytes_before;
      ASSERT_EQ(tree.size(), model.pts.size()) << "step " << step;
      ASSERT_TRUE(tree.checkInvariants()) << "step " << step;
      ASSERT_GE(tree.nodeCount(), tree.size());
      if (step % 20 == 0) expectKnnMatches(tree, model.pts, rng, 14.0f, 40);
    }
    expectKnnMatches(tree, model.pts, rng, 14.0f);
    EXPECT_GT(tree.rebuildCount(), 50u);
    EXPECT_TRUE(compacted) << "the arena was never compacted";
  }
}

TEST(IkdTree, EmptyTreeAndDegenerateQueries) {
  IkdTree tree;
  std::vector<Neighbor> out(3);
  tree.knn(Eigen::Vector3f::Zero(), 5, 10.0f, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(tree.size(), 0u);
  EXPECT_EQ(tree.deleteBox(Box3{}), 0u);
  tree.insert({Eigen::Vector3f(1, 2, 3), Eigen::Vector3f(NAN, 0, 0)});
  EXPECT_EQ(tree.size(), 1u) << "non-finite points are ignored";
  tree.knn(Eigen::Vector3f::Zero(), 0, 10.0f, out);
  EXPECT_TRUE(out.empty());
  tree.knn(Eigen::Vector3f::Zero(), 3, 1.0f, out);
  EXPECT_TRUE(out.empty()) << "the only point is beyond the distance bound";
  tree.knn(Eigen::Vector3f::Zero(), 3, 4.0f, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FLOAT_EQ(out[0].squared_distance, 14.0f);
}

TEST(IkdTree, VoxelThinningKeepsOnePointPerVoxelNearestItsCentre) {
  IkdTreeConfig config;
  config.voxel_size_m = 0.5;
  IkdTree tree(config);
  std::mt19937 rng(5);
  const Cloud cloud = randomCloud(20000, 4.0f, rng);
  const std::size_t added = tree.insert(cloud);
  const Cloud live = tree.points();
  EXPECT_EQ(live.size(), tree.size());
  EXPECT_LE(live.size(), added);
  // Expected: per voxel, the input point nearest to the voxel centre.
  std::map<std::tuple<int, int, int>, float> best;
  for (const auto& p : cloud) {
    const Eigen::Vector3f key = (p / 0.5f).array().floor();
    const Eigen::Vector3f centre = (key.array() + 0.5f) * 0.5f;
    const auto t = std::make_tuple(int(key.x()), int(key.y()), int(key.z()));
    const float d = (p - centre).squaredNorm();
    auto it = best.find(t);
    if (it == best.end() || d < it->second) best[t] = d;
  }
  std::map<std::tuple<int, int, int>, int> count;
  for (const auto& p : live) {
    const Eigen::Vector3f key = (p / 0.5f).array().floor();
    const Eigen::Vector3f centre = (key.array() + 0.5f) * 0.5f;
    const auto t = std::make_tuple(int(key.x()), int(key.y()), int(key.z()));
    EXPECT_EQ(++count[t], 1) << "two points in one voxel";
    EXPECT_FLOAT_EQ((p - centre).squaredNorm(), best[t]);
  }
  EXPECT_EQ(count.size(), best.size()) << "every occupied voxel keeps a point";
  // Re-inserting the same cloud adds nothing.
  EXPECT_EQ(tree.insert(cloud), 0u);
  EXPECT_EQ(tree.size(), live.size());
  // Points moved in place by better ones: the live boxes must still prune correctly.
  expectKnnMatches(tree, live, rng, 5.0f);
  Box3 box;
  box.min = {-1.0f, -2.0f, -4.0f};
  box.max = {3.0f, 4.0f, 1.0f};
  const Cloud kept = filterOutside(live, box);
  EXPECT_EQ(tree.deleteBox(box), live.size() - kept.size());
  EXPECT_TRUE(tree.checkInvariants());
  expectKnnMatches(tree, kept, rng, 5.0f);
}

TEST(IkdTree, ThinningAfterUnthinnedBuildKeepsTheBestPointOnly) {
  IkdTreeConfig config;
  config.voxel_size_m = 1.0;
  IkdTree tree(config);
  // build() does not thin: three points in voxel (0,0,0), centre (0.5, 0.5, 0.5).
  tree.build({{0.1f, 0.1f, 0.1f}, {0.9f, 0.9f, 0.2f}, {0.3f, 0.6f, 0.5f}, {5.5f, 5.5f, 5.5f}});
  EXPECT_EQ(tree.size(), 4u);
  EXPECT_EQ(tree.insert({{0.2f, 0.2f, 0.2f}}), 0u) << "worse than the best occupant";
  EXPECT_EQ(tree.insert({{0.5f, 0.5f, 0.45f}}), 1u) << "better than every occupant";
  EXPECT_EQ(tree.size(), 2u);
  std::vector<Neighbor> out;
  tree.knn({0.0f, 0.0f, 0.0f}, 4, 100.0f, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0].point.isApprox(Eigen::Vector3f(0.5f, 0.5f, 0.45f)));
  EXPECT_EQ(tree.insert({{5.5f, 5.5f, 5.49f}}), 0u) << "the centre itself cannot be beaten";
  EXPECT_EQ(tree.insert({{-0.5f, 0.5f, 0.5f}}), 1u) << "a new voxel, across a face";
  EXPECT_EQ(tree.size(), 3u);
}

// Small fully deleted sub-trees stay lazily tagged; inserts that walk through them must pass the
// tag on to the children and never bring deleted points back.
TEST(IkdTree, InsertIntoDeletedRegionsDoesNotResurrectPoints) {
  std::mt19937 rng(21);
  Cloud all = randomCloud(20000, 10.0f, rng);
  IkdTreeConfig config = noThinning();
  config.min_rebuild_size = 1024;  // keep deleted sub-trees tagged instead of rebuilding them
  IkdTree tree(config);
  tree.build(all);
  std::uniform_real_distribution<float> u(-9.0f, 4.0f);
  std::vector<Box3> boxes;
  for (int j = 0; j < 30; ++j) {
    Box3 box;
    box.min = {u(rng), u(rng), u(rng)};
    box.max = box.min + Eigen::Vector3f::Constant(5.0f);
    const Cloud kept = filterOutside(all, box);
    EXPECT_EQ(tree.deleteBox(box), all.size() - kept.size());
    all = kept;
    boxes.push_back(box);
  }
  EXPECT_TRUE(tree.checkInvariants());
  std::uniform_real_distribution<float> unit(0.0f, 5.0f);
  Cloud fresh;
  for (int j = 0; j < 6000; ++j) {
    const Box3& box = boxes[j % boxes.size()];
    fresh.push_back(box.min + Eigen::Vector3f(unit(rng), unit(rng), unit(rng)));
  }
  EXPECT_EQ(tree.insert(fresh), fresh.size());
  all.insert(all.end(), fresh.begin(), fresh.end());
  EXPECT_EQ(tree.size(), all.size());
  EXPECT_EQ(tree.points().size(), all.size());
  EXPECT_TRUE(tree.checkInvariants());
  expectKnnMatches(tree, all, rng, 10.0f);
}

TEST(IkdTree, DeleteOutsideLeavesNothingOutside) {
  std::mt19937 rng(9);
  const Cloud cloud = randomCloud(8000, 20.0f, rng);
  IkdTree tree(noThinning());
  tree.build(cloud);
  Box3 window;
  window.min = {-5.0f, -12.0f, -3.0f};
  window.max = {9.0f, 4.0f, 15.0f};
  std::size_t inside = 0;
  for (const auto& p : cloud) inside += window.contains(p);
  EXPECT_EQ(tree.deleteOutside(window), cloud.size() - inside);
  EXPECT_EQ(tree.size(), inside);
  for (const auto& p : tree.points()) EXPECT_TRUE(window.contains(p));
  EXPECT_LT(tree.nodeCount(), cloud.size()) << "mostly deleted tree is rebuilt";
}

TEST(IkdTree, MemoryStaysBoundedUnderMovingWindow) {
  IkdTreeConfig config;
  config.voxel_size_m = 0.3;
  IkdTree tree(config);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  std::size_t max_nodes_late = 0, max_nodes_early = 0, max_bytes_late = 0, max_bytes_early = 0;
  const float half = 15.0f;
  for (int step = 0; step < 300; ++step) {
    const Eigen::Vector3f centre(0.5f * step, 0.0f, 0.0f);  // sensor moves 0.5 m per scan
    Cloud scan(800);
    for (auto& p : scan) p = centre + Eigen::Vector3f(u(rng), u(rng), 0.2f * u(rng));
    tree.insert(scan);
    Box3 window;
    window.min = centre - Eigen::Vector3f::Constant(half);
    window.max = centre + Eigen::Vector3f::Constant(half);
    tree.deleteOutside(window);
    ASSERT_GE(tree.nodeCount(), tree.size());
    if (step % 50 == 0) {
      ASSERT_TRUE(tree.checkInvariants()) << "step " << step;
    }
    std::size_t& max_nodes = step < 150 ? max_nodes_early : max_nodes_late;
    std::size_t& max_bytes = step < 150 ? max_bytes_early : max_bytes_late;
    max_nodes = std::max(max_nodes, tree.nodeCount());
    max_bytes = std::max(max_bytes, tree.memoryBytes());
  }
  // Steady state: the window holds about 20 x 20 x 4 m / 0.3^3 voxels at most.
  const double voxels_in_window = 20.0 * 20.0 * 4.0 / (0.3 * 0.3 * 0.3);
  EXPECT_LT(static_cast<double>(tree.size()), voxels_in_window);
  EXPECT_LT(static_cast<double>(max_nodes_late), 3.0 * voxels_in_window);
  EXPECT_LT(max_nodes_late, max_nodes_early * 3 / 2) << "node count keeps growing";
  EXPECT_LT(max_bytes_late, max_bytes_early * 3 / 2) << "the node arena keeps growing";
  EXPECT_LT(static_cast<double>(max_bytes_late), 4.0 * 64.0 * voxels_in_window);
  EXPECT_GT(tree.rebuildCount(), 0u);
  for (const auto& p : tree.points()) EXPECT_GT(p.x(), 0.5f * 299 - half - 1e-3f);
}

// knn() is const and stateless: concurrent searches (the pipeline may fan out over points) must
// give exactly the single-threaded results.
TEST(IkdTree, ConcurrentSearchesMatchSequentialOnes) {
  std::mt19937 rng(31);
  IkdTree tree;
  tree.insert(planarCloud(20000, rng));
  const Cloud queries = planarCloud(4000, rng);  // on the surfaces, as the pipeline's are
  std::vector<std::vector<Neighbor>> sequential(queries.size()), parallel(queries.size());
  for (std::size_t j = 0; j < queries.size(); ++j) tree.knn(queries[j], 5, 1.5f, sequential[j]);
  std::vector<std::thread> workers;
  for (std::size_t t = 0; t < 4; ++t) {
    workers.emplace_back([&, t] {
      for (std::size_t j = t; j < queries.size(); j += 4)
        tree.knn(queries[j], 5, 1.5f, parallel[j]);
    });
  }
  for (auto& w : workers) w.join();
  std::size_t found = 0;
  for (std::size_t j = 0; j < queries.size(); ++j) {
    ASSERT_EQ(parallel[j].size(), sequential[j].size()) << "query " << j;
    for (std::size_t i = 0; i < sequential[j].size(); ++i)
      EXPECT_EQ(parallel[j][i].point, sequential[j][i].point);
    found += sequential[j].size();
  }
  EXPECT_GT(found, 3 * queries.size()) << "the queries should mostly find neighbours";
}

TEST(IkdTree, ClearAndMoveKeepAWorkingTree) {
  std::mt19937 rng(2);
  const Cloud cloud = randomCloud(500, 5.0f, rng);
  IkdTree tree(noThinning());
  tree.build(cloud);
  IkdTree moved(std::move(tree));
  EXPECT_EQ(moved.size(), cloud.size());
  expectKnnMatches(moved, cloud, rng, 6.0f, 50);
  moved.clear();
  EXPECT_EQ(moved.size(), 0u);
  EXPECT_EQ(moved.nodeCount(), 0u);
  moved.insert(cloud);
  EXPECT_EQ(moved.size(), cloud.size());
}

TEST(IkdTreeConfig, ValidateNamesTheParameter) {
  IkdTreeConfig ok;
  EXPECT_NO_THROW(ok.validate());
  const auto message = [](IkdTreeConfig c) {
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  IkdTreeConfig c = ok;
  c.voxel_size_m = -1.0;
  EXPECT_NE(message(c).find("map/voxel_size"), std::string::npos);
  c = ok;
  c.voxel_size_m = NAN;
  EXPECT_NE(message(c).find("map/voxel_size"), std::string::npos);
  c = ok;
  c.balance_alpha = 0.4;
  EXPECT_NE(message(c).find("map/balance_alpha"), std::string::npos);
  c = ok;
  c.delete_alpha = 1.5;
  EXPECT_NE(message(c).find("map/delete_alpha"), std::string::npos);
  c = ok;
  c.min_rebuild_size = 0;
  EXPECT_NE(message(c).find("map/min_rebuild_size"), std::string::npos);
  EXPECT_THROW(IkdTree{c}, std::invalid_argument);
}

}  // namespace
}  // namespace pointwise_lio::core
