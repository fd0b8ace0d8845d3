// Bag writer: the same seed gives the same bytes; bags open with rosbag C++ and Python; every
// model's cloud has its driver's exact layout with times that match the recording; the IMU
// has no orientation; GPS fixes are NavSatFix messages in time order, the same streamed as
// stored; pointwise_lio.yaml loads with the package's parameter loader.
#include "../../../src/sim_ros/bag_writer.hpp"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/input_config.hpp"
#include "pointwise_lio/ros/livox_custom_msg.hpp"
#include "pointwise_lio/ros/params.hpp"
#include "pointwise_lio/sim/recording_files.hpp"

namespace pointwise_lio::sim {
namespace {

namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("pwlio_sim_bag_" + name);
  fs::create_directories(dir);
  return dir;
}

SimConfig shortConfig(const std::string& lidar) {
  SimConfig c;
  c.lidar = lidar;
  c.lidar_columns = lidar.rfind("ouster", 0) == 0 ? 512 : 0;
  c.scene = "warehouse";
  c.trajectory = "handheld";
  c.static_start_s = 0.2;
  c.duration_s = 0.8;
  return c;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(BagWriter, SameSeedSameBytes) {
  const fs::path dir = tempDir("determinism");
  BagOptions o;
  o.compression = "bz2";
  writeBag((dir / "a.bag").string(), simulate(shortConfig("velodyne_vlp16")), o);
  writeBag((dir / "b.bag").string(), simulate(shortConfig("velodyne_vlp16")), o);
  SimConfig other = shortConfig("velodyne_vlp16");
  other.seed = 99;
  writeBag((dir / "c.bag").string(), simulate(other), o);
  // Streamed while simulating (what scripts/simulate does): the same bytes again.
  std::unique_ptr<BagWriter> writer;
  const Recording rec =
      simulate(shortConfig("velodyne_vlp16"),
               [&](const Recording& so_far, const core::Scan& scan, const ScanChannels& channels) {
                 if (!writer)
                   writer = std::make_unique<BagWriter>((dir / "d.bag").string(), so_far, o);
                 writer->addScan(so_far, scan, channels);
               });
  ASSERT_TRUE(writer);
  writer->finish(rec);
  EXPECT_EQ(bytes(dir / "a.bag"), bytes(dir / "d.bag"));
  EXPECT_GT(fs::file_size(dir / "a.bag"), 10000u);
  EXPECT_EQ(bytes(dir / "a.bag"), bytes(dir / "b.bag"));
  EXPECT_NE(bytes(dir / "a.bag"), bytes(dir / "c.bag"));
  fs::remove_all(dir);
}

// What scripts/simulate does now: the whole recording streamed (simulateStream), IMU samples
// queued by the writer until a scan's sweep ends: the same bytes as the stored recording's bag,
// also with IMU jitter, dropouts and a LiDAR clock offset; the same ground_truth.tum.
TEST(BagWriter, StreamedRecordingSameBytesAsStored) {
  const fs::path dir = tempDir("streamed");
  SimConfig c = shortConfig("velodyne_vlp16");
  c.imu_time_jitter_s = 0.002;
  c.imu_dropout_probability = 0.05;
  c.lidar_time_offset_s = 0.02;
  BagOptions o;
  const Recording stored = simulate(c);
  writeBag((dir / "stored.bag").string(), stored, o);
  writeGroundTruthTum((dir / "stored.tum").string(), stored);
  std::unique_ptr<BagWriter> writer;
  GroundTruthTumWriter tum((dir / "streamed.tum").string());
  Recording header;
  RecordingStream stream;
  stream.on_start = [&](const Recording& h) {
    header = h;
    writer = std::make_unique<BagWriter>((dir / "streamed.bag").string(), header, o);
  };
  stream.on_imu = [&](const GroundTruthPose& g, const core::ImuSample* s) {
    tum.add(g);
    if (s) writer->addImu(header, *s);
  };
  stream.on_scan = [&](const core::Scan& scan, const ScanChannels& ch) {
    writer->addStreamedScan(header, scan, ch);
  };
  const Recording rec = simulateStream(c, stream);
  ASSERT_TRUE(writer);
  writer->finishStreamed(rec);
  tum.close();
  EXPECT_GT(fs::file_size(dir / "stored.bag"), 10000u);
  EXPECT_EQ(bytes(dir / "stored.bag"), bytes(dir / "streamed.bag"));
  EXPECT_EQ(bytes(dir / "stored.tum"), bytes(dir / "streamed.tum"));
  fs::remove_all(dir);
}

/// Writes `c` stored and streamed into `dir`; returns the stored recording.
Recording writeStoredAndStreamed(const SimConfig& c, const fs::path& dir) {
  BagOptions o;
  const Recording stored = simulate(c);
  writeBag((dir / "stored.bag").string(), stored, o);
  std::unique_ptr<BagWriter> writer;
  Recording header;
  RecordingStream stream;
  stream.on_start = [&](const Recording& h) {
    header = h;
    writer = std::make_unique<BagWriter>((dir / "streamed.bag").string(), header, o);
  };
  stream.on_imu = [&](const GroundTruthPose&, const core::ImuSample* s) {
    if (s) writer->addImu(header, *s);
  };
  stream.on_scan = [&](const core::Scan& scan, const ScanChannels& ch) {
    writer->addStreamedScan(header, scan, ch);
  };
  stream.on_gps = [&](const GpsSample& fix) { writer->addGps(header, fix); };
  const Recording rec = simulateStream(c, stream);
  writer->finishStreamed(rec);
  return stored;
}

TEST(BagWriter, GpsFixesAreNavSatFixInTimeOrder) {
  const fs::path dir = tempDir("gps");
  SimConfig c = shortConfig("velodyne_vlp16");
  c.duration_s = 2.0;
  c.gps.enable = true;
  c.gps.rate_hz = 10.0;
  c.gps.outages = {{0.5, 0.8}};
  const Recording stored = writeStoredAndStreamed(c, dir);
  EXPECT_EQ(bytes(dir / "stored.bag"), bytes(dir / "streamed.bag"));
  ASSERT_EQ(stored.gps.size(), 21u - 4u);  // 0.0 .. 2.0 s at 10 Hz, 0.5 .. 0.8 s out
  rosbag::Bag bag((dir / "stored.bag").string(), rosbag::bagmode::Read);
  std::size_t k = 0;
  double last_record_time = 0.0;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    EXPECT_GE(m.getTime().toSec(), last_record_time - 0.2) << "record-time order";
    if (m.getDataType() != "sensor_msgs/Imu") last_record_time = m.getTime().toSec();
    const auto fix = m.instantiate<sensor_msgs::NavSatFix>();
    if (!fix) continue;
    ASSERT_LT(k, stored.gps.size());
    const GpsSample& s = stored.gps[k++];
    EXPECT_EQ(m.getTopic(), "/gps/fix");
    EXPECT_EQ(fix->header.frame_id, "gps_link");
    EXPECT_DOUBLE_EQ(fix->header.stamp.toSec(), s.t);
    EXPECT_EQ(fix->status.status, sensor_msgs::NavSatStatus::STATUS_FIX);
    EXPECT_EQ(fix->latitude, s.latitude_deg);
    EXPECT_EQ(fix->altitude, s.altitude_m);
    EXPECT_EQ(fix->position_covariance_type,
              sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN);
    EXPECT_DOUBLE_EQ(fix->position_covariance[0], 0.25);
    EXPECT_DOUBLE_EQ(fix->position_covariance[8], 1.0);
    EXPECT_EQ(fix->position_covariance[1], 0.0);
  }
  EXPECT_EQ(k, stored.gps.size());
  fs::remove_all(dir);
}

const sensor_msgs::PointField* field(const sensor_msgs::PointCloud2& c, const std::string& name) {
  for (const auto& f : c.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

template <class T>
T read(const sensor_msgs::PointCloud2& c, size_t point, const std::string& name) {
  const sensor_msgs::PointField* f = field(c, name);
  T v;
  std::memcpy(&v, &c.data[point * c.point_step + f->offset], sizeof(T));
  return v;
}

struct Layout {
  std::uint32_t point_step;
  std::string time_field;
  std::uint32_t time_offset;
  std::uint8_t time_type;
};

class EveryCloudLayout : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryCloudLayout, DriverLayoutAndTimesMatchTheRecording) {
  const std::map<std::string, Layout> layouts = {
      {"ouster_os1_64", {48, "t", 20, sensor_msgs::PointField::UINT32}},
      {"velodyne_vlp16", {22, "time", 18, sensor_msgs::PointField::FLOAT32}},
      {"livox_mid360", {26, "timestamp", 18, sensor_msgs::PointField::FLOAT64}},
      {"hesai_xt32", {48, "timestamp", 24, sensor_msgs::PointField::FLOAT64}}};
  const Layout& want = layouts.at(GetParam());
  const fs::path dir = tempDir(GetParam());
  const Recording rec = simulate(shortConfig(GetParam()));
  writeBag((dir / "data.bag").string(), rec, BagOptions());
  rosbag::Bag bag((dir / "data.bag").string(), rosbag::bagmode::Read);
  size_t scans = 0, imus = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    if (auto imu = m.instantiate<sensor_msgs::Imu>()) {
      EXPECT_EQ(m.getTopic(), rec.lidar.imu_topic);
      EXPECT_EQ(imu->orientation_covariance[0], -1.0);
      EXPECT_EQ(imu->header.frame_id, rec.lidar.imu_frame);
      EXPECT_NEAR(imu->header.stamp.toSec(), rec.imu[imus].t, 1e-6);
      EXPECT_EQ(imu->angular_velocity.x, rec.imu[imus].gyro_imu.x());
      EXPECT_EQ(imu->angular_velocity_covariance[0], 0.0) << "no truth in the messages";
      EXPECT_EQ(imu->linear_acceleration_covariance[4], 0.0);
      ++imus;
      continue;
    }
    auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
    ASSERT_TRUE(cloud) << m.getDataType();
    EXPECT_EQ(m.getTopic(), rec.lidar.lidar_topic);
    EXPECT_EQ(cloud->header.frame_id, rec.lidar.lidar_frame);
    EXPECT_EQ(cloud->point_step, want.point_step);
    const sensor_msgs::PointField* t = field(*cloud, want.time_field);
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(t->offset, want.time_offset);
    EXPECT_EQ(t->datatype, want.time_type);
    const core::Scan& scan = rec.scans[scans];
    EXPECT_NEAR(cloud->header.stamp.toSec(), scan.stamp, 1e-6);
    EXPECT_GT(m.getTime().toSec(), scan.stamp) << "recorded after the sweep";
    if (GetParam() == "ouster_os1_64") {
      EXPECT_EQ(cloud->height, 64u);
      EXPECT_EQ(cloud->width, 512u);
      const size_t cell = rec.channels[scans].ring[0] * 512 + rec.channels[scans].column[0];
      EXPECT_NEAR(read<std::uint32_t>(*cloud, cell, "t") * 1e-9, scan.points[0].t - scan.stamp,
                  2e-9);
      EXPECT_EQ(read<float>(*cloud, cell, "x"), scan.points[0].p_lidar.x());
    } else {
      EXPECT_EQ(cloud->width, scan.points.size());
      const size_t i = scan.points.size() / 2;
      EXPECT_EQ(read<float>(*cloud, i, "y"), scan.points[i].p_lidar.y());
      double time = 0.0;
      if (want.time_type == sensor_msgs::PointField::FLOAT32) {
        time = scan.stamp + read<float>(*cloud, i, want.time_field);
      } else {
        time =
            read<double>(*cloud, i, want.time_field) * (GetParam() == "livox_mid360" ? 1e-9 : 1.0);
      }
      EXPECT_NEAR(time, scan.points[i].t, 1e-6);
    }
    ++scans;
  }
  EXPECT_EQ(scans, rec.scans.size());
  EXPECT_EQ(imus, rec.imu.size());
  bag.close();
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(All, EveryCloudLayout,
                         ::testing::Values("ouster_os1_64", "velodyne_vlp16", "livox_mid360",
                                           "hesai_xt32"));

TEST(BagWriter, LivoxCustomMsgAndNoTimeFieldOptions) {
  const fs::path dir = tempDir("options");
  BagOptions o;
  o.livox_custom_msg = true;
  const Recording avia = simulate(shortConfig("livox_avia"));
  const BagDescription d = writeBag((dir / "avia.bag").string(), avia, o);
  EXPECT_EQ(d.cloud_message_type, "livox_ros_driver/CustomMsg");
  rosbag::Bag bag((dir / "avia.bag").string(), rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(avia.lidar.lidar_topic));
  size_t k = 0;
  for (const rosbag::MessageInstance& m : view) {
    auto msg = m.instantiate<ros1::livox1::CustomMsg>();
    ASSERT_TRUE(msg);
    const core::Scan& scan = avia.scans[k++];
    ASSERT_EQ(msg->point_num, scan.points.size());
    const auto& last = msg->points.back();
    EXPECT_NEAR((msg->timebase + last.offset_time) * 1e-9, scan.points.back().t, 2e-9);
    EXPECT_EQ(last.z, scan.points.back().p_lidar.z());
  }
  EXPECT_EQ(k, avia.scans.size());
  bag.close();
  BagOptions no_time;
  no_time.cloud_fields = "xyzir";
  EXPECT_EQ(writeBag((dir / "v.bag").string(), simulate(shortConfig("velodyne_vlp16")), no_time)
                .time_field,
            "none");
  EXPECT_THROW(writeBag((dir / "x.bag").string(), avia, no_time), std::invalid_argument);
  BagOptions bad;
  bad.cloud_fields = "xyzt";
  EXPECT_THROW(writeBag((dir / "y.bag").string(), simulate(shortConfig("velodyne_vlp16")), bad),
               std::invalid_argument);
  fs::remove_all(dir);
}

/// A Velodyne recording with only x, y, z (pcl::PointXYZ) or x, y, z, intensity
/// (pcl::PointXYZI, as Spot's payload driver publishes): the layout, and the ROS adapter's
/// azimuth timing (no time or ring field) against the true point times.
class VelodyneWithoutTime : public ::testing::TestWithParam<std::string> {};

TEST_P(VelodyneWithoutTime, LayoutAndAzimuthTimingOfTheRosAdapter) {
  const fs::path dir = tempDir("xyz_" + GetParam());
  const Recording rec = simulate(shortConfig("velodyne_vlp16"));
  BagOptions o;
  o.cloud_fields = GetParam();
  const BagDescription d = writeBag((dir / "data.bag").string(), rec, o);
  EXPECT_EQ(d.time_field, "none");
  rosbag::Bag bag((dir / "data.bag").string(), rosbag::bagmode::Read);
  ros1::CloudInputConfig input;  // the shipped velodyne defaults: time_field auto, lidar_kind auto
  ros1::CloudAdapter adapter(input);
  size_t k = 0, points = 0;
  double sum_error = 0.0, worst = 0.0;
  rosbag::View clouds(bag, rosbag::TopicQuery("/velodyne_points"));
  for (const rosbag::MessageInstance& m : clouds) {
    const auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
    ASSERT_TRUE(cloud);
    EXPECT_EQ(cloud->point_step, GetParam() == "xyz" ? 16u : 32u);
    EXPECT_EQ(cloud->fields.size(), GetParam() == "xyz" ? 3u : 4u);
    EXPECT_EQ(field(*cloud, "time"), nullptr);
    EXPECT_EQ(field(*cloud, "ring"), nullptr);
    const ros1::CloudResult r = adapter.convert(*cloud);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.decision.mode, ros1::CloudTimeDecision::Mode::kAzimuth) << r.decision.summary();
    const core::Scan& truth = rec.scans[k++];
    ASSERT_EQ(r.scan.points.size(), truth.points.size());
    for (size_t i = 0; i < truth.points.size(); ++i) {
      EXPECT_EQ(r.scan.points[i].p_lidar, truth.points[i].p_lidar);
      const double e = std::abs(r.scan.points[i].t - truth.points[i].t);
      sum_error += e;
      worst = std::max(worst, e);
    }
    points += truth.points.size();
  }
  EXPECT_EQ(k, rec.scans.size());
  const double mean = sum_error / std::max<size_t>(1, points);
  std::printf("%s: azimuth timing vs truth: mean %.1f ns, worst %.1f ns over %zu points\n",
              GetParam().c_str(), mean * 1e9, worst * 1e9, points);
  // The points lie on the nominal beam directions, whose azimuth is linear in the firing time:
  // the azimuth timing is exact up to float32 coordinates (measured: 1.5 ns mean, 5.4 ns worst).
  EXPECT_LT(mean, 3e-9);
  EXPECT_LT(worst, 11e-9);
  bag.close();
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Fields, VelodyneWithoutTime, ::testing::Values("xyz", "xyzi"));

TEST(BagWriter, OpensWithPythonRosbag) {
  const fs::path dir = tempDir("python");
  BagOptions o;
  o.livox_custom_msg = true;
  o.livox_driver = 2;
  const Recording rec = simulate(shortConfig("livox_mid360"));
  writeBag((dir / "data.bag").string(), rec, o);
  const std::string script =
      "import rosbag,sys\n"
      "b=rosbag.Bag(sys.argv[1])\n"
      "n={}\n"
      "for topic,msg,t in b.read_messages():\n"
      "  n[msg._type]=n.get(msg._type,0)+1\n"
      "  last=msg\n"
      "print(n.get('livox_ros_driver2/CustomMsg',0), n.get('sensor_msgs/Imu',0))\n";
  std::ofstream((dir / "read.py").string()) << script;
  const std::string cmd = "/usr/bin/python3 " + (dir / "read.py").string() + " " +
                          (dir / "data.bag").string() + " > " + (dir / "out.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "python rosbag failed";
  std::ifstream out((dir / "out.txt").string());
  size_t clouds = 0, imus = 0;
  out >> clouds >> imus;
  EXPECT_EQ(clouds, rec.scans.size());
  EXPECT_EQ(imus, rec.imu.size());
  fs::remove_all(dir);
}

std::string text(const fs::path& p) { return bytes(p); }

TEST(RecordingFiles, OdometryYamlLoadsWithTheParameterLoader) {
  const fs::path dir = tempDir("yaml");
  SimConfig c = shortConfig("livox_avia");
  c.accel_in_g = true;
  c.lidar_time_offset_s = 0.002;
  c.lidar_enabled = false;
  const Recording rec = simulate(c);
  BagDescription bag;
  writeOdometryYaml((dir / "pointwise_lio.yaml").string(), rec, bag);
  writeMetaYaml((dir / "meta.yaml").string(), rec, bag);
  ros1::ParamTree tree;
  tree.mergeYamlFile((dir / "pointwise_lio.yaml").string());
  core::PipelineConfig pipeline;
  ros1::InputConfig input;
  ros1::loadParams(tree, pipeline);
  ros1::loadParams(tree, input);
  EXPECT_NO_THROW(tree.requireNoUnknownKeys());
  EXPECT_NO_THROW(pipeline.validate());
  EXPECT_EQ(input.imu_topic, "/livox/imu");
  EXPECT_EQ(input.lidar_topic, "/livox/lidar");
  EXPECT_EQ(pipeline.imu.accel_unit, "g");
  EXPECT_EQ(pipeline.imu.gyro_range_rad_s, c.gyro_range_rad_s);
  // The user gets the NOMINAL extrinsic, not the true one, and no time offset.
  EXPECT_EQ(pipeline.lidar.time_offset_s, core::PipelineConfig().lidar.time_offset_s);
  EXPECT_EQ(pipeline.lidar.p_imu_lidar(), rec.p_imu_lidar_nominal);
  EXPECT_LT((pipeline.lidar.R_imu_lidar() - rec.q_imu_lidar_nominal.toRotationMatrix()).norm(),
            1e-15);
  EXPECT_GT((pipeline.lidar.p_imu_lidar() - rec.p_imu_lidar).norm(), 0.009);
  // meta.yaml is valid YAML for PyYAML (what rosparam and scripts use) and has the truth.
  const std::string cmd =
      "/usr/bin/python3 -c \"import yaml,sys; m=yaml.safe_load(open(sys.argv[1])); t=m['truth'];"
      " assert m['imu']['accel_unit']=='g' and m['seed']==1, m;"
      " assert t['lidar_time_offset']==0.002 and t['imu']['preset']=='handheld', t;"
      " assert abs(t['extrinsic_error']['rotation_deg']-0.5)<1e-9, t;"
      " assert t['imu']['measured_per_sample_std']['standing']['gyro']>0.004, t;"
      " assert len(t['lidar']['beam_elevation_error_deg'])==6, t\" " +
      (dir / "meta.yaml").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  fs::remove_all(dir);
}

// pointwise_lio.yaml holds only what a user knows: none of the truth's keys or values.
TEST(RecordingFiles, OdometryYamlCarriesNoTruth) {
  const fs::path dir = tempDir("no_truth");
  SimConfig c = shortConfig("velodyne_vlp16");
  c.trajectory = "legged";
  c.imu_mount = "upside_down_yaw90";
  c.lidar_enabled = false;
  const Recording rec = simulate(c);
  BagOptions xyz;
  xyz.cloud_fields = "xyz";
  writeOdometryYaml((dir / "pointwise_lio.yaml").string(), rec, describeBag(rec, xyz));
  writeMetaYaml((dir / "meta.yaml").string(), rec, describeBag(rec, xyz));
  const std::string yaml = text(dir / "pointwise_lio.yaml");
  for (const char* key : {"noise", "bias", "walk", "time_offset", "vibration", "density",
                          "scale", "misalignment", "mount", "truth", "drift"}) {
    EXPECT_EQ(yaml.find(key), std::string::npos) << key << " in\n" << yaml;
  }
  EXPECT_NE(yaml.find("time_field: none"), std::string::npos) << yaml;
  ros1::ParamTree tree;
  tree.mergeYamlFile((dir / "pointwise_lio.yaml").string());
  core::PipelineConfig pipeline;
  ros1::loadParams(tree, pipeline);
  const double angle = Eigen::AngleAxisd(rec.q_imu_lidar.toRotationMatrix().transpose() *
                                         pipeline.lidar.R_imu_lidar()).angle();
  EXPECT_NEAR(angle * 180.0 / M_PI, 0.5, 1e-6) << "the nominal rotation is 0.5 deg off";
  EXPECT_NEAR((pipeline.lidar.p_imu_lidar() - rec.p_imu_lidar).norm(), 0.01, 1e-9);
  // The true extrinsic includes the mount: R_imu_lidar = R_body_imu^T R_body_lidar.
  EXPECT_LT((rec.q_imu_lidar.toRotationMatrix() -
             rec.imu_truth.R_body_imu.transpose() * rec.lidar.R_imu_lidar).norm(), 1e-12);
  // The IMU messages carry no noise either: their covariances are "unknown" (zeros).
  EXPECT_NE(text(dir / "meta.yaml").find("upside_down_yaw90"), std::string::npos);
  fs::remove_all(dir);
}

TEST(RecordingFiles, GroundTruthTumHasOnePosePerImuSample) {
  const fs::path dir = tempDir("tum");
  SimConfig c = shortConfig("velodyne_vlp16");
  c.lidar_enabled = false;
  const Recording rec = simulate(c);
  writeGroundTruthTum((dir / "gt.tum").string(), rec);
  std::ifstream in((dir / "gt.tum").string());
  double t, x, y, z, qx, qy, qz, qw;
  size_t n = 0;
  while (in >> t >> x >> y >> z >> qx >> qy >> qz >> qw) {
    EXPECT_NEAR(t, rec.ground_truth[n].t, 1e-9);
    EXPECT_NEAR(x, rec.ground_truth[n].p_world_imu.x(), 1e-9);
    EXPECT_NEAR(qx * qx + qy * qy + qz * qz + qw * qw, 1.0, 1e-10);
    ++n;
  }
  EXPECT_EQ(n, rec.ground_truth.size());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pointwise_lio::sim
