// The saturating run: a Livox Avia spun to 60 rad/s with the gyro clipped at 35 rad/s. With
// the saturation check the clipped channels are left out and the LiDAR carries the rotation;
// without it the clipped readings are believed and the filter loses track.
#include <gtest/gtest.h>

#include "sim_run.hpp"

namespace pointwise_lio::regression {
namespace {

// Measured on the simulator's realistic defaults, seed 1: ATE 7.8 cm (max 17 cm) with the check,
// 21 m (max 102 m) without it (30 s). Thresholds within 2x.
TEST(RegressionAggressive, SaturationCheckKeepsTrackWhereTheUncheckedFilterFails) {
  sim::SimConfig sc;
  sc.scene = "campus";
  sc.trajectory = "aggressive";
  sc.lidar = "livox_avia";
  sc.duration_s = 30.0;
  ASSERT_DOUBLE_EQ(sc.gyro_range_rad_s, 35.0);
  const sim::Recording rec = sim::simulate(sc);
  core::PipelineConfig config = configFor(rec);
  const RunScore checked = runPipeline(rec, config);
  printScore("aggressive 30 s, saturation check", checked);
  config.imu.saturation_check = false;
  const RunScore unchecked = runPipeline(rec, config);
  printScore("aggressive 30 s, no saturation check", unchecked);

  EXPECT_GT(checked.saturated_gyro, 100u) << "the run must actually clip the gyro";
  EXPECT_LT(checked.ate_m, 0.15) << "tracked through the spins";
  EXPECT_LT(checked.max_error_m, 0.34);
  EXPECT_EQ(unchecked.saturated_gyro, 0u);
  EXPECT_GT(unchecked.ate_m, 1.0);
  EXPECT_GT(unchecked.ate_m, 5.0 * checked.ate_m);
}

}  // namespace
}  // namespace pointwise_lio::regression
