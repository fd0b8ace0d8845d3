// Malformed LiDAR messages: each gives ok == false with an error naming what is wrong, and never
// crashes or reads outside the buffer (run these under ASan to check the latter).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cloud_builder.hpp"
#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/livox_custom_msg.hpp"

namespace pointwise_lio::ros1 {
namespace {

using test::CloudBuilder;
using test::PointValues;

constexpr std::uint8_t F32 = 7, U32 = 6;

sensor_msgs::PointCloud2 goodCloud(int n = 100) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"t", U32, 12}}, 16);
  std::vector<PointValues> values;
  for (int i = 0; i < n; ++i) values.push_back({5.0 + i * 0.01, 1.0, 0.5, i * 1e6});
  return b.build(values, 100.0);
}

// Expects a refusal whose error mentions `needle`.
void expectRefused(const sensor_msgs::PointCloud2& msg, const std::string& needle) {
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(msg);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.scan.points.empty());
  EXPECT_NE(r.error.find(needle), std::string::npos) << "error was: " << r.error;
}

TEST(CloudMalformed, GoodCloudIsAccepted) {
  CloudAdapter adapter(CloudInputConfig{});
  EXPECT_TRUE(adapter.convert(goodCloud()).ok);
}

TEST(CloudMalformed, DataSizeNotWidthHeightPointStep) {
  auto msg = goodCloud();
  msg.data.resize(msg.data.size() - 5);
  expectRefused(msg, "data size 1595 B does not match width 100 x height 1 x point_step 16");
  msg = goodCloud();
  msg.width = 200;
  expectRefused(msg, "does not match");
}

// Fuzzing finding F1 (test/fuzz/corpus/cloud/F1_cloud_size_product_wraps.bin): width 2^31 x
// height 2^31 x point_step 4 wrapped to 0 = the data size; reserve() then threw out of convert().
TEST(CloudMalformed, SizeProductThatWrapsIsRefused) {
  CloudBuilder b({{"x", 1, 0}, {"y", 1, 1}, {"z", 1, 2}}, 4);
  auto msg = b.build({}, 100.0);
  msg.width = msg.height = 1u << 31;
  msg.row_step = 0;
  msg.data.clear();
  CloudAdapter adapter(CloudInputConfig{});
  CloudResult r;
  EXPECT_NO_THROW(r = adapter.convert(msg));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error,
            "data size 0 B does not match width 2147483648 x height 2147483648 x point_step 4 "
            "(more points than the data holds)");
  msg.data.assign(16, 1);  // still far too little, whatever row_step says
  msg.row_step = 0xffffffffu;
  EXPECT_NO_THROW(r = adapter.convert(msg));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("data size 16 B does not match width 2147483648"), std::string::npos);
}

TEST(CloudMalformed, RowStepTimesHeightBeyondTheDataIsRefused) {
  auto msg = goodCloud(4);
  msg.height = 2;
  msg.width = 2;
  msg.row_step = 0xffffffffu;  // row_step x height far beyond the data
  msg.data.push_back(0);         // 65 B: neither packed (64 B) nor row_step x height
  expectRefused(msg, "data size 65 B does not match width 2 x height 2 x point_step 16 = 64 B "
                     "(or row_step 4294967295 x height)");
  msg.data.pop_back();  // packed: accepted, row_step ignored
  CloudAdapter adapter(CloudInputConfig{});
  EXPECT_TRUE(adapter.convert(msg).ok);
}

// Fuzzing finding F3 (corpus/cloud/F3_cloud_nan_intensity_kept.bin): a non-finite intensity
// keeps the point, with intensity 0.
TEST(CloudMalformed, NonFiniteIntensityBecomesZero) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"intensity", F32, 12}}, 16);
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> intensity = {std::nan(""), inf, -inf, 7.0};
  std::vector<PointValues> values;
  for (std::size_t i = 0; i < intensity.size(); ++i) {
    values.push_back({5.0 + i, 1.0, 0.5, intensity[i]});
  }
  CloudInputConfig config;
  config.lidar_kind = "solid_state";
  CloudAdapter adapter(config);
  const CloudResult r = adapter.convert(b.build(values, 100.0));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.dropped_invalid, 0u);
  ASSERT_EQ(r.scan.points.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(r.scan.points[i].intensity, i == 3 ? 7.0f : 0.0f) << "point " << i;
    EXPECT_FLOAT_EQ(r.scan.points[i].p_lidar.x(), 5.0f + i);
  }
}

// Fuzzing finding F4 (corpus/cloud/F4_cloud_ring_float_to_int_overflow.bin): a float ring of
// 4.17e9 was cast to int (undefined). Ring ids that are not finite or outside [0, 65535] are
// unknown; a cloud with no usable ring id is timed as one without a ring field, here a
// counter-clockwise sweep (the ring-less default direction would be clockwise).
TEST(CloudMalformed, RingOutOfRangeIsUnknown) {
  const double period = 0.1, stamp = 100.0;
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"ring", F32, 12}}, 16);
  const auto sweep = test::makeSweep(4, 1000, period);
  const std::vector<double> bad_rings = {4.17e9, std::nan(""), -1.0, 70000.0};
  std::vector<PointValues> values;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const auto& s = sweep[i];  // mirrored in y: counter-clockwise
    values.push_back({s.p.x(), -s.p.y(), s.p.z(), bad_rings[i % bad_rings.size()]});
  }
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, stamp));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.decision.mode, CloudTimeDecision::Mode::kAzimuth);
  ASSERT_EQ(r.scan.points.size(), sweep.size());
  double max_error = 0.0;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    max_error = std::max(max_error, std::abs(r.scan.points[i].t - (stamp + sweep[i].t_rel)));
  }
  EXPECT_LT(max_error, 1e-5);
}

TEST(CloudMalformed, PointStepSmallerThanTheFields) {
  auto msg = goodCloud();
  msg.point_step = 12;  // t at 12..16 no longer fits
  msg.row_step = 12 * msg.width;
  msg.data.resize(12 * msg.width);
  expectRefused(msg, "past point_step 12");
}

TEST(CloudMalformed, FieldPastTheEnd) {
  auto msg = goodCloud();
  msg.fields[2].offset = 14;  // z at 14..18 > 16
  expectRefused(msg, "field 'z:float32@14' ends at byte 18, past point_step 16");
}

TEST(CloudMalformed, UnknownDatatype) {
  auto msg = goodCloud();
  msg.fields[0].datatype = 9;
  expectRefused(msg, "field 'x' has unknown datatype 9");
}

TEST(CloudMalformed, OverlappingFields) {
  auto msg = goodCloud();
  msg.fields[1].offset = 2;  // y overlaps x
  expectRefused(msg, "fields 'x' and 'y' overlap");
}

TEST(CloudMalformed, EmptyCloud) {
  auto msg = goodCloud();
  msg.width = 0;
  msg.data.clear();
  expectRefused(msg, "empty cloud");
}

TEST(CloudMalformed, ZeroPointStep) {
  auto msg = goodCloud();
  msg.point_step = 0;
  expectRefused(msg, "point_step is 0");
}

TEST(CloudMalformed, MissingXyz) {
  auto msg = goodCloud();
  msg.fields[2].name = "height";
  expectRefused(msg, "no x, y, z fields (fields: x:float32@0 y:float32@4 height:float32@8");
}

TEST(CloudMalformed, AllNanOrInf) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}}, 12);
  std::vector<PointValues> values(50, PointValues{std::nan(""), 1.0, 1.0});
  values.push_back({INFINITY, 0, 0});
  values.push_back({0, 0, 0});
  expectRefused(b.build(values, 1.0), "all 52 points are NaN, Inf or zero");
}

TEST(CloudMalformed, NanTimesAreDroppedNotFused) {
  CloudBuilder b({{"x", F32, 0}, {"y", F32, 4}, {"z", F32, 8}, {"time", F32, 12}}, 16);
  std::vector<PointValues> values = {{5, 0, 0, 0.0}, {5, 1, 0, std::nan("")}, {5, 2, 0, 0.05}};
  CloudAdapter adapter(CloudInputConfig{});
  const CloudResult r = adapter.convert(b.build(values, 1.0));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.dropped_invalid, 1u);
  EXPECT_EQ(r.scan.points.size(), 2u);
}

TEST(CloudMalformed, ConfiguredTimeFieldAbsent) {
  CloudInputConfig config;
  config.time_field = "offset_time";
  CloudAdapter adapter(config);
  const CloudResult r = adapter.convert(goodCloud());
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("cloud/time_field 'offset_time' is not in the cloud"),
            std::string::npos);
}

TEST(CloudMalformed, RandomMetadataNeverCrashes) {
  std::mt19937 rng(7);
  CloudAdapter adapter(CloudInputConfig{});
  int refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    auto msg = goodCloud(1 + rng() % 20);
    switch (rng() % 6) {
      case 0: msg.fields[rng() % 4].offset = rng() % 64; break;
      case 1: msg.fields[rng() % 4].datatype = rng() % 12; break;
      case 2: msg.point_step = rng() % 40; break;
      case 3: msg.width = rng() % 40; break;
      case 4: msg.data.resize(rng() % 400); break;
      case 5: msg.height = rng() % 3; msg.row_step = rng() % 400; break;
    }
    const CloudResult r = adapter.convert(msg);
    if (!r.ok) {
      ++refused;
      EXPECT_FALSE(r.error.empty());
    }
  }
  EXPECT_GT(refused, 500);
}

// --- Livox CustomMsg bytes -------------------------------------------------------------------

std::vector<std::uint8_t> serializeLivox(const livox2::CustomMsg& msg) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(msg));
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, msg);
  return bytes;
}

livox2::CustomMsg livoxMsg(int n) {
  livox2::CustomMsg msg;
  msg.header.stamp.fromSec(1700000000.0);
  msg.header.frame_id = "livox_frame";
  msg.timebase = 1700000000000000000ULL;
  msg.point_num = n;
  for (int i = 0; i < n; ++i) {
    livox2::CustomPoint p;
    p.offset_time = i * 10000;
    p.x = 10.0f;
    p.y = 0.01f * i;
    p.z = 1.0f;
    msg.points.push_back(p);
  }
  return msg;
}

TEST(CloudMalformed, LivoxTruncatedTrailingAndAbsurdCounts) {
  CloudAdapter adapter(CloudInputConfig{});
  auto bytes = serializeLivox(livoxMsg(10));
  const auto good = adapter.convertLivox(bytes.data(), bytes.size());
  ASSERT_TRUE(good.ok) << good.error;

  auto cut = bytes;
  cut.resize(cut.size() - 7);
  EXPECT_NE(adapter.convertLivox(cut.data(), cut.size()).error.find("holds only 9"),
            std::string::npos);
  auto extra = bytes;
  extra.push_back(0);
  EXPECT_NE(adapter.convertLivox(extra.data(), extra.size()).error.find("1 trailing bytes"),
            std::string::npos);
  EXPECT_NE(adapter.convertLivox(bytes.data(), 10).error.find("truncated"), std::string::npos);
  auto huge = bytes;
  const std::uint32_t absurd = 0xffffffffu;  // frame_id length
  std::memcpy(huge.data() + 12, &absurd, 4);
  EXPECT_NE(adapter.convertLivox(huge.data(), huge.size()).error.find("frame_id length"),
            std::string::npos);
  const auto empty = serializeLivox(livoxMsg(0));
  EXPECT_EQ(adapter.convertLivox(empty.data(), empty.size()).error,
            "empty Livox CustomMsg (0 points)");
}

TEST(CloudMalformed, LivoxRandomBytesNeverCrash) {
  std::mt19937 rng(3);
  CloudAdapter adapter(CloudInputConfig{});
  const auto bytes = serializeLivox(livoxMsg(20));
  for (int trial = 0; trial < 3000; ++trial) {
    auto copy = bytes;
    for (int k = 0; k < 4; ++k) copy[rng() % copy.size()] = static_cast<std::uint8_t>(rng());
    copy.resize(rng() % (copy.size() + 1));
    const auto r = adapter.convertLivox(copy.data(), copy.size());
    if (!r.ok) {
      EXPECT_FALSE(r.error.empty());
    }
  }
}

}  // namespace
}  // namespace pointwise_lio::ros1
