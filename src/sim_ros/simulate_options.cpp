// scripts/simulate's options: value options set SimConfig / BagOptions fields, IMU model
// options edit the resolved preset after all options are read (the preset depends on the
// trajectory), --ideal applies before everything else (so other options still win).
#include "simulate_options.hpp"

#include <stdexcept>

#include "simulate_flags.hpp"

namespace pointwise_lio::sim {
namespace {

const char* const kUsage =
    "usage: simulate --scene campus|warehouse|corridor|park --trajectory "
    "handheld|legged|drone|aggressive|loop|long_loop|long_open\n"
    "         --lidar ouster_os1_64|ouster_os1_128|velodyne_vlp16|livox_avia|livox_mid360|"
    "hesai_xt32\n"
    "         --duration S --seed N --output DIR [options]   (docs/SIMULATOR.md: all of them)\n"
    "realism: realistic by default; --ideal: quiet IMU, perfect calibration, no clutter,\n"
    "         vegetation scatter or movers, no time offset (the old simulator);\n"
    "         --noise-free: exact measurements\n"
    "motion:  --moving-start  --static-start S\n"
    "IMU:     --imu-rate HZ  --accel-in-g  --gyro-range R  --accel-range R\n"
    "         --imu-preset auto|quiet|handheld|vehicle|drone|legged|legged_vibrating\n"
    "         --imu-mount none|upside_down|upside_down_yaw90|...|ROLL,PITCH,YAW (deg)\n"
    "         --gyro-noise-density D  --accel-noise-density D  (or per sample: --gyro-noise S\n"
    "         --accel-noise S)  --gyro-bias-walk S  --accel-bias-walk S  --gyro-bias-initial S\n"
    "         --accel-bias-initial S  --gyro-bias-drift S  --accel-bias-drift S\n"
    "         --bias-drift-time S  --gyro-scale-error F  --accel-scale-error F\n"
    "         --gyro-misalignment DEG  --accel-misalignment DEG\n"
    "         --vibration none|handheld|legged|rotor|engine  --vibration-gyro RMS[,MOVING]\n"
    "         --vibration-accel RMS[,MOVING]  --vibration-speed M/S  --vibration-scale F\n"
    "         --imu-jitter S  --imu-dropout P\n"
    "LiDAR:   --range-noise M  --dropout P  --beam-error EL[,AZ] (deg)  --range-scale-error F\n"
    "         --range-offset M  --clutter P  --outliers P  --vegetation-scatter M\n"
    "         --movers on|off (--no-movers)  --columns N (Ouster)\n"
    "calib.:  --extrinsic x,y,z,qx,qy,qz,qw (true)  --extrinsic-error DEG[,M]  --time-offset S\n"
    "output:  --start-time S  --livox-custom-msg  --livox-driver 1|2\n"
    "         --cloud-fields default|xyzirt|xyzir|xyzi|xyz (Velodyne)  --no-time-field\n"
    "         --compression none|bz2|lz4  --no-bag\n"
    "GPS:     --gps  --gps-rate HZ  --gps-noise H[,V] (m)  --gps-outage START:END[,START:END..]\n"
    "         --gps-outage-rate R (1/s)  --gps-outage-duration S  --gps-origin LAT,LON,ALT\n"
    "         --gps-yaw DEG (world x axis from east, counter-clockwise)  --gps-lever-arm X,Y,Z\n";

bool parseSwitch(const std::string& flag, SimulateOptions& o) {
  if (flag == "--moving-start") o.config.moving_start = true;
  else if (flag == "--accel-in-g") o.config.accel_in_g = true;
  else if (flag == "--noise-free") o.config.noise_free = true;
  else if (flag == "--ideal") {}  // applied before the other options
  else if (flag == "--no-movers") o.config.lidar_errors.movers = false;
  else if (flag == "--livox-custom-msg") o.bag.livox_custom_msg = true;
  else if (flag == "--no-time-field") o.bag.cloud_fields = "xyzir";
  else if (flag == "--no-bag") o.write_bag = false;
  else if (flag == "--gps") o.config.gps.enable = true;
  else return false;
  return true;
}

}  // namespace

const char* simulateUsage() { return kUsage; }

std::string withOptionName(const std::string& message) {
  const std::size_t colon = message.find(':');
  if (colon == std::string::npos || colon == 0) return message;
  std::string name = message.substr(0, colon);
  if (name.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") != std::string::npos) return message;
  for (char& ch : name) ch = ch == '_' ? '-' : ch;
  return "--" + name + message.substr(colon);
}

SimulateOptions parseSimulateOptions(const std::vector<std::string>& args) {
  detail::OptionParser p;
  for (const std::string& a : args) {
    if (a == "--ideal") setIdeal(p.o.config);
    if (a == "-h" || a == "--help") p.o.help = true;
  }
  if (p.o.help) return p.o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    const auto it = detail::valueOptions().find(flag);
    if (it == detail::valueOptions().end()) {
      if (!parseSwitch(flag, p.o)) {
        throw std::invalid_argument("unknown option " + flag + " (--help lists them)");
      }
      continue;
    }
    if (i + 1 >= args.size()) throw std::invalid_argument(flag + ": needs a value");
    it->second(p, flag, args[++i]);
  }
  if (p.o.output.empty()) throw std::invalid_argument("--output: required (--help)");
  try {
    if (!p.imu_edits.empty()) {
      ImuErrorModel model = resolveImuModel(p.o.config);
      for (const detail::ImuEdit& edit : p.imu_edits) edit(model, p.o.config.imu_rate_hz);
      p.o.config.imu_model = model;
    }
    validate(p.o.config);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(withOptionName(e.what()));
  }
  return p.o;
}

}  // namespace pointwise_lio::sim
