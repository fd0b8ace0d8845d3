# Livox Avia (livox_ros_driver, xfer_format 1: livox_ros_driver/CustomMsg) with its built-in
# BMI088 IMU, which publishes acceleration in g. docs/sensors/livox_avia.md.
imu_topic: /livox/imu
lidar_topic: /livox/lidar
imu:
  accel_unit: g
imu_input:
  preset: bmi088
lidar:
  # T_imu_lidar from the Avia manual (IMU offset inside the housing); LiDAR origin in IMU frame.
  extrinsic_translation: [0.04165, 0.02326, -0.0284]
  extrinsic_rotation: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
  min_range: 0.5
  max_range: 200.0
  # Speed defaults (docs/SPEED.md): 0.8 m voxel (~3500 points per scan) with a tighter point
  # noise and 4 plane neighbours: >= 10x replay on the drone and aggressive runs, ATE within target.
  downsample_voxel: 0.8
  point_noise: 0.15
filter:
  knn: 4
map:
  # A 0.3 m map voxel (0.5 by default): on the realistic dev set (30 s, seeds 1-3, run_bag)
  # drone ATE 0.068 -> 0.051 m, aggressive 0.065 -> 0.053 m, at 0.09 / 0.07 CPU-s per data s.
  voxel_size: 0.3
cloud:
  lidar_kind: solid_state      # non-repetitive pattern; CustomMsg carries offset_time per point
  scan_period: 0.1

# Back-end (docs/BACKEND.md): keyframes, loop closure, a pose graph and optionally GPS; it
# publishes map -> odom, ~corrected_path and ~global_map. Off: pure odometry. Turn it on here,
# with `roslaunch pointwise_lio SETUP.launch backend:=true` or `run_bag --set backend/enable=true`.
backend:
  enable: false
  # keyframe: {distance: 1.0, rotation: 15.0}      # m, deg between keyframes
  # loop: {search_radius: 10.0, min_time_gap: 30.0} # m, s
  # gps: {enable: true, lever_arm: [0.0, 0.0, 0.0]} # NavSatFix on node/gps_topic (/gps/fix)
