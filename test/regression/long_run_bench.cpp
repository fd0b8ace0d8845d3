// Long run without ROS or a bag: the simulator streams a recording (simulateStream, nothing
// stored) straight into the Pipeline with the shipped setup's config, and every `every_s` of
// data this prints the live map size, the process VmRSS / VmHWM and the CPU time, so that
// memory and map size can be read over a 30-minute run. Not a test (it prints figures).
//   bench_long_run_sim [duration_s=1800] [every_s=60] [setup=spot_vlp16_vectornav]
//                      [scene=warehouse] [trajectory=legged] [lidar=velodyne_vlp16]
#include <ctime>
#include <deque>
#include <fstream>
#include <string>

#include "setup_config.hpp"
#include "sim_run.hpp"

namespace pr = pointwise_lio::regression;
namespace sim = pointwise_lio::sim;
namespace core = pointwise_lio::core;

namespace {

double statusMb(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(line.find(':') + 1)) / 1024.0;
  }
  return 0.0;
}

double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

int main(int argc, char** argv) {
  sim::SimConfig sc;
  sc.duration_s = argc > 1 ? std::atof(argv[1]) : 1800.0;
  const double every_s = argc > 2 ? std::atof(argv[2]) : 60.0;
  const std::string setup = argc > 3 ? argv[3] : "spot_vlp16_vectornav";
  sc.scene = argc > 4 ? argv[4] : "warehouse";
  sc.trajectory = argc > 5 ? argv[5] : "legged";
  sc.lidar = argc > 6 ? argv[6] : "velodyne_vlp16";
  // The config needs the recording's header only (extrinsic, ranges, noise): a short run of the
  // same options has the same header.
  sim::SimConfig head_config = sc;
  head_config.duration_s = std::min(sc.duration_s, 2.0);
  head_config.lidar_enabled = false;
  core::Pipeline pipeline(pr::setupConfig(setup, sim::simulate(head_config)));

  std::deque<core::Scan> waiting;  // scans whose sweep is not yet covered by IMU data
  std::size_t map_size = 0, scans = 0, fused = 0;
  double next_report = every_s;
  std::printf("bench_long_run_sim: %s/%s/%s, %s, %.0f s\n%8s %8s %10s %9s %9s %8s\n",
              sc.scene.c_str(), sc.trajectory.c_str(), sc.lidar.c_str(), setup.c_str(),
              sc.duration_s, "data_s", "scans", "map_pts", "rss_mb", "hwm_mb", "cpu_s");
  auto collect = [&](const core::ProcessOutput& out) {
    for (const core::ScanReport& s : out.scans) {
      map_size = s.map_size;
      fused += s.points_fused;
      ++scans;
    }
  };
  sim::RecordingStream stream;
  stream.on_imu = [&](const sim::GroundTruthPose& truth, const core::ImuSample* sample) {
    if (!sample) return;
    pipeline.addImu(*sample);
    while (!waiting.empty() && waiting.front().points.back().t <= sample->t) {
      pipeline.addScan(waiting.front());
      waiting.pop_front();
    }
    collect(pipeline.process());
    const double data_s = truth.t - sc.start_time_s;
    if (data_s + 1e-9 >= next_report) {
      std::printf("%8.0f %8zu %10zu %9.1f %9.1f %8.1f\n", data_s, scans, map_size,
                  statusMb("VmRSS:"), statusMb("VmHWM:"), cpuSeconds());
      std::fflush(stdout);
      next_report += every_s;
    }
  };
  stream.on_scan = [&](const core::Scan& scan, const sim::ScanChannels&) {
    if (!scan.points.empty()) waiting.push_back(scan);
  };
  sim::simulateStream(sc, stream);
  for (const core::Scan& scan : waiting) pipeline.addScan(scan);
  collect(pipeline.flush());
  std::printf("end: %zu scans, %.0f fused points per scan, map %zu points, VmHWM %.1f MB\n",
              scans, double(fused) / std::max<std::size_t>(1, scans), map_size,
              statusMb("VmHWM:"));
  return 0;
}
