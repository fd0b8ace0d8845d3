// k-nearest search edge cases that exercise the pruning paths: exact ties and duplicates, the
// distance bound hit exactly, k larger than the tree, queries far outside or between clusters,
// points on leaf box faces, and deleted slots next to live ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "pointwise_lio/core/ikd_tree.hpp"
#include "knn_reference.hpp"

namespace pointwise_lio::core {
namespace {

using Cloud = std::vector<Eigen::Vector3f>;

IkdTreeConfig noThinning() {
  IkdTreeConfig c;
  c.voxel_size_m = 0.0;
  return c;
}

using test::bruteKnn;

// Exact comparison: the same distances (bit for bit), each returned point at its distance and
// present in the cloud, nearest first.
void expectExact(const IkdTree& tree, const Cloud& cloud, const Eigen::Vector3f& q, int k,
                 float max_d) {
  std::vector<Neighbor> out;
  tree.knn(q, k, max_d, out);
  const std::vector<float> ref = bruteKnn(cloud, q, k, max_d);
  ASSERT_EQ(out.size(), ref.size()) << "q " << q.transpose() << " k " << k << " d " << max_d;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_EQ(out[i].squared_distance, ref[i]) << "rank " << i;
    EXPECT_EQ((out[i].point - q).squaredNorm(), out[i].squared_distance);
    EXPECT_NE(std::find(cloud.begin(), cloud.end(), out[i].point), cloud.end());
  }
}

// Integer grid, every point three times: distances tie in large groups, on leaf box faces and
// across the split planes.
Cloud gridWithDuplicates(int n) {
  Cloud c;
  for (int copy = 0; copy < 3; ++copy)
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y)
        for (int z = 0; z < n; ++z) c.emplace_back(float(x), float(y), float(z));
  return c;
}

TEST(IkdTreeSearch, TiesAndDuplicatesOnAGridMatchBruteForce) {
  const Cloud cloud = gridWithDuplicates(9);
  IkdTree built(noThinning()), grown(noThinning());
  built.build(cloud);
  for (std::size_t j = 0; j < cloud.size(); j += 97)
    grown.insert(Cloud(cloud.begin() + j, cloud.begin() + std::min(cloud.size(), j + 97)));
  ASSERT_EQ(grown.size(), cloud.size());
  for (const IkdTree* tree : {&built, &grown}) {
    for (float x = -1.0f; x <= 9.5f; x += 0.5f) {
      for (float y : {0.0f, 3.5f, 8.0f}) {
        const Eigen::Vector3f q(x, y, 4.0f);
        for (int k : {1, 3, 5, 7, 20}) {
          expectExact(*tree, cloud, q, k, 1.0f);  // bound exactly at a grid distance
          expectExact(*tree, cloud, q, k, 1.5f);
          expectExact(*tree, cloud, q, k, 1e9f);
        }
      }
    }
  }
}

TEST(IkdTreeSearch, BoundIsInclusiveAtAPointsExactDistance) {
  IkdTree tree(noThinning());
  const Cloud cloud = {{3, 4, 0}, {0, 0, 5.5f}, {-6, 0, 0}, {0, 0, 0.25f}};
  tree.build(cloud);
  std::vector<Neighbor> out;
  tree.knn(Eigen::Vector3f::Zero(), 5, 5.0f, out);  // |(3,4,0)| = 5 exactly
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].squared_distance, 0.0625f);
  EXPECT_EQ(out[1].squared_distance, 25.0f);
  tree.knn(Eigen::Vector3f::Zero(), 5, std::nextafter(5.0f, 0.0f), out);
  ASSERT_EQ(out.size(), 1u);
  tree.knn(Eigen::Vector3f::Zero(), 5, 0.0f, out);
  EXPECT_TRUE(out.empty());
  tree.knn(Eigen::Vector3f(0, 0, 0.25f), 5, 0.0f, out);  // a zero bound still finds the point
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].squared_distance, 0.0f);
}

TEST(IkdTreeSearch, KLargerThanTheTreeReturnsEveryPointWithinTheBound) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  Cloud cloud;
  for (int j = 0; j < 40; ++j) cloud.emplace_back(u(rng), u(rng), u(rng));
  IkdTree tree(noThinning());
  tree.insert(cloud);
  std::vector<Neighbor> out;
  tree.knn(Eigen::Vector3f::Zero(), 100, std::numeric_limits<float>::infinity(), out);
  ASSERT_EQ(out.size(), cloud.size());
  for (std::size_t i = 1; i < out.size(); ++i)
    EXPECT_LE(out[i - 1].squared_distance, out[i].squared_distance);
  for (float d : {0.5f, 2.0f, 4.0f}) expectExact(tree, cloud, Eigen::Vector3f(1, -1, 0), 100, d);
}

// Clusters far apart: queries between and beyond them prune whole sub-trees on their boxes;
// queries with the bound reaching just one cluster must not lose its points.
TEST(IkdTreeSearch, QueriesBetweenAndBeyondClustersMatchBruteForce) {
  std::mt19937 rng(4);
  std::normal_distribution<float> spread(0.0f, 0.3f);
  Cloud cloud;
  for (int c = 0; c < 6; ++c)
    for (int j = 0; j < 400; ++j)
      cloud.emplace_back(10.0f * c + spread(rng), spread(rng), spread(rng));
  IkdTree tree(noThinning());
  tree.build(cloud);
  for (float x = -20.0f; x <= 70.0f; x += 0.73f)
    for (float max_d : {0.3f, 2.0f, 5.2f, 1e9f})
      expectExact(tree, cloud, {x, 0.2f, -0.1f}, 5, max_d);
}

// Bounds set to the brute-force k-th distance: the pruning bound and the k-th point coincide, the
// case where a box distance rounded above a point's distance would drop it.
TEST(IkdTreeSearch, BoundEqualToTheKthDistanceKeepsThatPoint) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  Cloud cloud;
  for (int j = 0; j < 5000; ++j) cloud.emplace_back(u(rng), u(rng), 0.1f * u(rng));
  IkdTree tree(noThinning());
  tree.build(cloud);
  for (int j = 0; j < 300; ++j) {
    const Eigen::Vector3f q(u(rng), u(rng), 0.0f);
    const std::vector<float> ref = bruteKnn(cloud, q, 5, 1e9f);
    expectExact(tree, cloud, q, 5, std::sqrt(ref.back()));
    expectExact(tree, cloud, q, 5, std::nextafter(std::sqrt(ref.back()), 0.0f));
  }
}

// Deleted slots sit next to live ones in the leaves (partial box deletes): never returned.
TEST(IkdTreeSearch, DeletedNeighboursAreNeverReturned) {
  const Cloud grid = gridWithDuplicates(8);
  IkdTree tree(noThinning());
  tree.build(grid);
  Box3 box;
  box.min = {1.5f, 1.5f, -1.0f};
  box.max = {4.5f, 9.0f, 3.5f};
  tree.deleteBox(box);
  Cloud live;
  for (const auto& p : grid)
    if (!box.contains(p)) live.push_back(p);
  ASSERT_EQ(tree.size(), live.size());
  for (float x = 0.0f; x <= 7.0f; x += 0.5f)
    for (float z = 0.0f; z <= 7.0f; z += 1.5f)
      for (int k : {1, 5, 9}) expectExact(tree, live, {x, 3.0f, z}, k, 2.0f);
}

TEST(IkdTreeSearch, NonFiniteQueriesFindNothing) {
  IkdTree tree(noThinning());
  tree.build(gridWithDuplicates(3));
  std::vector<Neighbor> out(2);
  for (const Eigen::Vector3f& q : {Eigen::Vector3f(NAN, 0, 0), Eigen::Vector3f(0, INFINITY, 0),
                                   Eigen::Vector3f(0, 0, -INFINITY)}) {
    tree.knn(q, 5, 1e9f, out);
    EXPECT_TRUE(out.empty());
  }
}

}  // namespace
}  // namespace pointwise_lio::core
