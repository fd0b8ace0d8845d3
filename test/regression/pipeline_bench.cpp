// Whole-pipeline benchmark on simulated runs: thread-CPU ms per scan (mean, 95th percentile),
// CPU seconds per second of data, real-time factor and ATE. Usage:
//   bench_pipeline_sim [duration_s]   (default 60)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim_run.hpp"

namespace pr = pointwise_lio::regression;
namespace sim = pointwise_lio::sim;

namespace {

struct Case {
  const char* name;
  const char* scene;
  const char* trajectory;
  const char* lidar;
  int columns;
};

void runCase(const Case& c, double duration_s) {
  sim::SimConfig sc;
  sc.scene = c.scene;
  sc.trajectory = c.trajectory;
  sc.lidar = c.lidar;
  sc.lidar_columns = c.columns;
  sc.duration_s = duration_s;
  const sim::Recording rec = sim::simulate(sc);
  std::vector<double> cpu_ms;
  const pr::RunScore s = pr::runPipeline(rec, pr::configFor(rec), nullptr, &cpu_ms);
  std::sort(cpu_ms.begin(), cpu_ms.end());
  const double p95 = cpu_ms.empty() ? 0.0 : cpu_ms[cpu_ms.size() * 95 / 100];
  std::printf("%-22s %6.1f s  scans %4zu  fused/scan %6.0f  cpu ms/scan mean %6.2f p95 %6.2f  "
              "CPU-s/s %5.3f  RT x%5.1f  ATE %7.4f m  max %7.4f m\n",
              c.name, duration_s, s.scans, double(s.points_fused) / std::max<std::size_t>(1, s.scans),
              s.cpu_ms_per_scan, p95, s.cpu_s_total / duration_s, duration_s / s.cpu_s_total,
              s.ate_m, s.max_error_m);
}

}  // namespace

int main(int argc, char** argv) {
  const double duration_s = argc > 1 ? std::atof(argv[1]) : 60.0;
  const Case cases[] = {
      {"handheld os1-64x512", "campus", "handheld", "ouster_os1_64", 512},
      {"legged vlp16", "warehouse", "legged", "velodyne_vlp16", 0},
      {"drone avia", "campus", "drone", "livox_avia", 0},
      {"aggressive avia", "campus", "aggressive", "livox_avia", 0},
  };
  std::printf("bench_pipeline_sim: Pipeline on sim::simulate() runs, thread CPU time\n");
  for (const Case& c : cases) runCase(c, duration_s);
  return 0;
}
