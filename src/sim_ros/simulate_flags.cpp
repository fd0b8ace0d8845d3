// scripts/simulate's value options: one setter each (SimConfig / BagOptions fields, or an edit
// of the IMU model applied on the resolved preset).
#include "simulate_flags.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace pointwise_lio::sim::detail {
namespace {

using Parser = OptionParser;

double number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) {
    throw std::invalid_argument(flag + ": not a number: '" + text + "'");
  }
  return v;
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

bool onOff(const std::string& flag, const std::string& text) {
  if (text == "on" || text == "true" || text == "1") return true;
  if (text == "off" || text == "false" || text == "0") return false;
  throw std::invalid_argument(flag + ": on or off (got '" + text + "')");
}

void parseExtrinsic(const std::string& flag, const std::string& text, SimConfig& c) {
  const std::vector<double> v = numbers(flag, text, ',', 7, 7);
  c.use_model_extrinsic = false;
  c.p_imu_lidar = Eigen::Vector3d(v[0], v[1], v[2]);
  c.q_imu_lidar = Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized();
}

/// "10:20,50:65" -> outages [10, 20] and [50, 65] s.
void parseOutages(const std::string& flag, const std::string& text, GpsSimConfig& g) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::vector<double> v = numbers(flag, item, ':', 2, 2);
    g.outages.emplace_back(v[0], v[1]);
  }
}

Setter real(double SimConfig::*field) {
  return [field](Parser& p, const std::string& f, const std::string& v) {
    p.o.config.*field = number(f, v);
  };
}

Setter text(std::string SimConfig::*field) {
  return [field](Parser& p, const std::string&, const std::string& v) { p.o.config.*field = v; };
}

Setter lidarError(double LidarErrorModel::*field) {
  return [field](Parser& p, const std::string& f, const std::string& v) {
    p.o.config.lidar_errors.*field = number(f, v);
  };
}

Setter imu(double ImuErrorModel::*field) {
  return [field](Parser& p, const std::string& f, const std::string& v) {
    const double x = number(f, v);
    p.imu_edits.push_back([field, x](ImuErrorModel& m, double) { m.*field = x; });
  };
}

/// White noise given per sample at the IMU rate: density = std / sqrt(rate).
Setter imuPerSample(double ImuErrorModel::*field) {
  return [field](Parser& p, const std::string& f, const std::string& v) {
    const double x = number(f, v);
    p.imu_edits.push_back(
        [field, x](ImuErrorModel& m, double rate) { m.*field = x / std::sqrt(rate); });
  };
}

/// RMS[,MOVING] of the vibration (the same at rest and moving when one value is given).
Setter vibrationRms(double VibrationModel::*standing, double VibrationModel::*moving) {
  return [standing, moving](Parser& p, const std::string& f, const std::string& v) {
    const std::vector<double> n = numbers(f, v, ',', 1, 2);
    p.imu_edits.push_back([=](ImuErrorModel& m, double) {
      m.vibration.*standing = n[0];
      m.vibration.*moving = n.size() > 1 ? n[1] : n[0];
    });
  };
}

void addImuFlags(std::map<std::string, Setter>& f) {
  f["--gyro-noise-density"] = imu(&ImuErrorModel::gyro_noise_density);
  f["--accel-noise-density"] = imu(&ImuErrorModel::accel_noise_density);
  f["--gyro-noise"] = imuPerSample(&ImuErrorModel::gyro_noise_density);
  f["--accel-noise"] = imuPerSample(&ImuErrorModel::accel_noise_density);
  f["--gyro-bias-walk"] = imu(&ImuErrorModel::gyro_bias_walk);
  f["--accel-bias-walk"] = imu(&ImuErrorModel::accel_bias_walk);
  f["--gyro-bias-initial"] = imu(&ImuErrorModel::gyro_bias_initial);
  f["--accel-bias-initial"] = imu(&ImuErrorModel::accel_bias_initial);
  f["--gyro-bias-drift"] = imu(&ImuErrorModel::gyro_bias_drift);
  f["--accel-bias-drift"] = imu(&ImuErrorModel::accel_bias_drift);
  f["--bias-drift-time"] = imu(&ImuErrorModel::bias_drift_time_s);
  f["--gyro-scale-error"] = imu(&ImuErrorModel::gyro_scale_error);
  f["--accel-scale-error"] = imu(&ImuErrorModel::accel_scale_error);
  f["--gyro-misalignment"] = imu(&ImuErrorModel::gyro_misalignment_deg);
  f["--accel-misalignment"] = imu(&ImuErrorModel::accel_misalignment_deg);
  f["--vibration"] = [](Parser& p, const std::string&, const std::string& v) {
    p.imu_edits.push_back([v](ImuErrorModel& m, double) { m.vibration.kind = v; });
  };
  f["--vibration-gyro"] =
      vibrationRms(&VibrationModel::gyro_standing_rms, &VibrationModel::gyro_moving_rms);
  f["--vibration-accel"] =
      vibrationRms(&VibrationModel::accel_standing_rms, &VibrationModel::accel_moving_rms);
  f["--vibration-speed"] = [](Parser& p, const std::string& fl, const std::string& v) {
    const double x = number(fl, v);
    p.imu_edits.push_back([x](ImuErrorModel& m, double) { m.vibration.reference_speed_m_s = x; });
  };
  f["--vibration-scale"] = [](Parser& p, const std::string& fl, const std::string& v) {
    const double k = number(fl, v);
    p.imu_edits.push_back([k](ImuErrorModel& m, double) {
      VibrationModel& vib = m.vibration;
      vib.gyro_standing_rms *= k, vib.accel_standing_rms *= k;
      vib.gyro_moving_rms *= k, vib.accel_moving_rms *= k;
    });
  };
}

void addLidarFlags(std::map<std::string, Setter>& f) {
  f["--range-noise"] = lidarError(&LidarErrorModel::range_noise_m);
  f["--dropout"] = lidarError(&LidarErrorModel::dropout_probability);
  f["--range-scale-error"] = lidarError(&LidarErrorModel::range_scale_error);
  f["--range-offset"] = lidarError(&LidarErrorModel::range_offset_m);
  f["--clutter"] = lidarError(&LidarErrorModel::near_clutter_probability);
  f["--outliers"] = lidarError(&LidarErrorModel::far_outlier_probability);
  f["--vegetation-scatter"] = lidarError(&LidarErrorModel::vegetation_scatter_m);
  f["--beam-error"] = [](Parser& p, const std::string& fl, const std::string& v) {
    const std::vector<double> n = numbers(fl, v, ',', 1, 2);
    p.o.config.lidar_errors.beam_elevation_error_deg = n[0];
    p.o.config.lidar_errors.beam_azimuth_error_deg = n.size() > 1 ? n[1] : n[0];
  };
  f["--movers"] = [](Parser& p, const std::string& fl, const std::string& v) {
    p.o.config.lidar_errors.movers = onOff(fl, v);
  };
  f["--extrinsic-error"] = [](Parser& p, const std::string& fl, const std::string& v) {
    const std::vector<double> n = numbers(fl, v, ',', 1, 2);
    p.o.config.extrinsic_rotation_error_deg = n[0];
    if (n.size() > 1) p.o.config.extrinsic_translation_error_m = n[1];
  };
  f["--extrinsic"] = [](Parser& p, const std::string& fl, const std::string& v) {
    parseExtrinsic(fl, v, p.o.config);
  };
  f["--columns"] = [](Parser& p, const std::string& fl, const std::string& v) {
    p.o.config.lidar_columns = static_cast<int>(number(fl, v));
  };
}

void addOutputFlags(std::map<std::string, Setter>& f) {
  f["--output"] = [](Parser& p, const std::string&, const std::string& v) { p.o.output = v; };
  f["--livox-driver"] = [](Parser& p, const std::string& fl, const std::string& v) {
    p.o.bag.livox_driver = static_cast<int>(number(fl, v));
  };
  f["--compression"] = [](Parser& p, const std::string&, const std::string& v) {
    p.o.bag.compression = v;
  };
  f["--cloud-fields"] = [](Parser& p, const std::string&, const std::string& v) {
    p.o.bag.cloud_fields = v;
  };
}

void addGpsFlags(std::map<std::string, Setter>& f) {
  auto gps = [](Parser& p) -> GpsSimConfig& { return p.o.config.gps; };
  f["--gps-rate"] = [=](Parser& p, const std::string& fl, const std::string& v) {
    gps(p).rate_hz = number(fl, v);
  };
  f["--gps-noise"] = [=](Parser& p, const std::string& fl, const std::string& v) {
    const std::vector<double> n = numbers(fl, v, ',', 1, 2);
    gps(p).horizontal_noise_m = n[0];
    gps(p).vertical_noise_m = n.size() > 1 ? n[1] : 2.0 * n[0];
  };
  f["--gps-outage"] = [=](Parser& p, const std::string& fl, const std::string& v) {
    parseOutages(fl, v, gps(p));
  };
  f["--gps-outage-rate"] = [=](Parser& p, const std::string& fl, const std::string& v) {
    gps(p).outage_rate_per_s = number(fl, v);
  };
  f["--gps-outage-duration"] = [=](Parser& p, const std::string& fl, const std::string& v) {
    gps(p).outage_duration_s = number(fl, v);
  };
  f["--gps-origin"] = [=](Parser& p, const std::string& fl, const std::string& v) {
    const std::vector<double> n = numbers(fl, v, ',', 3, 3);
    gps(p).origin_latitude_deg = n[0];
    gps(p).origin_longitude_deg = n[1];
    gps(p).origin_altitude_m = n[2];
  };
  f["--gps-yaw"] = [=](Parser& p, const std::string& fl, const std::string& v) {
    gps(p).yaw_enu_world_rad = number(fl, v) * M_PI / 180.0;
  };
  f["--gps-lever-arm"] = [=](Parser& p, const std::string& fl, const std::string& v) {
    const std::vector<double> n = numbers(fl, v, ',', 3, 3);
    gps(p).lever_arm_imu = Eigen::Vector3d(n[0], n[1], n[2]);
  };
}

}  // namespace

const std::map<std::string, Setter>& valueOptions() {
  static const std::map<std::string, Setter> flags = [] {
    std::map<std::string, Setter> f = {
        {"--scene", text(&SimConfig::scene)},
        {"--trajectory", text(&SimConfig::trajectory)},
        {"--lidar", text(&SimConfig::lidar)},
        {"--imu-preset", text(&SimConfig::imu_preset)},
        {"--imu-mount", text(&SimConfig::imu_mount)},
        {"--duration", real(&SimConfig::duration_s)},
        {"--static-start", real(&SimConfig::static_start_s)},
        {"--imu-rate", real(&SimConfig::imu_rate_hz)},
        {"--gyro-range", real(&SimConfig::gyro_range_rad_s)},
        {"--accel-range", real(&SimConfig::accel_range_m_s2)},
        {"--imu-jitter", real(&SimConfig::imu_time_jitter_s)},
        {"--imu-dropout", real(&SimConfig::imu_dropout_probability)},
        {"--time-offset", real(&SimConfig::lidar_time_offset_s)},
        {"--start-time", real(&SimConfig::start_time_s)},
        {"--seed", [](Parser& p, const std::string& fl, const std::string& v) {
           const double seed = number(fl, v);
           if (seed < 0 || seed != std::floor(seed)) {
             throw std::invalid_argument(fl + ": a non-negative integer (got '" + v + "')");
           }
           p.o.config.seed = static_cast<std::uint64_t>(seed);
         }}};
    addImuFlags(f);
    addLidarFlags(f);
    addOutputFlags(f);
    addGpsFlags(f);
    return f;
  }();
  return flags;
}


}  // namespace pointwise_lio::sim::detail
