// Pose graph priors: the gravity prior recovers roll/pitch of odometry that tilts; GPS fixes in
// an ENU frame rotated by a known yaw give back T_map_enu and remove the odometry drift.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "pointwise_lio/backend/pose_graph.hpp"
#include "pose_graph_fixtures.hpp"

namespace pointwise_lio::backend {
namespace {

using test::makePose;
using test::Poses;

struct Chain {
  Poses truth;
  Poses odometry;
  Poses dead_reckoning;
};

Chain driftedCircle(int n, double radius, const Eigen::Vector3d& rot_drift, double scale) {
  Chain c;
  c.truth = test::circle(n, radius);
  for (int k = 0; k + 1 < n; ++k) {
    c.odometry.push_back(
        test::drifted(test::relative(c.truth[k], c.truth[k + 1]), rot_drift, scale));
  }
  c.dead_reckoning = test::chain(c.truth[0], c.odometry);
  return c;
}

const Matrix6d kOdometryInformation = test::diagonalInformation(0.003, 0.04);

double maxTiltError(const Poses& estimate, const Poses& truth) {
  double worst = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    worst = std::max(worst, test::tiltError(estimate[k], truth[k]));
  }
  return worst;
}

Poses solveTilted(const Chain& c, double gravity_sigma) {
  PoseGraphConfig config;
  config.gravity_prior_sigma_rad = gravity_sigma;
  config.max_iterations = 100;
  PoseGraph graph(config);
  const int n = static_cast<int>(c.truth.size());
  for (int k = 0; k < n; ++k) graph.addNode(k, c.dead_reckoning[k]);
  for (int k = 0; k + 1 < n; ++k)
    graph.addOdometryEdge(k, k + 1, c.odometry[k], kOdometryInformation);
  for (int k = 0; k < n; ++k) {
    // The filter's up direction in the IMU frame (gravity is observable by the filter).
    graph.addGravityPrior(k, c.truth[k].rotation().transpose() * Eigen::Vector3d::UnitZ());
  }
  EXPECT_TRUE(graph.optimize().usable);
  return test::graphPoses(graph, n);
}

/// Tilt the gravity prior leaves at the free end of a chain whose edges each tilt by d: the
/// linear chain sum (x_k+1 - x_k - d)^2 / so^2 + sum x_k^2 / sg^2 is solved by x_k = x_N r^(N-k)
/// with r^2 - (2 + lambda) r + 1 = 0, lambda = so^2 / sg^2, and x_N = d / (1 - r + lambda).
double endTiltBound(double d, double sigma_odometry, double sigma_gravity) {
  const double lambda = std::pow(sigma_odometry / sigma_gravity, 2);
  const double r = ((2.0 + lambda) - std::sqrt((2.0 + lambda) * (2.0 + lambda) - 4.0)) / 2.0;
  return d / (1.0 - r + lambda);
}

TEST(PoseGraphPrior, GravityPriorRecoversRollAndPitch) {
  // A straight 200 m drive whose odometry rolls 0.2 deg and pitches 0.29 deg per edge: the
  // tilt adds up to 14 deg after 40 edges.
  const Eigen::Vector3d tilt_drift(0.0035, 0.005, 0.0);
  Chain c;
  for (int k = 0; k <= 40; ++k) c.truth.push_back(makePose({0, 0, 0.3}, {5.0 * k, 2.0 * k, 0}));
  for (int k = 0; k < 40; ++k) {
    c.odometry.push_back(test::drifted(test::relative(c.truth[k], c.truth[k + 1]), tilt_drift, 1));
  }
  c.dead_reckoning = test::chain(c.truth[0], c.odometry);
  const double sigma_gravity = 0.01;
  const Poses without = solveTilted(c, -1.0);
  const Poses with = solveTilted(c, sigma_gravity);
  const double tilt_without = maxTiltError(without, c.truth);
  const double tilt_with = maxTiltError(with, c.truth);
  const double bound = endTiltBound(tilt_drift.norm(), 0.003, sigma_gravity);
  double z_without = 0.0, z_with = 0.0;
  for (std::size_t k = 0; k < c.truth.size(); ++k) {
    z_without = std::max(z_without, std::abs(without[k].translation().z()));
    z_with = std::max(z_with, std::abs(with[k].translation().z()));
  }
  std::printf(
      "gravity prior: max tilt error %.2f deg (odometry), %.2f deg (no prior), "
      "%.3f deg (prior; linear-chain value %.3f deg); max height error %.2f -> %.2f m\n",
      maxTiltError(c.dead_reckoning, c.truth) * 180 / M_PI, tilt_without * 180 / M_PI,
      tilt_with * 180 / M_PI, bound * 180 / M_PI, z_without, z_with);
  EXPECT_GT(tilt_without, 0.2);
  EXPECT_LT(tilt_with, 1.15 * bound);
  EXPECT_GT(tilt_with, 0.85 * bound);  // the end keeps the tilt the chain model predicts
  // Away from the free end the prior holds the tilt to a fraction of it.
  EXPECT_LT(maxTiltError(Poses(with.begin(), with.end() - 10),
                         Poses(c.truth.begin(), c.truth.end() - 10)),
            0.1 * bound);
  EXPECT_LT(z_with, 0.1 * z_without);
}

struct GpsResult {
  double yaw_error_deg = 0.0;      ///< of T_map_enu
  double origin_error_m = 0.0;     ///< node 0 (the map origin) in ENU: T_enu_map's translation
  double enu_rms_initial_m = 0.0;  ///< dead reckoning through the closed-form T_map_enu
  double enu_rms_m = 0.0;          ///< T_enu_map * T_map_imu against the truth, in ENU
};

/// 60 keyframes on a 377 m circle with odometry drifting in yaw and scale, a fix with 1 m noise
/// per axis at each, in an ENU frame rotated by 37 deg and offset; T_map_enu initialised in
/// closed form from the dead reckoning, then estimated with the graph.
GpsResult solveGps(double yaw_drift, double sigma_rotation, unsigned seed,
                   const PoseGraphConfig& config = PoseGraphConfig{}, int outlier_every = 0) {
  const int n = 60;
  const Chain c = driftedCircle(n, 60.0, Eigen::Vector3d(0.0, 0.0, yaw_drift), 1.003);
  const Eigen::Isometry3d T_map_enu_true =
      makePose({0, 0, 37.0 * M_PI / 180.0}, {120.0, -45.0, 3.0});
  const Eigen::Isometry3d T_enu_map_true = T_map_enu_true.inverse();
  const Eigen::Vector3d lever(0.2, 0.0, 0.5);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  PoseGraph graph(config);
  std::vector<Eigen::Vector3d> p_map_antenna, p_enu;
  for (int k = 0; k < n; ++k) {
    graph.addNode(k, c.dead_reckoning[k]);
    graph.addGravityPrior(k, c.truth[k].rotation().transpose() * Eigen::Vector3d::UnitZ());
    p_enu.push_back(T_enu_map_true * (c.truth[k] * lever) +
                    Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    p_map_antenna.push_back(c.dead_reckoning[k] * lever);
    // Multipath outliers: every outlier_every-th fix 20 m off (the fit below still uses them).
    if (outlier_every > 0 && k % outlier_every == outlier_every / 2) {
      p_enu.back() += Eigen::Vector3d(20.0, -10.0, 0.0);
    }
    graph.addGps(k, lever, p_enu.back(), Eigen::Matrix3d::Identity());
  }
  for (int k = 0; k + 1 < n; ++k) {
    graph.addOdometryEdge(k, k + 1, c.odometry[k], test::diagonalInformation(sigma_rotation, 0.06));
  }
  Eigen::Isometry3d T_initial;
  EXPECT_TRUE(estimateMapFromEnu(p_map_antenna, p_enu, &T_initial));
  EXPECT_EQ(graph.optimize().gps_factors_used, 0u);  // no T_map_enu yet: the GPS waits
  graph.setMapFromEnu(T_initial);
  const PoseGraphSummary summary = graph.optimize();
  EXPECT_TRUE(summary.usable);
  EXPECT_EQ(summary.gps_factors_used, static_cast<std::size_t>(n));
  const Eigen::Isometry3d T = graph.T_map_enu();
  GpsResult r;
  r.yaw_error_deg = test::rotationError(T, T_map_enu_true) * 180.0 / M_PI;
  r.origin_error_m = (T.inverse().translation() - T_enu_map_true.translation()).norm();
  Poses enu_initial, enu_estimate, enu_truth;
  for (int k = 0; k < n; ++k) {
    enu_initial.push_back(T_initial.inverse() * c.dead_reckoning[k]);
    enu_estimate.push_back(T.inverse() * graph.pose(k));
    enu_truth.push_back(T_enu_map_true * c.truth[k]);
  }
  r.enu_rms_initial_m = test::rmsPositionError(enu_initial, enu_truth);
  r.enu_rms_m = test::rmsPositionError(enu_estimate, enu_truth);
  std::printf(
      "gps (yaw drift %.4f rad/edge, odometry sigma %.3f rad): T_map_enu yaw error "
      "%.3f deg, map origin in ENU off by %.3f m; ENU rms error %.2f m -> %.3f m\n",
      yaw_drift, sigma_rotation, r.yaw_error_deg, r.origin_error_m, r.enu_rms_initial_m,
      r.enu_rms_m);
  return r;
}

// T_map_enu's yaw is the heading in ENU of the first node (fixed: it defines the map frame),
// known as well as the GPS over the stretch the odometry ties to it determines it: precise
// with accurate odometry, looser when the odometry is allowed to bend.
TEST(PoseGraphPrior, GpsRecoversMapFromEnuWithAccurateOdometry) {
  for (unsigned seed : {11u, 12u, 13u}) {
    const GpsResult r = solveGps(0.0003, 0.001, seed);
    // Measured over the seeds: yaw 0.30-0.47 deg, origin 0.10-0.48 m (node 0 is an end node).
    EXPECT_LT(r.yaw_error_deg, 0.8);
    EXPECT_LT(r.origin_error_m, 0.7);
    EXPECT_LT(r.enu_rms_m, 0.5);
  }
}

TEST(PoseGraphPrior, GpsRemovesOdometryDrift) {
  for (unsigned seed : {11u, 12u, 13u}) {
    const GpsResult r = solveGps(0.002, 0.004, seed);  // 6.8 deg of yaw drift over the loop
    EXPECT_LT(r.enu_rms_m, 0.25 * r.enu_rms_initial_m);
    EXPECT_LT(r.enu_rms_m, 0.6);
    // Measured: yaw 0.93-1.27 deg, origin 0.39-0.63 m, ENU rms 0.29-0.41 m (from 2.0 m).
    EXPECT_LT(r.yaw_error_deg, 2.0);
    EXPECT_LT(r.origin_error_m, 1.0);
  }
}

TEST(PoseGraphPrior, HuberLossLimitsGpsOutliers) {
  PoseGraphConfig quadratic;
  quadratic.gps_robust_scale = 1e9;
  const GpsResult clean = solveGps(0.002, 0.004, 11);
  const GpsResult huber = solveGps(0.002, 0.004, 11, PoseGraphConfig{}, 10);  // 6 of 60 fixes
  const GpsResult plain = solveGps(0.002, 0.004, 11, quadratic, 10);
  std::printf(
      "gps outliers (6 of 60 fixes 22 m off): ENU rms %.3f m (Huber) vs %.3f m "
      "(quadratic), %.3f m without outliers\n",
      huber.enu_rms_m, plain.enu_rms_m, clean.enu_rms_m);
  EXPECT_LT(huber.enu_rms_m - clean.enu_rms_m, 0.3 * (plain.enu_rms_m - clean.enu_rms_m));
  EXPECT_LT(huber.enu_rms_m, 2.0 * clean.enu_rms_m);
}

}  // namespace
}  // namespace pointwise_lio::backend
