# Ouster OS1 (ouster_ros driver) with its built-in IMU. Points carry 't' (uint32 ns after the
# header stamp). docs/sensors/ouster_os1.md.
imu_topic: /ouster/imu
lidar_topic: /ouster/points
imu:
  accel_unit: "m/s^2"
imu_input:
  preset: ouster
lidar:
  # T_imu_lidar for a cloud in the os_lidar frame, from the sensor metadata:
  # lidar_to_sensor = 180 deg about z, 36.18 mm up; imu_to_sensor = (6.253, -11.775, 7.645) mm.
  # For a cloud in os_sensor use rotation identity, translation [-0.006253, 0.011775, -0.007645].
  extrinsic_translation: [-0.006253, 0.011775, 0.028535]
  extrinsic_rotation: [-1.0, 0.0, 0.0,
                       0.0, -1.0, 0.0,
                       0.0, 0.0, 1.0]
  min_range: 0.5
  max_range: 120.0
  downsample_voxel: 0.5
  # Speed default (docs/SPEED.md): 3500 points per scan (5000 by default): >= 11x replay.
  max_points_per_scan: 3500
map:
  # A 0.3 m map voxel (0.5 by default): on the realistic dev set (handheld campus 30 s, seeds 1-3,
  # run_bag) ATE 0.0146 -> 0.0107 m at 0.094 CPU-s per data s.
  voxel_size: 0.3
cloud:
  time_field: t
  time_unit: ns
  time_reference: relative
  scan_period: 0.1             # 10 Hz modes (1024x10, 2048x10)

# Back-end (docs/BACKEND.md): keyframes, loop closure, a pose graph and optionally GPS; it
# publishes map -> odom, ~corrected_path and ~global_map. Off: pure odometry. Turn it on here,
# with `roslaunch pointwise_lio SETUP.launch backend:=true` or `run_bag --set backend/enable=true`.
backend:
  enable: false
  # keyframe: {distance: 1.0, rotation: 15.0}      # m, deg between keyframes
  # loop: {search_radius: 10.0, min_time_gap: 30.0} # m, s
  # gps: {enable: true, lever_arm: [0.0, 0.0, 0.0]} # NavSatFix on node/gps_topic (/gps/fix)
