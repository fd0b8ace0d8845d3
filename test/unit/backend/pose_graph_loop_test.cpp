// Pose graph with loop closures on a drifted circle (a 314 m loop of 40 keyframes): one exact
// loop edge removes the end-point drift; false loops do little damage under the Cauchy loss;
// the graduated loss closes a loop that the plain Cauchy loss leaves open.
#include <gtest/gtest.h>

#include <cstdio>

#include "pointwise_lio/backend/pose_graph.hpp"
#include "pose_graph_fixtures.hpp"

namespace pointwise_lio::backend {
namespace {

using test::makePose;
using test::Poses;

constexpr int kNodes = 40;
constexpr double kRadius = 50.0;       // m: a 314 m loop, 7.85 m between keyframes
constexpr double kScaleDrift = 0.005;  // odometry translations 0.5 % too long

// Odometry edges with the uncertainty a 1 %/m drift model gives (yaw drift of 0.003 rad per
// edge is 0.6 sigma), and an ICP-like loop edge.
const Matrix6d kOdometryInformation = test::diagonalInformation(0.005, 0.08);
const Matrix6d kLoopInformation = test::diagonalInformation(0.005, 0.05);

struct DriftedLoop {
  explicit DriftedLoop(double yaw_drift_per_edge) {
    for (int k = 0; k + 1 < kNodes; ++k) {
      odometry.push_back(test::drifted(test::relative(truth[k], truth[k + 1]),
                                       Eigen::Vector3d(0, 0, yaw_drift_per_edge),
                                       1.0 + kScaleDrift));
    }
    dead_reckoning = test::chain(truth[0], odometry);
  }
  Poses truth = test::circle(kNodes, kRadius);
  Poses odometry;  // relative poses, drifted
  Poses dead_reckoning;
};

struct Result {
  Poses poses;
  PoseGraphSummary summary;
};

/// Odometry + the exact loop (0, last) + optional extra (false) loops, solved.
Result solve(const DriftedLoop& loop, PoseGraphConfig config,
             const std::vector<std::pair<std::pair<int, int>, Eigen::Isometry3d>>& extra = {}) {
  config.gravity_prior_sigma_rad = -1.0;
  config.max_iterations = 200;
  PoseGraph graph(config);
  for (int k = 0; k < kNodes; ++k) graph.addNode(k, loop.dead_reckoning[k]);
  for (int k = 0; k + 1 < kNodes; ++k) {
    graph.addOdometryEdge(k, k + 1, loop.odometry[k], kOdometryInformation);
  }
  graph.addLoopEdge(0, kNodes - 1, test::relative(loop.truth[0], loop.truth[kNodes - 1]),
                    kLoopInformation);
  for (const auto& [ids, T] : extra) graph.addLoopEdge(ids.first, ids.second, T, kLoopInformation);
  Result r;
  r.summary = graph.optimize();
  EXPECT_TRUE(r.summary.usable);
  r.poses = test::graphPoses(graph, kNodes);
  return r;
}

double maxPositionError(const Poses& estimate, const Poses& truth) {
  double worst = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    worst = std::max(worst, test::positionError(estimate[k], truth[k]));
  }
  return worst;
}

TEST(PoseGraphLoop, ExactLoopEdgeRemovesTheDrift) {
  const DriftedLoop loop(0.003);  // 6.7 deg of yaw drift over the loop
  const Result r = solve(loop, PoseGraphConfig{});
  const double end_before = test::positionError(loop.dead_reckoning.back(), loop.truth.back());
  const double end_after = test::positionError(r.poses.back(), loop.truth.back());
  const double max_error = maxPositionError(r.poses, loop.truth);
  std::printf(
      "drifted loop: end-point error %.2f m -> %.3f m, max node error %.2f -> %.3f m, "
      "%d iterations, %.1f ms\n",
      end_before, end_after, maxPositionError(loop.dead_reckoning, loop.truth), max_error,
      r.summary.iterations, r.summary.solve_ms);
  EXPECT_GT(end_before, 5.0);
  EXPECT_LT(end_after, 0.1 * end_before);
  // What a loop cannot correct: a circle scaled by (1 + kScaleDrift) about node 0 closes as
  // well as the true one, so each node may keep kScaleDrift * |p_k - p_0| <= kScaleDrift * 2R
  // (0.5 m); the yaw drift is fully observable (the loop's rotation must sum to 2 pi).
  EXPECT_LT(max_error, 1.2 * kScaleDrift * 2.0 * kRadius);
  EXPECT_GT(max_error, 0.3 * kScaleDrift * 2.0 * kRadius);  // the scale error does remain
}

TEST(PoseGraphLoop, FalseLoopDoesLittleDamageUnderTheRobustLoss) {
  const DriftedLoop loop(0.003);
  const double baseline = test::rmsPositionError(solve(loop, PoseGraphConfig{}).poses, loop.truth);
  PoseGraphConfig non_robust;
  non_robust.loop_robust_scale = 1e9;  // quadratic
  non_robust.loop_robust_stages = 0;
  for (double offset_m : {2.0, 5.0, 10.0}) {
    // A false loop between nodes 1 and 38 (15.7 m apart) that is off by offset_m sideways.
    const Eigen::Isometry3d wrong = test::relative(loop.truth[1], loop.truth[kNodes - 2]) *
                                    makePose(Eigen::Vector3d::Zero(), {0.0, offset_m, 0.0});
    const auto rms = [&](const PoseGraphConfig& c) {
      return test::rmsPositionError(solve(loop, c, {{{1, kNodes - 2}, wrong}}).poses, loop.truth);
    };
    const double damage_robust = rms(PoseGraphConfig{}) - baseline;
    const double damage_plain = rms(non_robust) - baseline;
    std::printf(
        "false loop off by %4.1f m: rms error grows by %.3f m (Cauchy) vs %.3f m "
        "(quadratic); baseline %.3f m\n",
        offset_m, damage_robust, damage_plain, baseline);
    EXPECT_LT(damage_robust, 0.1);
    EXPECT_GT(damage_plain, 5.0 * std::max(damage_robust, 0.01));
  }
}

TEST(PoseGraphLoop, GraduatedLossClosesALoopThePlainCauchyLeavesOpen) {
  const DriftedLoop loop(0.006);  // 13 deg of yaw drift, 11.5 m at the end
  PoseGraphConfig plain;
  plain.loop_robust_stages = 0;
  const Result open = solve(loop, plain);
  const Result closed = solve(loop, PoseGraphConfig{});
  const double end_before = test::positionError(loop.dead_reckoning.back(), loop.truth.back());
  const double end_plain = test::positionError(open.poses.back(), loop.truth.back());
  const double end_graduated = test::positionError(closed.poses.back(), loop.truth.back());
  std::printf(
      "large drift: end-point error %.2f m; plain Cauchy %.3f m, graduated %.3f m "
      "(%d vs %d iterations)\n",
      end_before, end_plain, end_graduated, open.summary.iterations, closed.summary.iterations);
  EXPECT_GT(end_plain, 0.3 * end_before);  // stuck in the local minimum
  EXPECT_LT(end_graduated, 0.05 * end_before);
}

TEST(PoseGraphLoop, IncrementalOptimisationMatchesOneShot) {
  // The Backend grows the graph and optimises again and again: the result must not depend on
  // the history (later nodes start from the dead reckoning, earlier ones from the last solve).
  const DriftedLoop loop(0.003);
  const Result one_shot = solve(loop, PoseGraphConfig{});
  PoseGraphConfig config;
  config.gravity_prior_sigma_rad = -1.0;
  config.max_iterations = 200;
  PoseGraph graph(config);
  for (int k = 0; k < kNodes; ++k) {
    graph.addNode(k, k == 0 ? loop.dead_reckoning[0]
                            : graph.pose(k - 1) * loop.odometry[k - 1]);  // from the last solve
    if (k > 0) graph.addOdometryEdge(k - 1, k, loop.odometry[k - 1], kOdometryInformation);
    if (k % 10 == 9) {
      EXPECT_TRUE(graph.optimize().usable);
    }
  }
  graph.addLoopEdge(0, kNodes - 1, test::relative(loop.truth[0], loop.truth[kNodes - 1]),
                    kLoopInformation);
  EXPECT_TRUE(graph.optimize().usable);
  for (int k = 0; k < kNodes; ++k) {
    EXPECT_LT(test::positionError(graph.pose(k), one_shot.poses[k]), 1e-4) << "node " << k;
    EXPECT_LT(test::rotationError(graph.pose(k), one_shot.poses[k]), 1e-6) << "node " << k;
  }
}

}  // namespace
}  // namespace pointwise_lio::backend
