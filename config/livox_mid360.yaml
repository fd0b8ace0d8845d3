# Livox Mid-360 (livox_ros_driver2, xfer_format 1: livox_ros_driver2/CustomMsg) with its
# built-in IMU (acceleration in g). docs/sensors/livox_mid360.md.
imu_topic: /livox/imu
lidar_topic: /livox/lidar
imu:
  accel_unit: g
imu_input:
  preset: bmi088
lidar:
  # T_imu_lidar from the Mid-360 manual: the IMU sits at (11.0, 23.29, -44.12) mm in the LiDAR
  # frame, so the LiDAR origin in the IMU frame is the negation.
  extrinsic_translation: [-0.011, -0.02329, 0.04412]
  extrinsic_rotation: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
  min_range: 0.3
  max_range: 70.0
  downsample_voxel: 0.4
  # Speed defaults (docs/SPEED.md): every 3rd raw point, 3800 points per scan, tighter point
  # noise: >= 10x replay with ~7-9 mm ATE on the simulated warehouse walk.
  point_stride: 3
  max_points_per_scan: 3800
  point_noise: 0.1
map:
  # A 0.35 m map voxel (0.5 by default): on the realistic dev set (handheld warehouse 30 s, seeds
  # 1-3, run_bag) ATE 0.0102 -> 0.0078 m at 0.076 CPU-s per data s.
  voxel_size: 0.35
cloud:
  lidar_kind: solid_state
  scan_period: 0.1

# Back-end (docs/BACKEND.md): keyframes, loop closure, a pose graph and optionally GPS; it
# publishes map -> odom, ~corrected_path and ~global_map. Off: pure odometry. Turn it on here,
# with `roslaunch pointwise_lio SETUP.launch backend:=true` or `run_bag --set backend/enable=true`.
backend:
  enable: false
  # keyframe: {distance: 1.0, rotation: 15.0}      # m, deg between keyframes
  # loop: {search_radius: 10.0, min_time_gap: 30.0} # m, s
  # gps: {enable: true, lever_arm: [0.0, 0.0, 0.0]} # NavSatFix on node/gps_topic (/gps/fix)
