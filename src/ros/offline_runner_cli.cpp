// run_bag command line, stats.json and the terminal summary.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/ros/offline_runner.hpp"
#include "pointwise_lio/ros/params.hpp"

namespace pointwise_lio::ros1 {
namespace {

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char code[8];
          std::snprintf(code, sizeof(code), "\\u%04x", c);
          out += code;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

}  // namespace

std::string runnerUsage() {
  return "usage: run_bag --bag FILE --config A.yaml [--config B.yaml ...] --output DIR\n"
         "               [--set name=value ...] [--quiet]\n"
         "       run_bag [--config A.yaml ...] [--set name=value ...] --print-params [markdown]\n"
         "  Runs pointwise_lio on a bag as fast as the CPU allows (no ROS master) and writes\n"
         "  DIR/trajectory.tum (IMU frame in the world frame), DIR/map.pcd, DIR/stats.json;\n"
         "  with --set backend/enable=true also DIR/trajectory_corrected.tum (map frame),\n"
         "  DIR/map_global.pcd and DIR/loops.csv (back-end run synchronously: deterministic).\n"
         "  Config files merge in order (later wins); --set overrides any parameter, e.g.\n"
         "  --set imu/gyro_range=20 --set lidar/extrinsic_translation=[0,0,0.1]\n"
         "  --print-params lists every resolved parameter (units, meaning, origin) and exits.\n";
}

RunnerOptions parseRunnerArgs(int argc, const char* const* argv) {
  RunnerOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value\n" + runnerUsage());
      return argv[++i];
    };
    if (arg == "--bag") {
      options.bag_path = value();
    } else if (arg == "--config") {
      options.config_files.push_back(value());
    } else if (arg == "--output") {
      options.output_dir = value();
    } else if (arg == "--set") {
      options.overrides.push_back(value());
    } else if (arg == "--quiet") {
      options.quiet = true;
    } else if (arg == "--print-params") {
      options.print_params = "text";
      if (i + 1 < argc && std::string(argv[i + 1]) == "markdown") options.print_params = argv[++i];
    } else if (arg == "-h" || arg == "--help") {
      throw std::invalid_argument(runnerUsage());
    } else {
      throw std::invalid_argument("unknown argument '" + arg + "'\n" + runnerUsage());
    }
  }
  if (!options.print_params.empty()) return options;
  if (options.bag_path.empty()) throw std::invalid_argument("--bag is required\n" + runnerUsage());
  if (options.output_dir.empty()) {
    throw std::invalid_argument("--output is required\n" + runnerUsage());
  }
  return options;
}

namespace {

// "  \"name\": [v, v, ...]" with printf `format` per value (non-finite values as null).
void writeSeries(std::ostringstream& out, const char* name, const std::vector<double>& values,
                 const char* format) {
  out << "  \"" << name << "\": [";
  char number_text[48];
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out << ", ";
    if (!std::isfinite(values[i])) {
      out << "null";
      continue;
    }
    std::snprintf(number_text, sizeof(number_text), format, values[i]);
    out << number_text;
  }
  out << "]";
}

// ",\n  \"backend\": {...}" (stats.json of a run with backend/enable: true).
void writeBackend(std::ostringstream& out, const RunnerBackendStats& b) {
  out << ",\n  \"backend\": {\"keyframes\": " << b.keyframes
      << ", \"keyframe_points\": " << b.keyframe_points << ", \"loops\": " << b.loops
      << ", \"loop_candidates\": " << b.loop_candidates
      << ", \"loop_icp_runs\": " << b.loop_icp_runs << ", \"optimizations\": " << b.optimizations
      << ", \"last_solve_ms\": " << number(b.last_solve_ms)
      << ", \"backend_ms\": " << number(b.backend_ms) << ", \"gps_messages\": " << b.gps_messages
      << ", \"gps_used\": " << b.gps_used << ", \"gps_rejected\": " << b.gps_rejected
      << ", \"gps_refused\": " << b.gps_refused << ", \"gps_no_fix\": " << b.gps_no_fix
      << ", \"resets\": " << b.resets << ", \"corrected_poses\": " << b.corrected_poses
      << ", \"max_correction_m\": " << number(b.max_correction_m) << "}";
}

}  // namespace

namespace {
std::string triple(const std::array<double, 3>& v) {
  return "[" + number(v[0]) + ", " + number(v[1]) + ", " + number(v[2]) + "]";
}
}  // namespace

std::string statsToJson(const RunnerStats& s) {
  std::ostringstream out;
  out << "{\n"
      << "  \"scans\": " << s.scans << ",\n"
      << "  \"scans_refused\": " << s.scans_refused << ",\n"
      << "  \"points\": " << s.points << ",\n"
      << "  \"points_fused\": " << s.points_fused << ",\n"
      << "  \"imu_samples\": " << s.imu_samples << ",\n"
      << "  \"imu_refused\": " << s.imu_refused << ",\n"
      << "  \"odometry\": " << s.odometry << ",\n"
      << "  \"saturated_gyro_channels\": " << s.saturated_gyro_channels << ",\n"
      << "  \"saturated_accel_channels\": " << s.saturated_accel_channels << ",\n"
      << "  \"cpu_seconds\": " << number(s.cpu_seconds) << ",\n"
      << "  \"wall_seconds\": " << number(s.wall_seconds) << ",\n"
      << "  \"duration_s\": " << number(s.duration_s) << ",\n"
      << "  \"real_time_factor\": " << number(s.real_time_factor) << ",\n"
      << "  \"scan_cpu_ms_p50\": " << number(s.scan_cpu_ms_p50) << ",\n"
      << "  \"scan_cpu_ms_p95\": " << number(s.scan_cpu_ms_p95) << ",\n"
      << "  \"scan_cpu_ms_max\": " << number(s.scan_cpu_ms_max) << ",\n"
      << "  \"peak_rss_mb\": " << number(s.peak_rss_mb) << ",\n"
      << "  \"map_points\": " << s.map_points << ",\n"
      << "  \"init_status\": " << jsonString(s.init_status) << ",\n"
      << "  \"imu_noise\": {\"gyro_rad_s\": " << triple(s.imu_gyro_noise_rad_s)
      << ", \"accel_m_s2\": " << triple(s.imu_accel_noise_m_s2) << "},\n"
      << "  \"lidar_time_offset\": {\"configured_s\": " << number(s.time_offset_configured_s)
      << ", \"estimated_s\": " << number(s.time_offset_estimated_s)
      << ", \"std_s\": " << number(s.time_offset_std_s) << "},\n"
      << "  \"cloud_decision\": " << jsonString(s.cloud_decision) << ",\n"
      << "  \"clock_message\": " << jsonString(s.clock_message) << ",\n"
      << "  \"warnings\": [";
  for (std::size_t i = 0; i < s.warnings.size(); ++i) {
    out << (i ? ", " : "") << jsonString(s.warnings[i]);
  }
  out << "],\n";
  writeSeries(out, "scan_cpu_ms", s.scan_cpu_ms, "%.3f");
  out << ",\n";
  writeSeries(out, "scan_stamps", s.scan_stamps, "%.9f");
  if (s.backend_enabled) writeBackend(out, s.backend);
  out << "\n}\n";
  return out.str();
}

std::string statsSummary(const RunnerStats& s, const std::string& output_dir) {
  char text[1024];
  std::snprintf(text, sizeof(text),
                "run_bag: %zu scans (%zu refused), %zu points (%zu fused), %zu IMU samples "
                "(%zu refused) over %.2f s of data in %.2f s wall (%.1fx real time), %.2f s CPU; "
                "per-scan CPU p50 %.1f ms, p95 %.1f ms, max %.1f ms; peak RSS %.0f MB; "
                "%zu poses, %zu map points; saturated channel-samples: gyro %zu, accel %zu. "
                "Init: %s. IMU noise per sample: gyro %.3g %.3g %.3g rad/s, accel %.3g %.3g "
                "%.3g m/s^2.",
                s.scans, s.scans_refused, s.points, s.points_fused, s.imu_samples, s.imu_refused,
                s.duration_s, s.wall_seconds, s.real_time_factor, s.cpu_seconds,
                s.scan_cpu_ms_p50, s.scan_cpu_ms_p95, s.scan_cpu_ms_max, s.peak_rss_mb,
                s.odometry, s.map_points, s.saturated_gyro_channels, s.saturated_accel_channels,
                s.init_status.c_str(), s.imu_gyro_noise_rad_s[0], s.imu_gyro_noise_rad_s[1],
                s.imu_gyro_noise_rad_s[2], s.imu_accel_noise_m_s2[0], s.imu_accel_noise_m_s2[1],
                s.imu_accel_noise_m_s2[2]);
  std::string summary = text;
  if (!s.cloud_decision.empty()) summary += " Point times: " + s.cloud_decision + ".";
  if (!s.clock_message.empty()) summary += " " + s.clock_message;
  if (!s.backend_enabled) {
    return summary + "\nOutputs: " + output_dir + "/{trajectory.tum,map.pcd,stats.json}\n";
  }
  const RunnerBackendStats& b = s.backend;
  std::snprintf(text, sizeof(text),
                "\nBack-end: %zu keyframes (%zu points), %zu loops (%zu candidates, %zu ICP runs), "
                "%zu optimisations (last %.1f ms), %.2f s in the back-end; GPS %zu used, %zu "
                "rejected, %zu refused, %zu without fix; largest correction %.3f m.",
                b.keyframes, b.keyframe_points, b.loops, b.loop_candidates, b.loop_icp_runs,
                b.optimizations, b.last_solve_ms, 1e-3 * b.backend_ms, b.gps_used,
                b.gps_rejected, b.gps_refused, b.gps_no_fix, b.max_correction_m);
  return summary + text + "\nOutputs: " + output_dir +
         "/{trajectory.tum,map.pcd,stats.json,trajectory_corrected.tum,map_global.pcd,loops.csv}\n";
}

int runBagMain(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "-h" || std::string(argv[i]) == "--help") {
      std::cout << runnerUsage();
      return 0;
    }
  }
  RunnerOptions options;
  try {
    options = parseRunnerArgs(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what();
    return 2;
  }
  try {
    OfflineRunner runner(options);
    if (!options.print_params.empty()) {
      std::cout << (options.print_params == "markdown" ? runner.parameterTable()
                                                       : runner.parameterListing());
      return 0;
    }
    if (!options.quiet) std::cout << "resolved parameters:\n" << runner.parameterListing();
    const RunnerStats stats = runner.run();
    std::cout << statsSummary(stats, options.output_dir);
    return 0;
  } catch (const ParamError& e) {
    std::cerr << "run_bag: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const core::ConfigError& e) {
    std::cerr << "run_bag: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "run_bag: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace pointwise_lio::ros1
