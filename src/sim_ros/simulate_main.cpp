// scripts/simulate: a simulated recording folder (data.bag, ground_truth.tum, meta.yaml,
// pointwise_lio.yaml). `simulate --help` lists the options; docs/SIMULATOR.md explains them.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bag_writer.hpp"
#include "pointwise_lio/sim/recording_files.hpp"
#include "pointwise_lio/sim/simulator.hpp"
#include "simulate_options.hpp"

namespace {

namespace sim = pointwise_lio::sim;

/// Simulates and writes the bag and ground_truth.tum as the samples are made: nothing of the
/// recording is kept, so memory does not grow with the duration (only rosbag's own index of
/// the messages written, a few dozen bytes per message).
sim::Recording simulateToFiles(const sim::SimulateOptions& o, sim::BagDescription& bag) {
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
    const sim::SimulateOptions o =
        sim::parseSimulateOptions(std::vector<std::string>(argv + 1, argv + argc));
    if (o.help) {
      std::cout << sim::simulateUsage();
      return 0;
    }
    std::filesystem::create_directories(o.output);
    sim::BagDescription bag;
    const sim::Recording rec = simulateToFiles(o, bag);
    const std::filesystem::path dir(o.output);
    sim::writeMetaYaml((dir / "meta.yaml").string(), rec, bag);
    sim::writeOdometryYaml((dir / "pointwise_lio.yaml").string(), rec, bag);
    const sim::ImuTruth& imu = rec.imu_truth;
    std::printf("simulate: %s/%s/%s %.1f s: %zu IMU samples (%s, per-sample std at rest gyro "
                "%.4f rad/s accel %.3f m/s^2, moving %.4f / %.3f), %zu scans, %zu points "
                "(%zu movers, %zu foliage, %zu clutter, %zu outliers) in %.2f s (of which "
                "writing the %.1f MB bag %.2f s), %zu GPS fixes -> %s\n",
                o.config.scene.c_str(), o.config.trajectory.c_str(), o.config.lidar.c_str(),
                o.config.duration_s, rec.imu_count, imu.preset.c_str(), imu.standing_gyro_std,
                imu.standing_accel_std, imu.moving_gyro_std, imu.moving_accel_std,
                rec.scan_count, rec.point_count, rec.lidar_truth.mover_points,
                rec.lidar_truth.vegetation_points, rec.lidar_truth.clutter_points,
                rec.lidar_truth.outlier_points, rec.generation_time_s, bag.bag_size_mb,
                bag.write_time_s, rec.gps_count, o.output.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "simulate: error: %s\n", sim::withOptionName(e.what()).c_str());
    return 2;
  }
}
