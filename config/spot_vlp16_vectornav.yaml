# Boston Dynamics Spot with a Velodyne VLP-16 (custom driver: x y z intensity only, no per-point
# time, no ring) and a VectorNav VN-100 IMU. docs/sensors/spot_vlp16_vectornav.md explains each
# value. Replace the extrinsic below with your measured mount before trusting the odometry.
imu_topic: /vectornav/IMU
lidar_topic: /velodyne_points
imu:
  accel_unit: "m/s^2"          # the VectorNav ROS driver publishes m/s^2
imu_input:
  preset: vn100                # gyro +-2000 deg/s, accel +-16 g for the saturation check
lidar:
  # T_imu_lidar: maps a point from the LiDAR frame into the IMU frame. The translation is the
  # LiDAR's origin expressed in the IMU frame (here: 0.1 m ahead of and 0.15 m above the IMU).
  extrinsic_translation: [0.10, 0.0, 0.15]
  extrinsic_rotation: [1.0, 0.0, 0.0,
                       0.0, 1.0, 0.0,
                       0.0, 0.0, 1.0]
  min_range: 1.0               # Spot's own legs and body are within 1 m of the LiDAR
  max_range: 100.0
  max_points_per_scan: 2800    # bounds the CPU of the finer map below (docs/TUNING.md)
# 16 rings: a sparse map. A finer map voxel and more neighbours per plane fit keep the planes
# from mixing rings and surfaces; with the defaults (knn 5, voxel 0.5 m) the simulated legged
# run tilted 0.3 deg in its first second of walking and sank 0.2 m over 46 m (docs/TUNING.md).
filter:
  knn: 12
map:
  voxel_size: 0.25
cloud:
  time_field: auto             # none present: times are spread over the sweep by azimuth
  lidar_kind: spinning
  scan_period: 0.1             # VLP-16 at 600 rpm
  body_box: [-0.6, -0.35, -0.6, 0.6, 0.35, 0.1]   # the robot, in the LiDAR frame
node:
  # Spot's driver already publishes odom -> body; ours lives beside it under other names.
  map_frame: map
  odom_frame: lio_odom
  base_frame: lio_base_link
  imu_frame: lio_imu
  lidar_frame: lio_lidar
init:
  # A static start reads an initial accel bias as tilt (0.065 m/s^2 = 0.38 deg on one seed);
  # letting the map correct gravity by about the bias prior halves the legged ATE
  # (test_regression_legged_test, 30 s, seeds 1/2/3: 2.6/4.7/3.4 mm -> 2.0/1.8/2.3 mm).
  static_gravity_std: 0.05

# Back-end (docs/BACKEND.md): keyframes, loop closure, a pose graph and optionally GPS; it
# publishes map -> odom, ~corrected_path and ~global_map. Off: pure odometry. Turn it on here,
# with `roslaunch pointwise_lio SETUP.launch backend:=true` or `run_bag --set backend/enable=true`.
backend:
  enable: false
  # keyframe: {distance: 1.0, rotation: 15.0}      # m, deg between keyframes
  # loop: {search_radius: 10.0, min_time_gap: 30.0} # m, s
  # gps: {enable: true, lever_arm: [0.0, 0.0, 0.0]} # NavSatFix on node/gps_topic (/gps/fix)
