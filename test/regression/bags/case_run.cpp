#include "case_run.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace pointwise_lio::regression {
namespace fs = std::filesystem;

const std::vector<std::string>& userKnownKeys() {
  static const std::vector<std::string> keys = {
      "imu_topic", "lidar_topic",
      "imu/accel_unit", "imu/gyro_range", "imu/accel_range",
      "lidar/extrinsic_translation", "lidar/extrinsic_rotation",
      "lidar/min_range", "lidar/max_range",
      "cloud/*",
      "backend/gps/lever_arm"};
  return keys;
}

namespace {

/// Copies `key` ("a/b/c", or "a/*" for a whole section) from `from` into `to`.
bool copyKey(const YAML::Node& from, YAML::Node to, const std::string& key) {
  const std::size_t slash = key.find('/');
  const std::string head = key.substr(0, slash);
  const YAML::Node item = from[head];
  if (!item) return false;
  if (slash == std::string::npos || key.substr(slash + 1) == "*") {
    to[head] = YAML::Clone(item);
    return true;
  }
  if (!item.IsMap()) return false;
  YAML::Node child = to[head] ? to[head] : YAML::Node(YAML::NodeType::Map);
  const bool copied = copyKey(item, child, key.substr(slash + 1));
  if (copied) to[head] = child;
  return copied;
}

std::string getenvOr(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value && *value ? value : fallback;
}

ros1::RunnerStats runBag(const std::string& bag, const std::vector<std::string>& configs,
                         const std::vector<std::string>& overrides, const std::string& out) {
  fs::remove_all(out);
  fs::create_directories(out);
  ros1::RunnerOptions options;
  options.bag_path = bag;
  options.config_files = configs;
  options.overrides = overrides;
  options.output_dir = out;
  options.quiet = true;
  return ros1::OfflineRunner(options).run();
}

}  // namespace

std::vector<std::string> writeUserConfig(const std::string& recording_yaml,
                                         const std::string& out_path) {
  const YAML::Node recording = YAML::LoadFile(recording_yaml);
  YAML::Node user(YAML::NodeType::Map);
  std::vector<std::string> copied;
  for (const std::string& key : userKnownKeys()) {
    if (copyKey(recording, user, key)) copied.push_back(key);
  }
  std::ofstream out(out_path);
  out << "# What a user of this setup knows (test/regression/bags/case_run.cpp), from\n# "
      << recording_yaml << "\n"
      << user << "\n";
  if (!out) throw std::runtime_error("cannot write " + out_path);
  return copied;
}

std::string resultsDir() {
  return getenvOr("PWLIO_BAG_RESULTS", std::string(PWLIO_BAG_CACHE_DIR) + "/results");
}

std::string runsDir() { return std::string(PWLIO_BAG_CACHE_DIR) + "/runs"; }

std::vector<std::string> experimentOverrides() {
  std::vector<std::string> out;
  const std::string text = getenvOr("PWLIO_BAG_SET", "");
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = std::min(text.find(';', begin), text.size());
    if (end > begin) out.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

SeedResult runSimulatedSeed(const SimulatedCase& c, int seed, const RecordingCache& cache,
                            const std::string& runs_dir) {
  SeedResult r;
  r.seed = seed;
  r.recording = cache.recording(c, seed);
  r.output = runs_dir + "/" + c.name + "_s" + std::to_string(seed);
  fs::create_directories(runs_dir);
  const std::string user = runs_dir + "/" + c.name + "_s" + std::to_string(seed) + ".user.yaml";
  writeUserConfig(r.recording + "/pointwise_lio.yaml", user);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> overrides = c.set;
  for (const std::string& extra : experimentOverrides()) overrides.push_back(extra);
  r.stats = runBag(r.recording + "/data.bag", {setupConfigPath(c.setup), user}, overrides,
                   r.output);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.trajectory = scoreAgainstTruth(readTumFile(r.recording + "/ground_truth.tum"),
                                   readTumFile(r.output + "/trajectory.tum"));
  return r;
}

ros1::RunnerStats runRealClip(const RealCase& c, const std::string& clip_path,
                              const std::string& runs_dir) {
  return runBag(clip_path, {setupConfigPath(c.setup)}, c.set, runs_dir + "/" + c.name);
}

void writeSimulatedResults(const std::string& dir, const SimulatedCase& c,
                           const std::vector<SeedResult>& seeds) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << "simulated";
  out << YAML::Key << "case" << YAML::Value << c.name;
  out << YAML::Key << "setup" << YAML::Value << c.setup;
  if (!experimentOverrides().empty()) {  // never a baseline (regression_baseline.py refuses it)
    out << YAML::Key << "experiment" << YAML::Value << YAML::Flow << experimentOverrides();
  }
  out << YAML::Key << "seeds" << YAML::Value << YAML::BeginSeq;
  for (const SeedResult& s : seeds) {
    const TrajectoryFigures& t = s.trajectory;
    out << YAML::BeginMap;
    out << YAML::Key << "seed" << YAML::Value << s.seed;
    out << YAML::Key << "ate_m" << YAML::Value << t.ate_m;
    out << YAML::Key << "end_drift_m" << YAML::Value << t.end_drift_m;
    out << YAML::Key << "rotation_deg" << YAML::Value << t.rotation_deg;
    out << YAML::Key << "max_error_m" << YAML::Value << t.max_error_m;
    out << YAML::Key << "path_length_m" << YAML::Value << t.path_length_m;
    out << YAML::Key << "poses" << YAML::Value << s.stats.odometry;
    out << YAML::Key << "scans" << YAML::Value << s.stats.scans;
    out << YAML::Key << "scans_refused" << YAML::Value << s.stats.scans_refused;
    out << YAML::Key << "points" << YAML::Value << s.stats.points;
    out << YAML::Key << "points_fused" << YAML::Value << s.stats.points_fused;
    out << YAML::Key << "imu_refused" << YAML::Value << s.stats.imu_refused;
    out << YAML::Key << "saturated_gyro" << YAML::Value << s.stats.saturated_gyro_channels;
    out << YAML::Key << "saturated_accel" << YAML::Value << s.stats.saturated_accel_channels;
    out << YAML::Key << "cpu_s" << YAML::Value << s.stats.cpu_seconds;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  fs::create_directories(dir);
  std::ofstream(dir + "/" + c.name + ".yaml") << out.c_str() << "\n";
}

void writeRealResults(const std::string& dir, const RealCase& c, const ros1::RunnerStats& s) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << "real";
  out << YAML::Key << "case" << YAML::Value << c.name;
  out << YAML::Key << "scans" << YAML::Value << s.scans;
  out << YAML::Key << "scans_refused" << YAML::Value << s.scans_refused;
  out << YAML::Key << "points" << YAML::Value << s.points;
  out << YAML::Key << "imu_samples" << YAML::Value << s.imu_samples;
  out << YAML::Key << "imu_refused" << YAML::Value << s.imu_refused;
  out << YAML::Key << "point_times" << YAML::Value << YAML::DoubleQuoted << s.cloud_decision;
  out << YAML::EndMap;
  fs::create_directories(dir);
  std::ofstream(dir + "/" + c.name + ".yaml") << out.c_str() << "\n";
}

}  // namespace pointwise_lio::regression
