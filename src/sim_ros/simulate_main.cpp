// scripts/simulate: a simulated recording folder (data.bag, ground_truth.tum, meta.yaml,
// pointwise_lio.yaml). `simulate --help` lists the options; docs/SIMULATOR.md explains them.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bag_writer.hpp"
#include "pointwise_lio/sim/recording_files.hpp"
#include "pointwise_lio/sim/simulator.hpp"

namespace {

namespace sim = pointwise_lio::sim;

struct Options {
  sim::SimConfig config;
  sim::BagOptions bag;
  std::string output;
  bool write_bag = true;
};

const char* kUsage =
    "usage: simulate --scene campus|warehouse|corridor|park --trajectory "
    "handheld|legged|drone|aggressive|loop|long_loop|long_open\n"
    "         --lidar ouster_os1_64|ouster_os1_128|velodyne_vlp16|livox_avia|livox_mid360|"
    "hesai_xt32\n"
    "         --duration S --seed N --output DIR [options]\n"
    "options: --moving-start  --static-start S  --imu-rate HZ  --accel-in-g  --gyro-range R\n"
    "         --accel-range R  --gyro-noise S  --accel-noise S  --gyro-bias-walk S\n"
    "         --accel-bias-walk S  --gyro-bias-initial S  --accel-bias-initial S\n"
    "         --imu-jitter S  --imu-dropout P  --noise-free  --range-noise M  --dropout P\n"
    "         --columns N (Ouster)  --extrinsic x,y,z,qx,qy,qz,qw  --time-offset S\n"
    "         --start-time S  --livox-custom-msg  --livox-driver 1|2  --no-time-field\n"
    "         --compression none|bz2|lz4  --no-bag\n"
    "GPS:     --gps  --gps-rate HZ  --gps-noise H[,V] (m)  --gps-outage START:END[,START:END..]\n"
    "         --gps-outage-rate R (1/s)  --gps-outage-duration S  --gps-origin LAT,LON,ALT\n"
    "         --gps-yaw DEG (world x axis from east, counter-clockwise)  --gps-lever-arm X,Y,Z\n";

double number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw std::invalid_argument(flag + ": not a number: " + text);
  return v;
}

void parseExtrinsic(const std::string& text, sim::SimConfig& c) {
  std::stringstream ss(text);
  double v[7];
  std::string item;
  for (double& x : v) {
    if (!std::getline(ss, item, ',')) throw std::invalid_argument("--extrinsic: 7 values");
    x = number("--extrinsic", item);
  }
  c.use_model_extrinsic = false;
  c.p_imu_lidar = Eigen::Vector3d(v[0], v[1], v[2]);
  c.q_imu_lidar = Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized();
}

std::vector<double> numbers(const std::string& flag, const std::string& text, char sep,
                            std::size_t min_count, std::size_t max_count) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(number(flag, item));
  if (out.size() < min_count || out.size() > max_count) {
    throw std::invalid_argument(flag + ": expected " + std::to_string(min_count) +
                                (max_count > min_count ? "-" + std::to_string(max_count) : "") +
                                " values separated by '" + sep + "': " + text);
  }
  return out;
}

/// "10:20,50:65" -> outages [10, 20] and [50, 65] s.
void parseOutages(const std::string& flag, const std::string& text, sim::GpsSimConfig& g) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::vector<double> v = numbers(flag, item, ':', 2, 2);
    g.outages.emplace_back(v[0], v[1]);
  }
}

using Setter = std::function<void(Options&, const std::string& flag, const std::string& value)>;
using Config = sim::SimConfig;

Setter real(double Config::*field) {
  return [field](Options& o, const std::string& flag, const std::string& v) {
    o.config.*field = number(flag, v);
  };
}

Setter text(std::string Config::*field) {
  return [field](Options& o, const std::string&, const std::string& v) { o.config.*field = v; };
}

const std::map<std::string, Setter>& valueFlags() {
  static const std::map<std::string, Setter> flags = {
      {"--scene", text(&Config::scene)},
      {"--trajectory", text(&Config::trajectory)},
      {"--lidar", text(&Config::lidar)},
      {"--duration", real(&Config::duration_s)},
      {"--static-start", real(&Config::static_start_s)},
      {"--imu-rate", real(&Config::imu_rate_hz)},
      {"--gyro-range", real(&Config::gyro_range_rad_s)},
      {"--accel-range", real(&Config::accel_range_m_s2)},
      {"--gyro-noise", real(&Config::gyro_noise_rad_s)},
      {"--accel-noise", real(&Config::accel_noise_m_s2)},
      {"--gyro-bias-walk", real(&Config::gyro_bias_walk)},
      {"--accel-bias-walk", real(&Config::accel_bias_walk)},
      {"--gyro-bias-initial", real(&Config::gyro_bias_initial)},
      {"--accel-bias-initial", real(&Config::accel_bias_initial)},
      {"--imu-jitter", real(&Config::imu_time_jitter_s)},
      {"--imu-dropout", real(&Config::imu_dropout_probability)},
      {"--range-noise", real(&Config::range_noise_m)},
      {"--dropout", real(&Config::dropout_probability)},
      {"--time-offset", real(&Config::lidar_time_offset_s)},
      {"--start-time", real(&Config::start_time_s)},
      {"--seed", [](Options& o, const std::string& f, const std::string& v) {
         const double seed = number(f, v);
         if (seed < 0 || seed != std::floor(seed)) throw std::invalid_argument(f + ": integer");
         o.config.seed = static_cast<std::uint64_t>(seed);
       }},
      {"--columns", [](Options& o, const std::string& f, const std::string& v) {
         o.config.lidar_columns = static_cast<int>(number(f, v));
       }},
      {"--extrinsic",
       [](Options& o, const std::string&, const std::string& v) { parseExtrinsic(v, o.config); }},
      {"--livox-driver", [](Options& o, const std::string& f, const std::string& v) {
         o.bag.livox_driver = static_cast<int>(number(f, v));
       }},
      {"--compression",
       [](Options& o, const std::string&, const std::string& v) { o.bag.compression = v; }},
      {"--output", [](Options& o, const std::string&, const std::string& v) { o.output = v; }},
      {"--gps-rate", [](Options& o, const std::string& f, const std::string& v) {
         o.config.gps.rate_hz = number(f, v);
       }},
      {"--gps-noise", [](Options& o, const std::string& f, const std::string& v) {
         const std::vector<double> n = numbers(f, v, ',', 1, 2);
         o.config.gps.horizontal_noise_m = n[0];
         o.config.gps.vertical_noise_m = n.size() > 1 ? n[1] : 2.0 * n[0];
       }},
      {"--gps-outage", [](Options& o, const std::string& f, const std::string& v) {
         parseOutages(f, v, o.config.gps);
       }},
      {"--gps-outage-rate", [](Options& o, const std::string& f, const std::string& v) {
         o.config.gps.outage_rate_per_s = number(f, v);
       }},
      {"--gps-outage-duration", [](Options& o, const std::string& f, const std::string& v) {
         o.config.gps.outage_duration_s = number(f, v);
       }},
      {"--gps-origin", [](Options& o, const std::string& f, const std::string& v) {
         const std::vector<double> n = numbers(f, v, ',', 3, 3);
         o.config.gps.origin_latitude_deg = n[0];
         o.config.gps.origin_longitude_deg = n[1];
         o.config.gps.origin_altitude_m = n[2];
       }},
      {"--gps-yaw", [](Options& o, const std::string& f, const std::string& v) {
         o.config.gps.yaw_enu_world_rad = number(f, v) * M_PI / 180.0;
       }},
      {"--gps-lever-arm", [](Options& o, const std::string& f, const std::string& v) {
         const std::vector<double> n = numbers(f, v, ',', 3, 3);
         o.config.gps.lever_arm_imu = Eigen::Vector3d(n[0], n[1], n[2]);
       }},
  };
  return flags;
}

void parseSwitch(const std::string& flag, Options& o) {
  if (flag == "--moving-start") o.config.moving_start = true;
  else if (flag == "--accel-in-g") o.config.accel_in_g = true;
  else if (flag == "--noise-free") o.config.noise_free = true;
  else if (flag == "--livox-custom-msg") o.bag.livox_custom_msg = true;
  else if (flag == "--no-time-field") o.bag.time_field = false;
  else if (flag == "--no-bag") o.write_bag = false;
  else if (flag == "--gps") o.config.gps.enable = true;
  else throw std::invalid_argument("unknown option " + flag + "\n" + kUsage);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "-h" || flag == "--help") {
      std::cout << kUsage;
      std::exit(0);
    }
    const auto it = valueFlags().find(flag);
    if (it == valueFlags().end()) {
      parseSwitch(flag, o);
      continue;
    }
    if (i + 1 >= argc) throw std::invalid_argument(flag + ": needs a value");
    it->second(o, flag, argv[++i]);
  }
  if (o.output.empty()) throw std::invalid_argument(std::string("--output: required\n") + kUsage);
  return o;
}

/// Simulates and writes the bag and ground_truth.tum as the samples are made: nothing of the
/// recording is kept, so memory does not grow with the duration (only rosbag's own index of
/// the messages written, a few dozen bytes per message).
sim::Recording simulateToFiles(const Options& o, sim::BagDescription& bag) {
  const std::filesystem::path dir(o.output);
  sim::SimConfig config = o.config;
  config.lidar_enabled = o.write_bag;  // --no-bag: text files only, no ray casting
  sim::GroundTruthTumWriter tum((dir / "ground_truth.tum").string());
  std::unique_ptr<sim::BagWriter> writer;
  sim::RecordingStream stream;
  sim::Recording header;
  stream.on_start = [&](const sim::Recording& h) {
    header = h;
    if (o.write_bag) {
      writer = std::make_unique<sim::BagWriter>((dir / "data.bag").string(), header, o.bag);
    }
  };
  stream.on_imu = [&](const sim::GroundTruthPose& truth, const pointwise_lio::core::ImuSample* s) {
    tum.add(truth);
    if (writer && s) writer->addImu(header, *s);
  };
  stream.on_scan = [&](const pointwise_lio::core::Scan& scan, const sim::ScanChannels& ch) {
    writer->addStreamedScan(header, scan, ch);
  };
  stream.on_gps = [&](const sim::GpsSample& fix) {
    if (writer) writer->addGps(header, fix);
  };
  sim::Recording rec = sim::simulateStream(config, stream);
  tum.close();
  bag = writer ? writer->finishStreamed(rec) : sim::describeBag(rec, o.bag);
  return rec;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::filesystem::create_directories(o.output);
    sim::BagDescription bag;
    const sim::Recording rec = simulateToFiles(o, bag);
    const std::filesystem::path dir(o.output);
    sim::writeMetaYaml((dir / "meta.yaml").string(), rec, bag);
    sim::writeOdometryYaml((dir / "pointwise_lio.yaml").string(), rec, bag);
    std::printf("simulate: %s/%s/%s %.1f s: %zu IMU samples, %zu scans, %zu points in %.2f s "
                "(of which writing the %.1f MB bag %.2f s), %zu GPS fixes -> %s\n",
                o.config.scene.c_str(), o.config.trajectory.c_str(), o.config.lidar.c_str(),
                o.config.duration_s, rec.imu_count, rec.scan_count, rec.point_count,
                rec.generation_time_s, bag.bag_size_mb, bag.write_time_s, rec.gps_count,
                o.output.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "simulate: error: %s\n", e.what());
    return 2;
  }
}
