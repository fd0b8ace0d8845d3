// Cloud adapter on synthetic clouds in each driver's layout: per-point times, units and
// references detected, the no-time-field fallbacks, overrides, byte order and filters.
#include "pointwise_lio/ros/cloud_adapter.hpp"

#include <gtest/gtest.h>

#include <tuple>

#include "cloud_builder.hpp"

namespace pointwise_lio::ros1 {
namespace {

using test::CloudBuilder;
using test::FieldSpec;
using test::makeSweep;
using test::PointValues;
using Mode = CloudTimeDecision::Mode;

constexpr double kStamp = 1588075038.25;  // Unix time, like real drivers
constexpr double kPeriod = 0.1;
constexpr std::uint8_t U8 = 2, U16 = 4, U32 = 6, F32 = 7, F64 = 8;

// Returns the max |t_point - expected| over the points, matching by the point order.
double maxTimeError(const core::Scan& scan, const std::vector<double>& expected) {
  EXPECT_EQ(scan.points.size(), expected.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < scan.points.size() && i < expected.size(); ++i) {
    worst = std::max(worst, std::abs(scan.points[i].t - expected[i]));
  }
  return worst;
}


sensor_msgs::PointCloud2 ousterCloud(const std::vector<test::SweepPoint>& sweep, double stamp) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"intensity", F32, 16},
                  {"t", U32, 20}, {"reflectivity", U16, 24}, {"ring", U8, 26}},
                 48);
  std::vector<PointValues> values;
  for (const auto& s : sweep) {
    values.push_back(
        {s.p.x(), s.p.y(), s.p.z(), 100.0, std::round(s.t_rel * 1e9), 7, double(s.ring)});
  }
  return b.build(values, stamp);
}

std::vector<double> expectedTimes(const std::vector<test::SweepPoint>& sweep, double base) {
  std::vector<double> times;
  for (const auto& s : sweep) times.push_back(base + s.t_rel);
  return times;
}

TEST(CloudAdapter, OusterUint32NanosecondsRelative) {
  const auto sweep = makeSweep(16, 256, kPeriod);
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(ousterCloud(sweep, kStamp));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.decision.mode, Mode::kField);
  EXPECT_EQ(r.decision.field, "t");
  EXPECT_EQ(r.decision.unit, "ns");
  EXPECT_FALSE(r.decision.absolute);
  EXPECT_TRUE(r.decision_changed);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_EQ(r.points_in, sweep.size());
  EXPECT_LT(maxTimeError(r.scan, expectedTimes(sweep, kStamp)), 1e-6);
  EXPECT_FLOAT_EQ(r.scan.points[0].intensity, 100.0f);
  EXPECT_NE(r.decision.summary().find("'t' (uint32, ns, relative"), std::string::npos);
  // Same layout again: no new decision to log.
  EXPECT_FALSE(adapter.convert(ousterCloud(sweep, kStamp + 0.1)).decision_changed);
}

TEST(CloudAdapter, VelodyneFloat32SecondsRelative) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"intensity", F32, 16},
                  {"ring", U16, 20}, {"time", F32, 24}},
                 32);
  const auto sweep = makeSweep(16, 360, kPeriod);
  std::vector<PointValues> values;
  for (const auto& s : sweep) {
    values.push_back({s.p.x(), s.p.y(), s.p.z(), 5, double(s.ring), s.t_rel});
  }
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.decision.unit, "s");
  EXPECT_FALSE(r.decision.absolute);
  EXPECT_LT(maxTimeError(r.scan, expectedTimes(sweep, kStamp)), 1e-6);

  // Header stamp at the sweep end: the last point lands on the stamp.
  CloudInputConfig end;
  end.stamp = "end";
  CloudAdapter end_adapter(end);
  const CloudResult e = end_adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(e.ok);
  const double last = sweep.back().t_rel;
  EXPECT_LT(maxTimeError(e.scan, expectedTimes(sweep, kStamp - last)), 1e-6);
}

TEST(CloudAdapter, LivoxDriver2Float64NanosecondsAbsolute) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"intensity", F32, 12},
                  {"tag", U8, 16}, {"line", U8, 17}, {"timestamp", F64, 18}},
                 26);
  std::vector<PointValues> values;
  std::vector<double> expected;
  for (int i = 0; i < 2000; ++i) {
    const double t = kStamp + i * 5e-5;  // 0.1 s of a non-repetitive pattern
    const double a = i * 0.7;
    values.push_back({20.0, 5.0 * std::sin(a), 3.0 * std::cos(a), 10, 0, double(i % 6), t * 1e9});
    expected.push_back(t);
  }
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.decision.field, "timestamp");
  EXPECT_EQ(r.decision.unit, "ns");
  EXPECT_TRUE(r.decision.absolute);
  EXPECT_LT(maxTimeError(r.scan, expected), 1e-6);
}

TEST(CloudAdapter, HesaiFloat64SecondsAbsolute) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"intensity", F32, 12},
                  {"timestamp", F64, 16}, {"ring", U16, 24}},
                 32);
  const auto sweep = makeSweep(32, 200, kPeriod);
  std::vector<PointValues> values;
  for (const auto& s : sweep) {
    values.push_back({s.p.x(), s.p.y(), s.p.z(), 1, kStamp + s.t_rel, double(s.ring)});
  }
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.decision.unit, "s");
  EXPECT_TRUE(r.decision.absolute);
  EXPECT_LT(maxTimeError(r.scan, expectedTimes(sweep, kStamp)), 1e-6);
}

TEST(CloudAdapter, MillisecondAndMicrosecondUnitsDetected) {
  const auto sweep = makeSweep(4, 100, kPeriod);
  for (const auto& [unit, scale, type] :
       {std::tuple{"ms", 1e3, F32}, std::tuple{"us", 1e6, U32}}) {
    CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"offset_time", type, 12}}, 16);
    std::vector<PointValues> values;
    for (const auto& s : sweep) values.push_back({s.p.x(), s.p.y(), s.p.z(), s.t_rel * scale});
    CloudAdapter adapter(CloudInputConfig{});
    const CloudResult r = adapter.convert(b.build(values, kStamp));
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.decision.unit, unit);
    EXPECT_LT(maxTimeError(r.scan, expectedTimes(sweep, kStamp)), 2e-6) << unit;
  }
}

TEST(CloudAdapter, ConfigOverridesDetection) {
  const auto sweep = makeSweep(4, 100, kPeriod);
  CloudInputConfig config;
  config.time_unit = "us";  // wrong on purpose: the config wins, and the span warns
  config.time_reference = "relative";
  CloudAdapter adapter(config);
  const CloudResult r = adapter.convert(ousterCloud(sweep, kStamp));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.decision.unit, "us");
  EXPECT_TRUE(r.decision.from_config);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("cloud/time_unit"), std::string::npos);
}

TEST(CloudAdapter, TimesThatFitNothingAreWarned) {
  const auto sweep = makeSweep(4, 100, 3.0);  // a "sweep" of 3 s in ns: too long for 0.1 s
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(ousterCloud(sweep, kStamp));
  ASSERT_TRUE(r.ok);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("fit neither"), std::string::npos) << r.warnings.front();
}

TEST(CloudAdapter, StampOverrideShiftsRelativeAndAbsoluteTimes) {
  const auto sweep = makeSweep(4, 100, kPeriod);
  CloudAdapter adapter(CloudInputConfig{});
  const double receive = 1592833242.5;
  const CloudResult r = adapter.convert(ousterCloud(sweep, kStamp), receive);
  ASSERT_TRUE(r.ok);
  EXPECT_DOUBLE_EQ(r.scan.stamp, receive);
  EXPECT_LT(maxTimeError(r.scan, expectedTimes(sweep, receive)), 1e-6);
}

TEST(CloudAdapter, NoTimeFieldWithRingUsesAzimuth) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"ring", U16, 12}}, 16);
  const auto sweep = makeSweep(16, 900, kPeriod);
  std::vector<PointValues> values;
  for (const auto& s : sweep) values.push_back({s.p.x(), s.p.y(), s.p.z(), double(s.ring)});
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.decision.mode, Mode::kAzimuth);
  ASSERT_EQ(r.warnings.size(), 1u);  // warned once, with the decision
  EXPECT_NE(r.warnings[0].find("azimuth"), std::string::npos);
  EXPECT_LT(maxTimeError(r.scan, expectedTimes(sweep, kStamp)), 1e-5);
  EXPECT_TRUE(adapter.convert(b.build(values, kStamp + 0.1)).warnings.empty());
}

TEST(CloudAdapter, NoTimeFieldNoRingFullCircleUsesAzimuth) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}}, 12);
  const auto sweep = makeSweep(8, 720, kPeriod);
  std::vector<PointValues> values;
  for (const auto& s : sweep) values.push_back({s.p.x(), s.p.y(), s.p.z()});
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.decision.mode, Mode::kAzimuth);
  EXPECT_LT(maxTimeError(r.scan, expectedTimes(sweep, kStamp)), 1e-5);
}

TEST(CloudAdapter, NoTimeFieldNarrowFieldOfViewUsesOneStamp) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}}, 12);
  std::vector<PointValues> values;
  for (int i = 0; i < 500; ++i) values.push_back({10.0, -3.0 + 0.012 * i, 0.5});
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.decision.mode, Mode::kSingleStamp);
  ASSERT_EQ(r.warnings.size(), 1u);
  for (const auto& p : r.scan.points) EXPECT_DOUBLE_EQ(p.t, kStamp);
}

TEST(CloudAdapter, BigEndianCloudIsReadCorrectly) {
  const auto sweep = makeSweep(4, 64, kPeriod);
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"t", U32, 12}}, 16);
  std::vector<PointValues> values;
  for (const auto& s : sweep) values.push_back({s.p.x(), s.p.y(), s.p.z(), s.t_rel * 1e9});
  CloudAdapter little(CloudInputConfig{});
  CloudAdapter big(CloudInputConfig{});
  const CloudResult a = little.convert(b.build(values, kStamp, 1, false));
  const CloudResult c = big.convert(b.build(values, kStamp, 1, true));
  ASSERT_TRUE(a.ok && c.ok) << c.error;
  ASSERT_EQ(a.scan.points.size(), c.scan.points.size());
  for (std::size_t i = 0; i < a.scan.points.size(); ++i) {
    EXPECT_EQ(a.scan.points[i].p_lidar, c.scan.points[i].p_lidar);
    EXPECT_DOUBLE_EQ(a.scan.points[i].t, c.scan.points[i].t);
  }
}

TEST(CloudAdapter, OrganisedCloudWithRowPaddingAndInvalidReturns) {
  auto sweep = makeSweep(16, 128, kPeriod);
  // Column-major sweep -> row-major organised cloud (row = ring), as ouster_ros publishes.
  std::vector<test::SweepPoint> organised;
  for (int r = 0; r < 16; ++r) {
    for (int c = 0; c < 128; ++c) organised.push_back(sweep[c * 16 + r]);
  }
  for (int c = 0; c < 128; c += 2) organised[c].p.setZero();  // no return
  organised[5].p.x() = std::nanf("");
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"t", U32, 12}}, 16);
  std::vector<PointValues> values;
  for (const auto& s : organised) values.push_back({s.p.x(), s.p.y(), s.p.z(), s.t_rel * 1e9});
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, kStamp, 16, false, 24));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.points_in, 16u * 128u);
  EXPECT_EQ(r.dropped_invalid, 65u);
  EXPECT_EQ(r.scan.points.size(), 16u * 128u - 65u);
  EXPECT_NEAR(r.scan.points.back().t, kStamp + organised.back().t_rel, 1e-6);
}

TEST(CloudAdapter, RangeAndBodyBoxFilters) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}}, 12);
  std::vector<PointValues> values = {{0.2, 0, 0},  {0.6, 0.1, 0}, {5, 0, 0},
                                     {200, 0, 0}, {-0.8, 0, 0},  {-0.8, 3, 0}};
  CloudInputConfig config;
  config.body_box = {-1.0, -0.5, -0.5, -0.5, 0.5, 0.5};  // the robot behind the sensor
  config.lidar_kind = "solid_state";
  CloudAdapter adapter(config, 0.5, 150.0);
  const CloudResult r = adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.dropped_range, 2u);  // 0.2 m and 200 m
  EXPECT_EQ(r.dropped_body, 1u);   // (-0.8, 0, 0)
  ASSERT_EQ(r.scan.points.size(), 3u);
  EXPECT_FLOAT_EQ(r.scan.points[2].p_lidar.y(), 3.0f);
}

TEST(CloudAdapter, NegativeOffsetsRelativeToTheSweepEnd) {
  // Some drivers stamp the header at the sweep end and give offsets in [-period, 0].
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"time", F32, 12}}, 16);
  const auto sweep = makeSweep(4, 200, kPeriod);
  std::vector<PointValues> values;
  for (const auto& s : sweep) values.push_back({s.p.x(), s.p.y(), s.p.z(), s.t_rel - kPeriod});
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.decision.unit, "s");
  EXPECT_FALSE(r.decision.absolute);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_LT(maxTimeError(r.scan, expectedTimes(sweep, kStamp - kPeriod)), 1e-6);
}

TEST(CloudAdapter, UnsortedAndDuplicatedTimesPassThroughUnchanged) {
  // The core accepts points in any time order; the adapter must not reorder or merge them.
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"t", U32, 12}}, 16);
  std::vector<PointValues> values;
  std::vector<double> expected;
  for (int i = 0; i < 300; ++i) {
    const double t_ns = ((i * 7919) % 300) * 3e5;  // scrambled, each time used by 1..2 points
    values.push_back({8.0, 0.01 * i, 1.0, std::floor(t_ns / 6e5) * 6e5});
    expected.push_back(kStamp + 1e-9 * values.back()[3]);
  }
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(r.ok);
  EXPECT_LT(maxTimeError(r.scan, expected), 1e-6);
}

TEST(CloudAdapter, AbsurdCoordinatesAreDroppedByTheRangeFilter) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}}, 12);
  std::vector<PointValues> values = {{1e30, 0, 0}, {-3e38, 1, 1}, {5, 5, 5}, {0, 1e-20, 0}};
  CloudInputConfig config;
  config.lidar_kind = "solid_state";
  CloudAdapter adapter(config, 0.5, 150.0);
  const CloudResult r = adapter.convert(b.build(values, kStamp));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.dropped_range, 2u);
  EXPECT_EQ(r.dropped_invalid, 1u);  // 1e-20 m is a zero return
  ASSERT_EQ(r.scan.points.size(), 1u);
  EXPECT_FLOAT_EQ(r.scan.points[0].p_lidar.z(), 5.0f);
}

TEST(CloudAdapter, AllPointsFilteredIsOkWithAWarning) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}}, 12);
  CloudInputConfig config;
  config.lidar_kind = "solid_state";
  CloudAdapter adapter(config, 0.5, 150.0);
  const CloudResult r = adapter.convert(b.build({{0.1, 0, 0}, {0, 0.2, 0}}, kStamp));
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.scan.points.empty());
  ASSERT_GE(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings.front().find("no point of 2 is left"), std::string::npos);
}

TEST(CloudAdapter, InvalidConfigIsRefusedWithTheParameterName) {
  CloudInputConfig config;
  config.time_unit = "minutes";
  try {
    CloudAdapter adapter(config);
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cloud/time_unit"), std::string::npos);
  }
}

}  // namespace
}  // namespace pointwise_lio::ros1
