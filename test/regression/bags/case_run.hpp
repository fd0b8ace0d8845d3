// One run of a bag regression case through the offline runner's library, the path a user's
// `run_bag` takes: bag -> message adapters -> core::Pipeline -> trajectory.tum, map.pcd,
// stats.json. The estimator gets config/<setup>.yaml plus what a user of that setup knows
// (userConfig below); the ground truth only scores the output.
#pragma once

#include <string>
#include <vector>

#include "bag_cases.hpp"
#include "pointwise_lio/ros/offline_runner.hpp"
#include "recording_cache.hpp"
#include "trajectory_score.hpp"

namespace pointwise_lio::regression {

/// The keys of a recording's pointwise_lio.yaml that a user of the real sensor knows without
/// the truth: topics, the accelerometer unit and the measurement ranges of the datasheet, the
/// nominal LiDAR mount, the LiDAR's range limits and the driver's message layout (cloud/*),
/// a GPS antenna's lever arm. Left out: IMU noise and bias walks, gravity, the LiDAR clock
/// offset (what the simulator drew, which a user does not know).
const std::vector<std::string>& userKnownKeys();

/// Writes `out_path` with the userKnownKeys() of `recording_yaml`; returns their names.
std::vector<std::string> writeUserConfig(const std::string& recording_yaml,
                                         const std::string& out_path);

struct SeedResult {
  int seed = 0;
  std::string recording;         ///< the cached recording folder
  std::string output;            ///< the runner's output folder
  TrajectoryFigures trajectory;  ///< against ground_truth.tum
  ros1::RunnerStats stats;       ///< the runner's counters
  double wall_s = 0.0;           ///< run time (simulation not included)
};

/// Overrides for experiments, from PWLIO_BAG_SET="name=value;name=value" (e.g. to see which
/// cases a wrong default fails: PWLIO_BAG_SET="map/voxel_size=0.6"); applied after the case's.
std::vector<std::string> experimentOverrides();

/// Runs seed `seed` of `c` (the recording simulated first when not cached), with the case's and
/// the experiment's overrides. Throws when the recording, the run or the scoring fails.
SeedResult runSimulatedSeed(const SimulatedCase& c, int seed, const RecordingCache& cache,
                            const std::string& runs_dir);

/// Runs a real clip with config/<setup>.yaml and the case's overrides.
ros1::RunnerStats runRealClip(const RealCase& c, const std::string& clip_path,
                              const std::string& runs_dir);

/// Results folder: $PWLIO_BAG_RESULTS, else <build>/regression_bags/results. The runs' outputs
/// go next to it (<build>/regression_bags/runs).
std::string resultsDir();
std::string runsDir();

/// Writes <dir>/<case>.yaml with every seed's figures (read by scripts/regression_baseline.py).
void writeSimulatedResults(const std::string& dir, const SimulatedCase& c,
                           const std::vector<SeedResult>& seeds);
void writeRealResults(const std::string& dir, const RealCase& c, const ros1::RunnerStats& stats);

}  // namespace pointwise_lio::regression
