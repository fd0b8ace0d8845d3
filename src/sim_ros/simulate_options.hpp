// The command line of scripts/simulate: every SimConfig / BagOptions field as an option.
// Errors name the option (--gyro-noise-density: ...). docs/SIMULATOR.md lists them all.
#pragma once

#include <string>
#include <vector>

#include "bag_writer.hpp"
#include "pointwise_lio/sim/simulator.hpp"

namespace pointwise_lio::sim {

struct SimulateOptions {
  SimConfig config;
  BagOptions bag;
  std::string output;
  bool write_bag = true;
  bool help = false;
};

/// The usage text (--help).
const char* simulateUsage();

/// Parses the arguments (without the program name): --ideal first, then every option in
/// order, then the IMU model options on the preset the trajectory resolves to; validates the
/// result. Throws std::invalid_argument naming the option.
SimulateOptions parseSimulateOptions(const std::vector<std::string>& args);

/// "gyro_noise_density: must be >= 0" -> "--gyro-noise-density: must be >= 0" (validation
/// messages name the field; the command line names the option).
std::string withOptionName(const std::string& message);

}  // namespace pointwise_lio::sim
