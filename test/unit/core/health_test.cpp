// HealthMonitor checks and HealthConfig validation, one fault at a time.
#include "pointwise_lio/core/health.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include <algorithm>
#include <vector>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/core/pipeline.hpp"

namespace pointwise_lio::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

StateCovariance smallCovariance() { return StateCovariance::Identity() * 1e-4; }

TEST(HealthMonitor, HealthyStatePasses) {
  const HealthMonitor m{HealthConfig{}};
  EXPECT_EQ(m.checkState(State{}, smallCovariance()), HealthFault::kNone);
  EXPECT_EQ(m.checkCovariance(smallCovariance()), HealthFault::kNone);
}

TEST(HealthMonitor, NonFiniteStateOrCovariance) {
  const HealthMonitor m{HealthConfig{}};
  State x;
  x.v_world.y() = kNaN;
  EXPECT_EQ(m.checkState(x, smallCovariance()), HealthFault::kStateNotFinite);
  x = State{};
  x.R_world_imu(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(m.checkState(x, smallCovariance()), HealthFault::kStateNotFinite);
  StateCovariance P = smallCovariance();
  P(idx::kBa, idx::kBa) = kNaN;
  EXPECT_EQ(m.checkState(State{}, P), HealthFault::kCovarianceNotFinite);
  P = smallCovariance();
  P(2, 7) = kNaN;  // off-diagonal: caught by the per-scan check
  EXPECT_EQ(m.checkCovariance(P), HealthFault::kCovarianceNotFinite);
}

TEST(HealthMonitor, VelocityBound) {
  HealthConfig c;
  c.max_speed_m_s = 10.0;
  const HealthMonitor m{c};
  State x;
  x.v_world = Eigen::Vector3d(6.0, 7.0, 0.0);  // 9.2 m/s
  EXPECT_EQ(m.checkState(x, smallCovariance()), HealthFault::kNone);
  x.v_world.z() = 5.0;  // 10.49 m/s
  EXPECT_EQ(m.checkState(x, smallCovariance()), HealthFault::kVelocityBound);
  EXPECT_NE(m.describe(HealthFault::kVelocityBound, x, smallCovariance(), {}).find("10.48"),
            std::string::npos);
}

TEST(HealthMonitor, CovarianceBounds) {
  const HealthConfig c;
  const HealthMonitor m{c};
  StateCovariance P = smallCovariance();
  P(idx::kPos + 1, idx::kPos + 1) = 1.01 * c.max_position_std_m * c.max_position_std_m;
  EXPECT_EQ(m.checkCovariance(P), HealthFault::kCovarianceBounds);
  P = smallCovariance();
  P(idx::kRot, idx::kRot) = 1.1 * c.max_rotation_std_rad * c.max_rotation_std_rad;
  EXPECT_EQ(m.checkCovariance(P), HealthFault::kCovarianceBounds);
  P = smallCovariance();
  P(idx::kVel + 2, idx::kVel + 2) = 1.1 * c.max_velocity_std_m_s * c.max_velocity_std_m_s;
  EXPECT_EQ(m.checkCovariance(P), HealthFault::kCovarianceBounds);
  P = smallCovariance();
  P(idx::kBg, idx::kBg) = -1e-6;  // a negative variance
  EXPECT_EQ(m.checkCovariance(P), HealthFault::kCovarianceBounds);
  P = smallCovariance();
  P(idx::kAcc, idx::kAcc) = 1.01 * c.max_covariance_trace;
  EXPECT_EQ(m.checkCovariance(P), HealthFault::kCovarianceBounds);
}

TEST(HealthMonitor, CollapseNeedsConsecutiveScansWithPointsAvailable) {
  HealthConfig c;
  c.collapse_scans = 3;
  HealthMonitor m{c};
  ScanMatchStats collapsed{1000, 10, 0.02, 50};
  ScanMatchStats healthy{1000, 800, 0.02, 50};
  ScanMatchStats few_points{50, 0, 0.0, 0};  // nothing to judge: the count is kept
  EXPECT_EQ(m.checkScan(collapsed), HealthFault::kNone);
  EXPECT_EQ(m.checkScan(few_points), HealthFault::kNone);
  EXPECT_EQ(m.checkScan(collapsed), HealthFault::kNone);
  EXPECT_EQ(m.checkScan(healthy), HealthFault::kNone);  // resets the count
  EXPECT_EQ(m.checkScan(collapsed), HealthFault::kNone);
  EXPECT_EQ(m.checkScan(collapsed), HealthFault::kNone);
  EXPECT_EQ(m.checkScan(collapsed), HealthFault::kPointsCollapsed);
  EXPECT_EQ(m.collapsedInRow(), 3u);
}

TEST(HealthMonitor, ResidualMedianBound) {
  HealthMonitor m{HealthConfig{}};
  EXPECT_EQ(m.checkScan({1000, 800, 0.24, 50}), HealthFault::kNone);
  EXPECT_EQ(m.checkScan({1000, 800, 0.26, 50}), HealthFault::kResidualsExploded);
  EXPECT_EQ(m.checkScan({1000, 800, 0.9, 4}), HealthFault::kNone) << "too few samples";
}

TEST(HealthMonitor, DisabledChecksKeepOnlyFiniteness) {
  HealthConfig c;
  c.divergence_check = false;
  HealthMonitor m{c};
  State x;
  x.v_world.x() = 1e3;
  EXPECT_EQ(m.checkState(x, smallCovariance()), HealthFault::kNone);
  x.p_world_imu.x() = kNaN;
  EXPECT_EQ(m.checkState(x, smallCovariance()), HealthFault::kStateNotFinite);
  EXPECT_EQ(m.checkScan({1000, 0, 5.0, 50}), HealthFault::kNone);
}

TEST(HealthConfig, ValidationNamesTheParameter) {
  EXPECT_NO_THROW(HealthConfig{}.validate());
  HealthConfig c;
  c.max_imu_gap_s = 0.0;
  try {
    c.validate();
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("health/max_imu_gap"), std::string::npos);
  }
  c = HealthConfig{};
  c.collapse_fused_fraction = 1.5;
  EXPECT_THROW(c.validate(), ConfigError);
  c = HealthConfig{};
  c.max_queued_scans = 1;
  EXPECT_THROW(c.validate(), ConfigError);
  PipelineConfig pc;
  pc.health.max_speed_m_s = -1.0;
  EXPECT_THROW(Pipeline{pc}, ConfigError);
}

// The health section is visited like every other (loaders, --set overrides, start-up log).
struct NameCollector {
  std::vector<std::string> names;
  std::string prefix;
  template <class S>
  void section(const char* name, S& s) {
    const std::string outer = prefix;
    prefix += std::string(name) + "/";
    s.visit(*this);
    prefix = outer;
  }
  template <class T>
  void operator()(const char* name, T&, const char*, const char*) {
    names.push_back(prefix + name);
  }
};

TEST(HealthConfig, VisitedUnderHealthSection) {
  PipelineConfig pc;
  NameCollector v;
  pc.visit(v);
  const auto has = [&](const std::string& n) {
    return std::find(v.names.begin(), v.names.end(), n) != v.names.end();
  };
  EXPECT_TRUE(has("health/max_speed"));
  EXPECT_TRUE(has("health/max_imu_gap"));
  EXPECT_TRUE(has("health/clock_jump_back"));
  EXPECT_EQ(std::count_if(v.names.begin(), v.names.end(),
                          [](const std::string& n) { return n.rfind("health/", 0) == 0; }),
            21);
}

}  // namespace
}  // namespace pointwise_lio::core
