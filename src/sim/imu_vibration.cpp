// Platform vibration as narrowband signals of the body: tones (motors, fans, rotors, engine
// orders, gait harmonics, road) with a slowly wandering frequency and shocks (footfalls, heel
// strikes). Each part is zero-mean with a bounded integral: tones are sinusoids, a shock is
//   s(tau) = A sin^2(pi tau / D) cos(2 pi n tau / D),  0 <= tau <= D, n >= 3 whole cycles,
// whose integral and first moment vanish (no net velocity, no net displacement).
// The part above the standing floor grows with speed (movingGain). Amplitudes are set from the
// model's rms per axis: a tone with amplitude vector a gives
// |a|^2 / 6 per axis, a shock train of rate r gives r A^2 D / 16 per axis (unit direction).
#include <algorithm>
#include <cmath>

#include "sim_internal.hpp"

namespace pointwise_lio::sim::detail {

struct ToneSpec {
  double freq_hz;
  double weight;  ///< share of its part's variance
};

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kVibrationStream = 7;

/// What a vibration kind is made of (frequencies from the platforms' typical sources).
struct Recipe {
  std::vector<ToneSpec> standing;   ///< always present (rotor: scaled by thrust)
  std::vector<ToneSpec> moving;     ///< grow with speed
  int random_tones = 0;             ///< extra moving tones (road, airframe) in [lo, hi] Hz
  double random_lo_hz = 0.0, random_hi_hz = 0.0;
  double shock_weight = 0.0;        ///< share of the moving variance in shocks
  double shock_rate_hz = 0.0, shock_duration_s = 0.0;
  Eigen::Vector3d gyro_axes = Eigen::Vector3d::Ones();   ///< body-axis weights of directions
  Eigen::Vector3d accel_axes = Eigen::Vector3d::Ones();
  bool rotor = false;               ///< frequency ~ sqrt(thrust), amplitude ~ thrust
  double engine_gain = 0.0;         ///< standing frequencies x (1 + gain min(speed ratio, 1))
};

Recipe recipe(const std::string& kind, Random& rng) {
  Recipe r;
  if (kind == "legged") {  // servo/gearbox, fans, motor PWM; trot footfalls at 4 Hz
    r.standing = {{29.4, 0.10}, {47.0, 0.30}, {61.3, 0.25}, {83.7, 0.20}, {112.5, 0.15}};
    r.moving = {{16.0, 0.075}, {20.0, 0.075}, {24.0, 0.075}, {28.0, 0.075}};
    r.shock_weight = 0.7, r.shock_rate_hz = 4.0, r.shock_duration_s = 0.06;
    r.gyro_axes = {1.0, 1.0, 0.5}, r.accel_axes = {0.6, 0.6, 1.0};
  } else if (kind == "handheld") {  // physiological tremor; heel strikes at 1.9 steps/s
    r.standing = {{8.3, 0.40}, {9.7, 0.35}, {11.2, 0.25}};
    r.moving = {{5.7, 0.1}, {7.6, 0.1}, {9.5, 0.1}};
    r.shock_weight = 0.7, r.shock_rate_hz = 1.9, r.shock_duration_s = 0.12;
    r.accel_axes = {0.5, 0.5, 1.0};
  } else if (kind == "engine") {  // 4-cylinder orders at 800 rpm idle; road from 10 to 60 Hz
    r.standing = {{13.3, 0.15}, {26.7, 0.55}, {53.3, 0.30}};
    r.engine_gain = 1.1;
    r.random_tones = 16, r.random_lo_hz = 10.0, r.random_hi_hz = 60.0;
    r.gyro_axes = {1.0, 1.0, 0.5}, r.accel_axes = {0.6, 0.6, 1.0};
  } else if (kind == "rotor") {  // 4 two-blade rotors: 1x imbalance and blade pass (2x)
    const double hover_hz[] = {86.0, 94.5, 103.5, 111.0};
    for (double f : hover_hz) {
      const double drawn = f * (1.0 + 0.02 * rng.normal());
      r.standing.push_back({drawn, 0.05});
      r.standing.push_back({2.0 * drawn, 0.20});
    }
    r.rotor = true;
    r.random_tones = 6, r.random_lo_hz = 15.0, r.random_hi_hz = 45.0;
    r.gyro_axes = {1.0, 1.0, 0.3}, r.accel_axes = {0.5, 0.5, 1.0};
  }
  return r;
}

Eigen::Vector3d direction(const Eigen::Vector3d& axes, Random& rng) {
  Eigen::Vector3d d;
  for (int i = 0; i < 3; ++i) d[i] = axes[i] * rng.normal();
  return d.norm() > 1e-9 ? d.normalized() : Eigen::Vector3d::UnitZ();
}

/// Amplitude of the moving part over speed / reference speed: 0 at rest, 1 at the reference
/// speed, saturating (the gait or the road is there at any speed; 0.83 at half the speed, 1.11
/// at twice it).
double movingGain(double speed_ratio) { return 1.25 * speed_ratio / (speed_ratio + 0.25); }

double movingPart(double moving_rms, double standing_rms) {
  return std::sqrt(std::max(0.0, moving_rms * moving_rms - standing_rms * standing_rms));
}

}  // namespace

VibrationGenerator::VibrationGenerator(const VibrationModel& model, std::uint64_t seed,
                                       double dt)
    : model_(model), rng_(seed, kVibrationStream), dt_(dt) {
  if (model.kind == "none") return;
  const Recipe r = recipe(model.kind, rng_);
  rotor_ = r.rotor;
  engine_gain_ = r.engine_gain;
  gyro_axes_ = r.gyro_axes;
  accel_axes_ = r.accel_axes;
  const double gyro_moving = movingPart(model.gyro_moving_rms, model.gyro_standing_rms);
  const double accel_moving = movingPart(model.accel_moving_rms, model.accel_standing_rms);
  for (const ToneSpec& s : r.standing) {
    addTone(s, model.gyro_standing_rms, model.accel_standing_rms, false);
  }
  std::vector<ToneSpec> moving = r.moving;
  double used = r.shock_weight;
  for (const ToneSpec& s : moving) used += s.weight;
  for (int k = 0; k < r.random_tones; ++k) {
    const double f = r.random_lo_hz + (r.random_hi_hz - r.random_lo_hz) * rng_.uniform();
    moving.push_back({f, std::max(0.0, 1.0 - used) / r.random_tones});
  }
  for (const ToneSpec& s : moving) addTone(s, gyro_moving, accel_moving, true);
  if (r.shock_weight > 0.0) {
    shock_rate_hz_ = r.shock_rate_hz;
    shock_duration_s_ = r.shock_duration_s;
    const double per_shock = 16.0 * r.shock_weight / (r.shock_rate_hz * r.shock_duration_s);
    shock_gyro_ = gyro_moving * std::sqrt(per_shock);
    shock_accel_ = accel_moving * std::sqrt(per_shock);
  }
}

void VibrationGenerator::addTone(const ToneSpec& spec, double gyro_rms, double accel_rms,
                                 bool moving) {
  Tone t;
  t.freq_hz = spec.freq_hz;
  t.moving = moving;
  t.phase = 2.0 * kPi * rng_.uniform();
  t.wander_hz = 0.03 + 0.17 * rng_.uniform();
  t.wander_phase = 2.0 * kPi * rng_.uniform();
  const double scale = std::sqrt(6.0 * spec.weight);  // |a|^2 / 6 per axis = weight rms^2
  t.gyro = gyro_rms * scale * direction(gyro_axes_, rng_);
  t.accel = accel_rms * scale * direction(accel_axes_, rng_);
  tones_.push_back(t);
}

void VibrationGenerator::next(double t, double speed_m_s, double thrust_ratio,
                              Eigen::Vector3d& gyro, Eigen::Vector3d& accel) {
  gyro.setZero();
  accel.setZero();
  if (model_.kind == "none") return;
  const double speed_ratio = std::clamp(speed_m_s / model_.reference_speed_m_s, 0.0, 2.0);
  const double activity = movingGain(speed_ratio);
  const double thrust = rotor_ ? std::clamp(thrust_ratio, 0.2, 3.0) : 1.0;
  for (Tone& tone : tones_) {
    const double gain = tone.moving ? activity : thrust;
    double f = tone.freq_hz * (1.0 + kWander * std::sin(2.0 * kPi * tone.wander_hz * t +
                                                        tone.wander_phase));
    if (!tone.moving) f *= std::sqrt(thrust) * (1.0 + engine_gain_ * std::min(speed_ratio, 1.0));
    const double s = gain * std::sin(tone.phase);
    gyro += s * tone.gyro;
    accel += s * tone.accel;
    tone.phase = std::fmod(tone.phase + 2.0 * kPi * f * dt_, 2.0 * kPi);
  }
  addShocks(t, speed_ratio, activity, gyro, accel);
}

void VibrationGenerator::addShocks(double t, double speed_ratio, double activity,
                                   Eigen::Vector3d& gyro, Eigen::Vector3d& accel) {
  if (shock_rate_hz_ <= 0.0) return;
  if (speed_ratio < 0.05) {
    next_shock_t_ = t + 0.5 / shock_rate_hz_;  // at rest: the first footfall soon after moving
  }
  while (t >= next_shock_t_) {
    Shock s;
    s.start = next_shock_t_;
    s.cycles = 3 + static_cast<int>(3.0 * rng_.uniform());  // 3..5 whole cycles
    const double size = activity * (0.7 + 0.6 * rng_.uniform()) / std::sqrt(1.03);
    s.gyro = size * shock_gyro_ * direction(gyro_axes_, rng_);
    s.accel = size * shock_accel_ * direction(accel_axes_, rng_);
    shocks_.push_back(s);
    next_shock_t_ += (1.0 + 0.05 * rng_.normal()) / shock_rate_hz_;
  }
  const double d = shock_duration_s_;
  shocks_.erase(std::remove_if(shocks_.begin(), shocks_.end(),
                               [&](const Shock& s) { return t - s.start >= d; }),
                shocks_.end());
  for (const Shock& s : shocks_) {
    const double tau = t - s.start;
    const double window = std::sin(kPi * tau / d);
    const double v = window * window * std::cos(2.0 * kPi * s.cycles * tau / d);
    gyro += v * s.gyro;
    accel += v * s.accel;
  }
}

}  // namespace pointwise_lio::sim::detail
