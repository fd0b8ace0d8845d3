// Odometry drift on a simulated recording: the Pipeline (shipped config of a setup + the
// recording's parameters, as the runner builds it) on sim::simulate(), scored against the exact
// ground truth. Prints the unaligned end-point error, the error where the trajectory comes back
// to its start (loops), the worst unaligned error and the ATE. Usage (key=value, any order):
//   bench_loop_drift_sim scene=park trajectory=long_loop lidar=velodyne_vlp16 duration=180
//                        seed=1 setup=velodyne_vlp16 [gyro_noise=.. accel_noise=..
//                        gyro_bias_walk=.. accel_bias_walk=.. columns=..]
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>

#include "setup_config.hpp"
#include "stream_run.hpp"

namespace pr = pointwise_lio::regression;
namespace sim = pointwise_lio::sim;

namespace {

std::map<std::string, std::string> parseArgs(int argc, char** argv) {
  std::map<std::string, std::string> args = {{"scene", "park"},
                                             {"trajectory", "long_loop"},
                                             {"lidar", "velodyne_vlp16"},
                                             {"duration", "180"},
                                             {"seed", "1"},
                                             {"setup", "velodyne_vlp16"}};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("expected key=value: " + a);
    args[a.substr(0, eq)] = a.substr(eq + 1);
  }
  return args;
}

sim::SimConfig simConfig(const std::map<std::string, std::string>& a) {
  sim::SimConfig sc;
  sc.scene = a.at("scene");
  sc.trajectory = a.at("trajectory");
  sc.lidar = a.at("lidar");
  sc.duration_s = std::stod(a.at("duration"));
  sc.seed = std::stoull(a.at("seed"));
  auto number = [&](const char* key, double& field) {
    if (a.count(key)) field = std::stod(a.at(key));
  };
  number("gyro_noise", sc.gyro_noise_rad_s);
  number("accel_noise", sc.accel_noise_m_s2);
  number("gyro_bias_walk", sc.gyro_bias_walk);
  number("accel_bias_walk", sc.accel_bias_walk);
  number("gyro_bias_initial", sc.gyro_bias_initial);
  number("accel_bias_initial", sc.accel_bias_initial);
  if (a.count("columns")) sc.lidar_columns = std::stoi(a.at("columns"));
  return sc;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto args = parseArgs(argc, argv);
    const pr::StreamedRun run = pr::runPipelineStreamed(
        simConfig(args),
        [&](const sim::Recording& rec) { return pr::setupConfig(args.at("setup"), rec); });
    const sim::Recording& rec = run.recording;
    const pr::RunScore& s = run.score;
    std::vector<std::pair<double, double>> errors;
    pr::RunScore unused;
    pr::scoreTrajectory(rec.ground_truth, run.odometry, unused, &errors);
    const pr::LoopFigures loop = pr::loopFigures(rec, errors);
    std::printf(
        "%s %s %s %.0f s seed %s: path %.0f m, end-point error %.3f m, at the return "
        "to the start %.3f m (t %.0f s), worst unaligned %.3f m, ATE %.3f m, %zu scans, "
        "%.0f fused/scan, %.2f cpu ms/scan\n",
        args.at("scene").c_str(), args.at("trajectory").c_str(), args.at("lidar").c_str(),
        rec.config.duration_s, args.at("seed").c_str(), loop.path_length_m, s.final_error_m,
        loop.return_error_m, loop.return_time_s, loop.worst_error_m, s.ate_m, s.scans,
        double(s.points_fused) / std::max<std::size_t>(1, s.scans), s.cpu_ms_per_scan);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_loop_drift_sim: %s\n", e.what());
    return 1;
  }
}
