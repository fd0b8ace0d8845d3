// OfflineRunner: bag -> adapters -> core::Pipeline -> trajectory.tum, map.pcd, stats.json (and
// the back-end's files); the checks of the bag itself are in offline_runner_bag.cpp.
#include "pointwise_lio/ros/offline_runner.hpp"

#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include "pointwise_lio/core/pipeline.hpp"
#include "pointwise_lio/ros/backend_bridge.hpp"
#include "pointwise_lio/ros/cloud_adapter.hpp"
#include "pointwise_lio/ros/extrinsic_tf.hpp"
#include "pointwise_lio/ros/file_io.hpp"
#include "pointwise_lio/ros/imu_adapter.hpp"
#include "pointwise_lio/ros/input_config.hpp"
#include "pointwise_lio/ros/node_config.hpp"
#include "pointwise_lio/ros/params.hpp"
#include "offline_runner_impl.hpp"

namespace pointwise_lio::ros1 {

namespace {

double cpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

/// This process's own peak RSS (VmHWM). Not getrusage's ru_maxrss: Linux carries that across
/// exec(), so a runner started from a large parent (e.g. a Python script) would report the parent.
double peakRssMb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024.0;
  }
  rusage usage{};  // no /proc: the rusage figure is the best there is
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux: KiB
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double index = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(index));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (index - lo) * (values[hi] - values[lo]);
}

}  // namespace

OfflineRunner::OfflineRunner(RunnerOptions options) : impl_(new Impl) {
  impl_->options = std::move(options);
  try {
    for (const auto& file : impl_->options.config_files) impl_->tree.mergeYamlFile(file);
    for (const auto& assignment : impl_->options.overrides) impl_->tree.set(assignment);
    loadConfigs(impl_->tree, impl_->pipeline_config, impl_->input);
    loadParams(impl_->tree, impl_->node, "node/");
    loadBackendConfig(impl_->tree, impl_->backend);
    impl_->tree.requireNoUnknownKeys();
    // Bag topics are absolute; a node-relative name ("points") means the root namespace here.
    for (std::string* topic :
         {&impl_->input.imu_topic, &impl_->input.lidar_topic, &impl_->node.gps_topic}) {
      if (topic->front() != '/') topic->insert(topic->begin(), '/');
    }
  } catch (...) {
    delete impl_;
    throw;
  }
}

OfflineRunner::~OfflineRunner() { delete impl_; }

namespace {

std::vector<ParamEntry> allEntries(const core::PipelineConfig& pipeline, const InputConfig& input,
                                   const backend::BackendConfig& backend) {
  std::vector<ParamEntry> entries = listParams(pipeline);
  for (const std::vector<ParamEntry>& more :
       {listParams(input), listParams(input.extrinsic, "lidar/"),
        listParams(backend, "backend/")}) {
    entries.insert(entries.end(), more.begin(), more.end());
  }
  return entries;
}

}  // namespace

std::string OfflineRunner::parameterListing() const {
  return formatParams(allEntries(impl_->pipeline_config, impl_->input, impl_->backend),
                      &impl_->tree);
}

std::string OfflineRunner::parameterTable() const {
  std::vector<ParamEntry> entries =
      allEntries(impl_->pipeline_config, impl_->input, impl_->backend);
  const std::vector<ParamEntry> node = listParams(impl_->node, "node/");  // used by the node only
  entries.insert(entries.end(), node.begin(), node.end());
  return formatParamsMarkdown(entries);
}

void OfflineRunner::Impl::note(const std::string& warning) {
  if (seen_warnings.insert(warning).second && seen_warnings.size() <= 20) {
    stats.warnings.push_back(warning);
    if (!options.quiet) std::cerr << "warning: " << warning << "\n";
  }
}

void OfflineRunner::Impl::noteClock(const ClockCheck& check) {
  if (check.mismatch && stats.clock_message.empty()) {
    stats.clock_message = check.message;
    if (!options.quiet) std::cerr << "error: " << check.message << "\n";
  }
}

void OfflineRunner::Impl::collect(const core::ProcessOutput& out) {
  if (backend_run) backend_run->add(out);
  for (const auto& odometry : out.odometry) tum->add(odometry);
  stats.odometry += out.odometry.size();
  for (const auto& scan : out.scans) {
    stats.scan_cpu_ms.push_back(scan.cpu_ms);
    stats.scan_stamps.push_back(scan.stamp);
    stats.points_fused += scan.points_fused;
    stats.saturated_gyro_channels += scan.saturated_gyro_channels;
    stats.saturated_accel_channels += scan.saturated_accel_channels;
  }
}

void OfflineRunner::Impl::onImu(const rosbag::MessageInstance& m, ImuAdapter& imu,
                                ClockChecker& clock, core::Pipeline& pipeline) {
  const auto msg = m.instantiate<sensor_msgs::Imu>();
  if (!msg) return;
  const double override_s =
      input.time_source == "receive" ? m.getTime().toSec() : std::nan("");
  const ImuResult result = imu.convert(*msg, override_s);
  if (!result.ok) {
    ++stats.imu_refused;
    note("IMU sample refused: " + result.error);
    return;
  }
  noteClock(clock.addImuStamp(result.sample.t));
  pipeline.addImu(result.sample);
  ++stats.imu_samples;
}

void OfflineRunner::Impl::onCloud(const rosbag::MessageInstance& m, CloudAdapter& cloud,
                                  ClockChecker& clock, core::Pipeline& pipeline) {
  const double override_s =
      input.time_source == "receive" ? m.getTime().toSec() : std::nan("");
  CloudResult result;
  if (CloudAdapter::isLivoxDatatype(m.getDataType())) {
    std::vector<std::uint8_t> bytes(m.size());
    ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
    m.write(stream);
    result = cloud.convertLivox(bytes.data(), bytes.size(), m.getDataType(), override_s);
  } else if (const auto msg = m.instantiate<sensor_msgs::PointCloud2>()) {
    result = cloud.convert(*msg, override_s);
  }
  for (const auto& warning : result.warnings) note(warning);
  if (!result.ok) {
    ++stats.scans_refused;
    note("scan refused: " + result.error);
    return;
  }
  if (result.decision_changed) stats.cloud_decision = result.decision.summary();
  noteClock(clock.addCloudStamp(result.scan.stamp));
  ++stats.scans;
  stats.points += result.scan.points.size();
  pipeline.addScan(result.scan);
}

void OfflineRunner::Impl::finish(core::Pipeline& pipeline, double wall_s, double cpu_s) {
  stats.wall_seconds = wall_s;
  stats.cpu_seconds = cpu_s;
  stats.real_time_factor = wall_s > 0.0 ? stats.duration_s / wall_s : 0.0;
  stats.scan_cpu_ms_p50 = percentile(stats.scan_cpu_ms, 0.5);
  stats.scan_cpu_ms_p95 = percentile(stats.scan_cpu_ms, 0.95);
  stats.scan_cpu_ms_max = percentile(stats.scan_cpu_ms, 1.0);
  stats.map_points = pipeline.mapSize();
  stats.init_status = pipeline.initStatus().message;
  const core::LidarTimeOffset offset = pipeline.lidarTimeOffset();
  stats.time_offset_configured_s = offset.configured_s;
  stats.time_offset_estimated_s = offset.estimated_s;
  stats.time_offset_std_s = offset.std_s;
  const core::ImuNoise noise = pipeline.imuNoise();
  for (int a = 0; a < 3; ++a) {
    stats.imu_gyro_noise_rad_s[a] = noise.gyro[a];
    stats.imu_accel_noise_m_s2[a] = noise.accel[a];
  }
  const std::string& dir = options.output_dir;
  tum->commit();
  tum.reset();
  writePcd(dir + "/map.pcd", pipeline.mapPoints());
  if (backend_run) {  // trajectory_corrected.tum, map_global.pcd, loops.csv
    backend_run->finish(stats.backend);
    stats.backend_enabled = true;
    backend_run.reset();
  }
  stats.peak_rss_mb = peakRssMb();  // after the map copy written to map.pcd
  writeTextFile(dir + "/stats.json", statsToJson(stats));
}

RunnerStats OfflineRunner::run() {
  Impl& s = *impl_;
  s.stats = RunnerStats{};
  rosbag::Bag bag;
  try {
    bag.open(s.options.bag_path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot open bag '" + s.options.bag_path + "': " + e.what());
  }
  s.checkTopics(bag);
  if (s.input.extrinsic.from_tf) s.extrinsicFromBag(bag);
  makeDirectories(s.options.output_dir);
  s.tum = std::make_unique<TumStreamWriter>(s.options.output_dir + "/trajectory.tum");
  s.backend_run.reset();
  if (s.backend.enable) s.backend_run = makeRunnerBackend(s.backend, s.options.output_dir);
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = cpuSeconds();
  core::Pipeline pipeline(s.pipeline_config);
  CloudAdapter cloud(s.input.cloud, s.pipeline_config.lidar.min_range_m,
                     s.pipeline_config.lidar.max_range_m);
  ImuAdapter imu(s.input.imu_input);
  ClockChecker clock(s.input.clock_mismatch_s, s.input.imu_topic, s.input.lidar_topic);
  std::vector<std::string> topics = {s.input.imu_topic, s.input.lidar_topic};
  if (s.gpsOn()) topics.push_back(s.node.gps_topic);
  rosbag::View view(bag, rosbag::TopicQuery(topics));
  s.stats.duration_s = (view.getEndTime() - view.getBeginTime()).toSec();
  for (const rosbag::MessageInstance& m : view) {
    if (s.gpsOn() && m.getTopic() == s.node.gps_topic) {
      s.onGps(m);  // nothing new for the pipeline
      continue;
    }
    const bool is_imu = m.getTopic() == s.input.imu_topic;
    try {
      if (is_imu) {
        s.onImu(m, imu, clock, pipeline);
      } else {
        s.onCloud(m, cloud, clock, pipeline);
      }
    } catch (const std::exception& e) {  // a corrupt message: count it, keep going
      ++(is_imu ? s.stats.imu_refused : s.stats.scans_refused);
      s.note("cannot read a message on " + m.getTopic() + ": " + e.what());
    }
    s.collect(pipeline.process());
  }
  s.collect(pipeline.flush());
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - wall_start;
  s.finish(pipeline, wall.count(), cpuSeconds() - cpu_start);
  return s.stats;
}

}  // namespace pointwise_lio::ros1
