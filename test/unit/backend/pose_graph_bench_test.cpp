// Solve time of a keyframe-sized graph: 2000 nodes along a 10 km drive that revisits its
// start area 20 times (20 loop edges), drifted odometry, gravity priors. Prints the figure;
// asserts only the accuracy (the time depends on the machine).
#include <gtest/gtest.h>

#include <cstdio>

#include "pointwise_lio/backend/pose_graph.hpp"
#include "pose_graph_fixtures.hpp"

namespace pointwise_lio::backend {
namespace {

using test::Poses;

void solveBig(int robust_stages) {
  // 20 laps of a 100-keyframe circle (radius 80 m, 5 m between keyframes); each lap ends with
  // a loop edge back to the first keyframe of the run.
  constexpr int kLap = 100;
  constexpr int kLaps = 20;
  const Poses lap = test::circle(kLap, 80.0);
  Poses truth;
  for (int k = 0; k < kLap * kLaps; ++k) truth.push_back(lap[k % kLap]);
  Poses odometry;
  for (std::size_t k = 0; k + 1 < truth.size(); ++k) {
    odometry.push_back(test::drifted(test::relative(truth[k], truth[k + 1]),
                                     Eigen::Vector3d(0.0002, -0.0001, 0.001), 1.002));
  }
  const Poses dead_reckoning = test::chain(truth[0], odometry);
  PoseGraphConfig config;
  config.loop_robust_stages = robust_stages;
  PoseGraph graph(config);
  const int n = static_cast<int>(truth.size());
  for (int k = 0; k < n; ++k) {
    graph.addNode(k, dead_reckoning[k]);
    graph.addGravityPrior(k, truth[k].rotation().transpose() * Eigen::Vector3d::UnitZ());
  }
  for (int k = 0; k + 1 < n; ++k) {
    graph.addOdometryEdge(k, k + 1, odometry[k], test::diagonalInformation(0.003, 0.05));
  }
  for (int lap_end = kLap - 1; lap_end < n; lap_end += kLap) {
    graph.addLoopEdge(0, lap_end, test::relative(truth[0], truth[lap_end]),
                      test::diagonalInformation(0.005, 0.05));
  }
  ASSERT_EQ(graph.loopEdgeCount(), static_cast<std::size_t>(kLaps));
  const PoseGraphSummary summary = graph.optimize();
  const double rms_before = test::rmsPositionError(dead_reckoning, truth);
  const double rms_after = test::rmsPositionError(test::graphPoses(graph, n), truth);
  std::printf(
      "pose graph %d nodes, %d loops: %.1f ms (%d iterations over %d robust stages), "
      "rms error %.1f m -> %.2f m\n",
      n, kLaps, summary.solve_ms, summary.iterations, robust_stages + 1, rms_before, rms_after);
  EXPECT_TRUE(summary.usable);
  EXPECT_LT(rms_after, 0.05 * rms_before);
}

TEST(PoseGraphBench, TwoThousandNodesTwentyLoops) {
  solveBig(PoseGraphConfig{}.loop_robust_stages);  // the default: graduated loss
  solveBig(0);                                     // one solve
}

}  // namespace
}  // namespace pointwise_lio::backend
