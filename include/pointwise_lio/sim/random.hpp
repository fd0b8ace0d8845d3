// Portable random numbers: std::mt19937_64 is fully specified by the standard, but the
// standard distributions are not, so normal and uniform variates are made here. The same
// seed gives the same numbers with every standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace pointwise_lio::sim {

class Random {
 public:
  /// stream: an independent sequence per purpose (IMU, LiDAR, ...) for the same seed.
  Random(std::uint64_t seed, std::uint64_t stream)
      : engine_(seed * 0x9E3779B97F4A7C15ULL + stream * 0xBF58476D1CE4E5B9ULL + 1) {}

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }

  /// Standard normal (Box-Muller).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    constexpr double kTwoPi = 6.28318530717958647692;
    spare_ = r * std::sin(kTwoPi * u2);
    has_spare_ = true;
    return r * std::cos(kTwoPi * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace pointwise_lio::sim
