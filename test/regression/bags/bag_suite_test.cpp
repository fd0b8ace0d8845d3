// Bag regression suite: every case of test/regression/bag_cases.yaml replayed through the offline
// runner's library (bag -> message adapters -> pipeline -> outputs) and compared with the
// committed test/regression/baseline.yaml. Simulated cases: one .bag per seed written by the
// simulator (cached in the build tree), scored against their ground truth (ATE, end drift,
// rotation error), their counts checked exactly. Real clips: the Ouster recordings of the shared
// data folder, their counts and point-time layout checked exactly (a missing clip fails in CI).
// Each run writes its figures to <build>/regression_bags/results; `scripts/test
// --update-baseline` turns them into a new baseline.yaml and prints the difference.
#include <gtest/gtest.h>

#include <cstdio>
#include <iostream>

#include "baseline.hpp"
#include "real_data.hpp"

namespace pointwise_lio::regression {
namespace {

struct LoadedCases {
  BagCases cases;
  std::string error;
};

const LoadedCases& loaded() {
  static const LoadedCases result = [] {
    LoadedCases r;
    try {
      r.cases = loadBagCases(bagCasesPath());
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    return r;
  }();
  return result;
}

const char* kRebaseline =
    "; if the change is intended, run `scripts/test --update-baseline` and commit the new "
    "test/regression/baseline.yaml with the reason";

void printSeed(const SimulatedCase& c, const SeedResult& r) {
  const TrajectoryFigures& t = r.trajectory;
  std::printf("[figures] %s seed %d: ATE %.5f m, end drift %.5f m, rotation %.4f deg, max %.5f m "
              "over %.1f m; %zu poses, %zu scans (%zu refused), %zu points (%zu fused), "
              "saturated gyro %zu accel %zu; run %.1f s, cpu %.1f s\n  recording %s\n",
              c.name.c_str(), r.seed, t.ate_m, t.end_drift_m, t.rotation_deg, t.max_error_m,
              t.path_length_m, r.stats.odometry, r.stats.scans, r.stats.scans_refused,
              r.stats.points, r.stats.points_fused, r.stats.saturated_gyro_channels,
              r.stats.saturated_accel_channels, r.wall_s, r.stats.cpu_seconds,
              r.recording.c_str());
}

void expectVerdict(const std::string& name, const CaseVerdict& verdict) {
  ASSERT_TRUE(verdict.has_baseline)
      << "no baseline for case " << name << " in " << baselinePath()
      << ": run `scripts/test --update-baseline` and commit it";
  ASSERT_TRUE(verdict.problem.empty()) << name << ": " << verdict.problem << kRebaseline;
  std::cout << formatChecks(name, verdict) << std::flush;
  for (const Check& check : verdict.checks) {
    EXPECT_TRUE(check.ok) << name << " " << check.figure << ": " << check.value << " "
                          << check.rule << " " << check.limit << " does not hold (baseline "
                          << check.measured << ")" << check.detail << kRebaseline;
  }
}

TEST(BagCases, FileLoads) { EXPECT_TRUE(loaded().error.empty()) << loaded().error; }

class SimulatedBag : public ::testing::TestWithParam<SimulatedCase> {};

TEST_P(SimulatedBag, MatchesBaseline) {
  const SimulatedCase& c = GetParam();
  const RecordingCache cache = RecordingCache::forThisBuild();
  if (!c.requires_option.empty() && !cache.simulateHas(c.requires_option)) {
    GTEST_SKIP() << c.name << ": simulate has no " << c.requires_option
                 << " option yet, so this message layout is not simulated (" << c.about << ")";
  }
  for (const std::string& extra : experimentOverrides()) {
    std::printf("[bag regression] experiment override (PWLIO_BAG_SET): %s\n", extra.c_str());
  }
  std::vector<SeedResult> seeds;
  for (const int seed : c.seeds) {
    seeds.push_back(runSimulatedSeed(c, seed, cache, runsDir()));
    printSeed(c, seeds.back());
  }
  writeSimulatedResults(resultsDir(), c, seeds);
  expectVerdict(c.name, compareSimulated(baselinePath(), c, seeds));
}

class RealClip : public ::testing::TestWithParam<RealCase> {};

TEST_P(RealClip, MatchesBaseline) {
  const RealCase& c = GetParam();
  PWLIO_REQUIRE_REAL_CLIP(clip, c.clip);
  const ros1::RunnerStats stats = runRealClip(c, clip, runsDir());
  std::printf("[figures] %s: %zu scans (%zu refused), %zu points, %zu IMU samples (%zu refused); "
              "point times: %s\n",
              c.name.c_str(), stats.scans, stats.scans_refused, stats.points, stats.imu_samples,
              stats.imu_refused, stats.cloud_decision.c_str());
  writeRealResults(resultsDir(), c, stats);
  expectVerdict(c.name, compareReal(baselinePath(), c, stats));
}

}  // namespace

// How gtest prints a case (instead of its bytes), found by argument-dependent lookup.
void PrintTo(const SimulatedCase& c, std::ostream* os) { *os << c.name; }
void PrintTo(const RealCase& c, std::ostream* os) { *os << c.name; }

namespace {

std::string caseName(const ::testing::TestParamInfo<SimulatedCase>& info) {
  return info.param.name;
}
std::string realName(const ::testing::TestParamInfo<RealCase>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Cases, SimulatedBag, ::testing::ValuesIn(loaded().cases.simulated),
                         caseName);
INSTANTIATE_TEST_SUITE_P(Cases, RealClip, ::testing::ValuesIn(loaded().cases.real), realName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SimulatedBag);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RealClip);

}  // namespace
}  // namespace pointwise_lio::regression
