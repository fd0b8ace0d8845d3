# Benchmark suite for scripts/benchmark (docs/BENCHMARK.md is its output).
#
# Each run: a simulated recording (`simulate:` = scripts/simulate options, without --output),
# generated once into .build/bench_cache/<recording>-<hash of the options>, then replayed by
# scripts/run_bag with `config:` (a file in config/) followed by the recording's own
# pointwise_lio.yaml, plus `set:` overrides. Runs that name the same options share a recording.
#
# `seeds: [1, 2, 3]` (optional) replaces the simulate seed: one recording and one run per seed,
# named <name>_s<seed>; the peers table gives each seed and the mean over the seeds.
#
# The peers (Point-LIO, FAST-LIO2, DLIO) are not quoted here: `scripts/benchmark --peers-ws WS`
# runs each one built in WS beside ours on the same recordings (docs/BENCHMARK.md, "Ours beside
# the peers"). `targets:` is what we promise against them, measured in the same invocation: our
# ATE <= error_ratio x the best peer's on the mean over the seeds (error_ratio_per_seed per seed),
# our live CPU-s per data-s <= cpu_ratio x the cheapest peer's that kept track; and our own:
# replay >= min_real_time_factor, and on the saturating run a tracked trajectory (`target:`).
# `comparison_only` runs get no peer columns. `quick_duration` (s) replaces the duration under
# --quick.

targets:
  error_ratio: 0.7            # our ATE RMSE / best peer ATE RMSE, mean over the seeds
  error_ratio_per_seed: 1.0   # the same on every seed
  cpu_ratio: 0.5              # our CPU-s per data-s / cheapest peer's
  min_real_time_factor: 10.0  # data seconds per CPU second of the replay

runs:
  # The realistic suite (issue 19): the simulator's defaults are at least as hard as a real robot
  # (docs/SIMULATOR.md: IMU presets with vibration, scale and misalignment, field imperfections,
  # clutter, vegetation, movers, a nominal extrinsic 0.5 deg / 1 cm off, LiDAR stamps 3 ms late),
  # and every system gets only what a user knows (the setup config + the recording's
  # pointwise_lio.yaml: topics, nominal extrinsic, datasheet ranges and units). Three seeds each.
  - name: ouster_handheld
    title: 30 s handheld Ouster OS1-64 (512 x 10 Hz, IMU 200 Hz), campus
    simulate: {scene: campus, trajectory: handheld, lidar: ouster_os1_64, columns: 512,
               duration: 30}
    seeds: [1, 2, 3]
    config: ouster_os1
    quick_duration: 15

  - name: spot_vlp16_legged
    title: 30 s Spot-like legged VLP-16 (XYZIRT) + vibrating VectorNav, warehouse
    simulate: {scene: warehouse, trajectory: legged, lidar: velodyne_vlp16, duration: 30}
    seeds: [1, 2, 3]
    config: spot_vlp16_vectornav
    quick_duration: 15

  - name: spot_vlp16_xyz_rotated_imu
    title: 30 s, the same robot, cloud x,y,z only, VectorNav upside down and yawed 90 deg
    simulate: {scene: warehouse, trajectory: legged, lidar: velodyne_vlp16, duration: 30,
               cloud_fields: xyz, imu_mount: upside_down_yaw90}
    seeds: [1, 2, 3]
    config: spot_vlp16_vectornav
    quick_duration: 15

  - name: spot_stand_then_trot
    title: 30 s, the Spot of issue 17 stands 2 s, then trots off; VLP-16 (XYZIRT), a 100 Hz vibrating IMU, warehouse
    simulate: {scene: warehouse, trajectory: legged, lidar: velodyne_vlp16, static_start: 2,
               imu_rate: 100, duration: 30}
    seeds: [1, 2, 3]
    config: spot_vlp16_vectornav
    quick_duration: 15

  - name: avia_drone
    title: 30 s Livox Avia drone flight (CustomMsg, accel in g, rotor vibration), campus
    simulate: {scene: campus, trajectory: drone, lidar: livox_avia, accel_in_g: true,
               livox_custom_msg: true, livox_driver: 1, duration: 30}
    seeds: [1, 2, 3]
    config: livox_avia
    quick_duration: 15

  - name: avia_aggressive
    title: 30 s Avia, spins to 60 rad/s, gyro clipped at 35 rad/s (CustomMsg, accel in g)
    simulate: {scene: campus, trajectory: aggressive, lidar: livox_avia, accel_in_g: true,
               gyro_range: 35, livox_custom_msg: true, livox_driver: 1, duration: 30}
    seeds: [1, 2, 3]
    config: livox_avia
    quick_duration: 15
    target: {tracked_ate_m: 0.05}   # issue 19: the aggressive case <= 0.05 m

  - name: avia_aggressive_nocheck
    title: the same recording with imu/saturation_check=false (comparison)
    simulate: {scene: campus, trajectory: aggressive, lidar: livox_avia, accel_in_g: true,
               gyro_range: 35, livox_custom_msg: true, livox_driver: 1, duration: 30, seed: 1}
    config: livox_avia
    set: [imu/saturation_check=false]
    quick_duration: 15
    comparison_only: true           # expected to lose track; no target

  - name: mid360_handheld
    title: 30 s handheld Livox Mid-360 (CustomMsg, accel in g), warehouse
    simulate: {scene: warehouse, trajectory: handheld, lidar: livox_mid360, accel_in_g: true,
               livox_custom_msg: true, duration: 30}
    seeds: [1, 2, 3]
    config: livox_mid360
    quick_duration: 15

  - name: corridor
    title: 30 s handheld VLP-16 in a 120 m corridor (degenerate along its axis)
    simulate: {scene: corridor, trajectory: handheld, lidar: velodyne_vlp16, duration: 30}
    seeds: [1, 2, 3]
    config: velodyne_vlp16
    quick_duration: 15

  - name: campus_loop
    title: 150 s loop, one 304 m lap of the campus, Ouster OS1-64 512 (end pose = start pose)
    simulate: {scene: campus, trajectory: loop, lidar: ouster_os1_64, columns: 512,
               duration: 150, seed: 1}
    config: ouster_os1
    quick_duration: 20

# --long: memory over a long recording (is RSS flat?). VLP-16 is the lightest bag per second
# (~6.4 MB/s uncompressed: 11.5 GB for 1800 s). The simulator streams the recording into the bag
# (docs/SIMULATOR.md), so its memory does not depend on the duration. --long-duration overrides
# it; --long-section-only runs only this and rewrites only its part of docs/BENCHMARK.md.
long:
  name: long_vlp16_legged
  title: long run, VLP-16 legged laps of the warehouse
  simulate: {scene: warehouse, trajectory: legged, lidar: velodyne_vlp16, duration: 1800,
             seed: 1}
  config: spot_vlp16_vectornav

# Loop closure (issue 8): the back-end off and on, on a loop long enough for the odometry to
# drift (park: ~650 m road, sparse trees and posts away from the depot at the start; the loop
# drives one lap and then the first ~130 m again) and on a path that never revisits a place
# (no loop may be accepted). `scripts/benchmark --loop-section-only` runs only these and
# rewrites only the "Loop closure" section of docs/BENCHMARK.md. `expect_loops`: the number of
# accepted loops the run must show.
loop_closure:
  - name: park_loop_odometry
    title: 180 s, 760 m park loop (one lap + 130 m again) at 4.3 m/s, VLP-16, back-end off
    simulate: {scene: park, trajectory: long_loop, lidar: velodyne_vlp16, duration: 180,
               seed: 2}
    config: velodyne_vlp16
    quick_duration: 90

  - name: park_loop_backend
    title: the same recording, back-end on (keyframes, loop closure, pose graph)
    simulate: {scene: park, trajectory: long_loop, lidar: velodyne_vlp16, duration: 180,
               seed: 2}
    config: velodyne_vlp16
    set: [backend/enable=true]
    quick_duration: 90

  - name: park_open_backend
    title: 110 s, 0.7 of the park road (never revisits a place), back-end on
    simulate: {scene: park, trajectory: long_open, lidar: velodyne_vlp16, duration: 110,
               seed: 2}
    config: velodyne_vlp16
    set: [backend/enable=true]
    expect_loops: 0
    quick_duration: 60

  - name: park_loop_backend_gps
    title: the loop with 5 Hz GPS (0.5 m / 1.0 m noise, outage 60-100 s), back-end + GPS on
    simulate: {scene: park, trajectory: long_loop, lidar: velodyne_vlp16, duration: 180,
               seed: 2, gps: true, gps_noise: "0.5,1.0", gps_outage: "60:100"}
    config: velodyne_vlp16
    set: [backend/enable=true, backend/gps/enable=true]
    quick_duration: 90
