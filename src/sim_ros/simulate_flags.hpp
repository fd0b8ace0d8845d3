// The value options of scripts/simulate (simulate_options.cpp): a setter per option that
// sets a SimConfig / BagOptions field or queues an edit of the IMU model.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "simulate_options.hpp"

namespace pointwise_lio::sim::detail {

/// An edit of the resolved IMU model (applied after every option is read).
using ImuEdit = std::function<void(ImuErrorModel&, double imu_rate_hz)>;

struct OptionParser {
  SimulateOptions o;
  std::vector<ImuEdit> imu_edits;
};

using Setter =
    std::function<void(OptionParser&, const std::string& flag, const std::string& value)>;

/// Every option that takes a value, by its name (--scene, --gyro-noise-density, ...).
const std::map<std::string, Setter>& valueOptions();

}  // namespace pointwise_lio::sim::detail
