#include "baseline.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

namespace pointwise_lio::regression {
namespace {

using Getter = std::function<double(const SeedResult&)>;

const std::map<std::string, Getter>& getters() {
  static const std::map<std::string, Getter> table = {
      {"ate_m", [](const SeedResult& s) { return s.trajectory.ate_m; }},
      {"end_drift_m", [](const SeedResult& s) { return s.trajectory.end_drift_m; }},
      {"rotation_deg", [](const SeedResult& s) { return s.trajectory.rotation_deg; }},
      {"max_error_m", [](const SeedResult& s) { return s.trajectory.max_error_m; }},
      {"poses", [](const SeedResult& s) { return double(s.stats.odometry); }},
      {"scans", [](const SeedResult& s) { return double(s.stats.scans); }},
      {"scans_refused", [](const SeedResult& s) { return double(s.stats.scans_refused); }},
      {"points", [](const SeedResult& s) { return double(s.stats.points); }},
      {"points_fused", [](const SeedResult& s) { return double(s.stats.points_fused); }},
      {"imu_refused", [](const SeedResult& s) { return double(s.stats.imu_refused); }},
      {"saturated_gyro",
       [](const SeedResult& s) { return double(s.stats.saturated_gyro_channels); }},
      {"saturated_accel",
       [](const SeedResult& s) { return double(s.stats.saturated_accel_channels); }},
  };
  return table;
}

double meanOf(const std::vector<SeedResult>& seeds, const std::string& name) {
  double sum = 0.0;
  for (const SeedResult& s : seeds) sum += seedFigure(s, name);
  return sum / static_cast<double>(seeds.size());
}

/// measured +- margin of each figure of the section `kind` ("upper" or "lower").
void boundChecks(const YAML::Node& section, bool upper, const std::vector<SeedResult>& seeds,
                 CaseVerdict& verdict) {
  for (const auto& item : section) {
    Check check;
    check.figure = item.first.as<std::string>();
    check.rule = upper ? "<=" : ">=";
    check.measured = item.second["measured"].as<double>();
    const double margin = item.second["margin"].as<double>();
    check.limit = upper ? check.measured + margin : check.measured - margin;
    check.value = meanOf(seeds, check.figure);
    check.ok = upper ? check.value <= check.limit : check.value >= check.limit;
    verdict.checks.push_back(check);
  }
}

void exactChecks(const YAML::Node& section, const std::vector<SeedResult>& seeds,
                 CaseVerdict& verdict) {
  for (const auto& item : section) {
    Check check;
    check.figure = item.first.as<std::string>();
    check.rule = "==";
    check.ok = true;
    std::ostringstream detail;
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      const double want = item.second[i].as<double>();
      const double got = seedFigure(seeds[i], check.figure);
      check.value += got;
      check.limit += want;
      if (got != want) {
        check.ok = false;
        detail << " seed " << seeds[i].seed << ": " << got << " (baseline " << want << ")";
      }
    }
    check.measured = check.limit;
    check.figure += " (sum)";  // of the seeds; the detail names the seeds that differ
    check.detail = detail.str();
    verdict.checks.push_back(check);
  }
}

YAML::Node loadCase(const std::string& path, const char* kind, const std::string& name) {
  const YAML::Node root = YAML::LoadFile(path);
  return root[kind] ? root[kind][name] : YAML::Node();
}

}  // namespace

std::string baselinePath() { return sourceDir() + "/test/regression/baseline.yaml"; }

double seedFigure(const SeedResult& s, const std::string& name) {
  const auto it = getters().find(name);
  if (it == getters().end()) {
    throw std::runtime_error("baseline names an unknown figure '" + name + "'");
  }
  return it->second(s);
}

CaseVerdict compareSimulated(const std::string& baseline_path, const SimulatedCase& c,
                             const std::vector<SeedResult>& seeds) {
  CaseVerdict verdict;
  const YAML::Node base = loadCase(baseline_path, "simulated", c.name);
  if (!base) return verdict;
  verdict.has_baseline = true;
  const std::vector<int> base_seeds = base["seeds"].as<std::vector<int>>();
  if (base_seeds != c.seeds) {
    verdict.problem = "the baseline was measured on other seeds than bag_cases.yaml lists";
    return verdict;
  }
  boundChecks(base["upper"], true, seeds, verdict);
  boundChecks(base["lower"], false, seeds, verdict);
  exactChecks(base["exact"], seeds, verdict);
  return verdict;
}

CaseVerdict compareReal(const std::string& baseline_path, const RealCase& c,
                        const ros1::RunnerStats& stats) {
  CaseVerdict verdict;
  const YAML::Node base = loadCase(baseline_path, "real", c.name);
  if (!base) return verdict;
  verdict.has_baseline = true;
  const std::map<std::string, double> got = {
      {"scans", double(stats.scans)},       {"scans_refused", double(stats.scans_refused)},
      {"points", double(stats.points)},     {"imu_samples", double(stats.imu_samples)},
      {"imu_refused", double(stats.imu_refused)}};
  for (const auto& item : base["exact"]) {
    Check check;
    check.figure = item.first.as<std::string>();
    check.rule = "==";
    const auto it = got.find(check.figure);
    if (it == got.end()) throw std::runtime_error("unknown real-clip figure " + check.figure);
    check.value = it->second;
    check.limit = check.measured = item.second.as<double>();
    check.ok = check.value == check.limit;
    verdict.checks.push_back(check);
  }
  Check times;
  times.figure = "point_times";
  times.rule = "==";
  times.ok = stats.cloud_decision == base["point_times"].as<std::string>();
  if (!times.ok) {
    times.detail = " '" + stats.cloud_decision + "' (baseline '" +
                   base["point_times"].as<std::string>() + "')";
  }
  verdict.checks.push_back(times);
  return verdict;
}

std::string formatChecks(const std::string& name, const CaseVerdict& verdict) {
  std::ostringstream out;
  char line[256];
  for (const Check& c : verdict.checks) {
    std::snprintf(line, sizeof line, "[bag regression] %-28s %-16s %12.6g %s %-12.6g (baseline %.6g) %s",
                  name.c_str(), c.figure.c_str(), c.value, c.rule.c_str(), c.limit, c.measured,
                  c.ok ? "ok" : "FAILED");
    out << line << c.detail << "\n";
  }
  return out.str();
}

}  // namespace pointwise_lio::regression
