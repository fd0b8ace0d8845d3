// Odometry drift on a simulated recording: the Pipeline (shipped config of a setup + the
// recording's parameters, as the runner builds it) on sim::simulate(), scored against the exact
// ground truth. Prints the unaligned end-point error, the error where the trajectory comes back
// to its start (loops), the worst unaligned error and the ATE. Usage (key=value, any order):
//   bench_loop_drift_sim scene=park trajectory=long_loop lidar=velodyne_vlp16 duration=180
//                        seed=1 setup=velodyne_vlp16 [gyro_noise=.. accel_noise=..
//                        gyro_bias_walk=.. accel_bias_walk=.. columns=.. backend=1]
// backend=1 (when built with the back-end): also the back-end's corrected trajectory
// (threaded = false), the loops accepted and the unaligned errors of both every 15 s.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>

#ifdef PWLIO_HAVE_BACKEND
#include "pointwise_lio/backend/backend.hpp"
#endif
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
  // IMU keys edit the recording's IMU preset; the noise keys are per-sample stds at the rate.
  sim::ImuErrorModel imu = sim::resolveImuModel(sc);
  bool edited = false;
  auto number = [&](const char* key, double& field, double scale = 1.0) {
    if (a.count(key)) field = std::stod(a.at(key)) * scale, edited = true;
  };
  const double per_sample = 1.0 / std::sqrt(sc.imu_rate_hz);
  number("gyro_noise", imu.gyro_noise_density, per_sample);
  number("accel_noise", imu.accel_noise_density, per_sample);
  number("gyro_bias_walk", imu.gyro_bias_walk);
  number("accel_bias_walk", imu.accel_bias_walk);
  number("gyro_bias_initial", imu.gyro_bias_initial);
  number("accel_bias_initial", imu.accel_bias_initial);
  if (edited) sc.imu_model = imu;
  if (a.count("columns")) sc.lidar_columns = std::stoi(a.at("columns"));
  return sc;
}

void printSeries(const std::vector<std::pair<double, double>>& odometry,
                 const std::vector<std::pair<double, double>>& corrected) {
  if (odometry.empty()) return;
  const double t0 = odometry.front().first;
  double next = 0.0;
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    if (odometry[i].first - t0 < next && i + 1 < odometry.size()) continue;
    std::printf("  t %6.1f s: odometry %.3f m, corrected %.3f m\n", odometry[i].first - t0,
                odometry[i].second, i < corrected.size() ? corrected[i].second : 0.0);
    next += 15.0;
  }
}

/// The unaligned error vector (truth - estimate) in the estimator's world every 15 s, and the
/// estimate's roll/pitch error (deg): a tilted or turned world shows as an error that grows
/// with the distance from the start.
void printComponents(const sim::Recording& rec,
                     const std::vector<pointwise_lio::core::Odometry>& odometry) {
  if (odometry.empty()) return;
  const sim::GroundTruthPose g0 = pr::groundTruthAt(rec.ground_truth, odometry.front().t);
  const Eigen::Matrix3d R0 = g0.q_world_imu.toRotationMatrix();
  const Eigen::Matrix3d Ryaw =
      Eigen::AngleAxisd(-std::atan2(R0(1, 0), R0(0, 0)), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  double next = 0.0;
  for (const auto& o : odometry) {
    if (o.t - odometry.front().t < next) continue;
    next += 15.0;
    const sim::GroundTruthPose g = pr::groundTruthAt(rec.ground_truth, o.t);
    const Eigen::Vector3d p_gt = Ryaw * (g.p_world_imu - g0.p_world_imu);
    const Eigen::Matrix3d R_gt = Ryaw * g.q_world_imu.toRotationMatrix();
    const Eigen::Vector3d rot =
        pointwise_lio::core::so3::Log(R_gt * o.q_world_imu.toRotationMatrix().transpose());
    const Eigen::Vector3d e = p_gt - o.p_world_imu;
    std::printf(
        "  t %6.1f s: |p| %.0f m, error x %+.3f y %+.3f z %+.3f m, rotation error "
        "(world) %+.3f %+.3f %+.3f deg\n",
        o.t - odometry.front().t, p_gt.norm(), e.x(), e.y(), e.z(), rot.x() * 57.2958,
        rot.y() * 57.2958, rot.z() * 57.2958);
  }
}

#ifdef PWLIO_HAVE_BACKEND
/// The odometry corrected by the back-end at the end of the run.
std::vector<pointwise_lio::core::Odometry> corrected(
    const pointwise_lio::backend::Backend& be, std::vector<pointwise_lio::core::Odometry> odom) {
  for (auto& o : odom) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = o.q_world_imu.toRotationMatrix();
    T.translation() = o.p_world_imu;
    const Eigen::Isometry3d T_map_imu = be.correct(o.t, T);
    o.q_world_imu = Eigen::Quaterniond(T_map_imu.linear());
    o.p_world_imu = T_map_imu.translation();
  }
  return odom;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto args = parseArgs(argc, argv);
    const bool with_backend = args.count("backend") && args.at("backend") == "1";
#ifdef PWLIO_HAVE_BACKEND
    pointwise_lio::backend::BackendConfig backend_config;
    backend_config.enable = true;
    backend_config.threaded = false;
    pointwise_lio::backend::Backend be(backend_config);
#else
    if (with_backend) throw std::invalid_argument("backend=1: built without the back-end");
#endif
    const pr::StreamedRun run = pr::runPipelineStreamed(
        simConfig(args),
        [&](const sim::Recording& rec) { return pr::setupConfig(args.at("setup"), rec); },
        [&](const pointwise_lio::core::ProcessOutput& out) {
#ifdef PWLIO_HAVE_BACKEND
          if (with_backend) be.add(out);
#endif
          (void)out;
        });
    const sim::Recording& rec = run.recording;
    const pr::RunScore& s = run.score;
    std::vector<std::pair<double, double>> errors;
    pr::RunScore unused;
    pr::scoreTrajectory(rec.ground_truth, run.odometry, unused, &errors);
    const pr::LoopFigures loop = pr::loopFigures(rec, errors, run.odometry);
    std::printf(
        "%s %s %s %.0f s seed %s: path %.0f m, end-point error %.3f m, at the return "
        "to the start %.3f m (t %.0f s), worst unaligned %.3f m, revisit %.3f m, ATE %.3f m, %zu "
        "scans, "
        "%.0f fused/scan, %.2f cpu ms/scan\n",
        args.at("scene").c_str(), args.at("trajectory").c_str(), args.at("lidar").c_str(),
        rec.config.duration_s, args.at("seed").c_str(), loop.path_length_m, s.final_error_m,
        loop.return_error_m, loop.return_time_s, loop.worst_error_m, loop.revisit_error_m, s.ate_m,
        s.scans, double(s.points_fused) / std::max<std::size_t>(1, s.scans), s.cpu_ms_per_scan);
    std::vector<std::pair<double, double>> corrected_errors;
#ifdef PWLIO_HAVE_BACKEND
    if (with_backend) {
      pr::RunScore c;
      const auto corrected_odometry = corrected(be, run.odometry);
      pr::scoreTrajectory(rec.ground_truth, corrected_odometry, c, &corrected_errors);
      const pr::LoopFigures cl = pr::loopFigures(rec, corrected_errors, corrected_odometry);
      const auto stats = be.stats();
      std::printf(
          "back-end: corrected end-point error %.3f m, at the return %.3f m, worst %.3f "
          "m, ATE %.3f m; %zu keyframes, %zu loops accepted, %zu optimisations\n",
          c.final_error_m, cl.return_error_m, cl.worst_error_m, c.ate_m, stats.keyframes,
          stats.loops_accepted, stats.optimizations);
      for (const auto& loop : be.loops()) {
        std::printf("  loop %d -> %d (%s) fitness %.3f overlap %.2f\n", loop.query_id,
                    loop.match_id, loop.source.c_str(), loop.fitness_rmse_m, loop.overlap);
      }
    }
#endif
    printSeries(errors, corrected_errors);
    if (args.count("components")) printComponents(rec, run.odometry);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_loop_drift_sim: %s\n", e.what());
    return 1;
  }
}
