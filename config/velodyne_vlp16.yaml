# Velodyne VLP-16 with velodyne_pointcloud (fields x y z intensity ring time: float32 s after the
# sweep start) and an external IMU (MicroStrain 3DM-GX5 here). docs/sensors/velodyne_vlp16.md.
imu_topic: /imu/data
lidar_topic: /velodyne_points
imu:
  accel_unit: "m/s^2"
imu_input:
  preset: 3dm_gx5              # gyro +-300 deg/s, accel +-8 g
lidar:
  extrinsic_translation: [0.0, 0.0, 0.10]   # T_imu_lidar: LiDAR origin in the IMU frame (m)
  extrinsic_rotation: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
  min_range: 0.8
  max_range: 100.0
  max_points_per_scan: 2800    # bounds the CPU of the finer map below (docs/TUNING.md)
# 16 rings: a sparse map; finer map voxel and more neighbours per plane fit (docs/TUNING.md).
filter:
  knn: 12
map:
  voxel_size: 0.25
cloud:
  time_field: auto             # finds 'time' (float32, s, relative to the header stamp)
  scan_period: 0.1
  stamp: start                 # velodyne_pointcloud stamps the sweep start (check your version)

# Back-end (docs/BACKEND.md): keyframes, loop closure, a pose graph and optionally GPS; it
# publishes map -> odom, ~corrected_path and ~global_map. Off: pure odometry. Turn it on here,
# with `roslaunch pointwise_lio SETUP.launch backend:=true` or `run_bag --set backend/enable=true`.
backend:
  enable: false
  # keyframe: {distance: 1.0, rotation: 15.0}      # m, deg between keyframes
  # loop: {search_radius: 10.0, min_time_gap: 30.0} # m, s
  # gps: {enable: true, lever_arm: [0.0, 0.0, 0.0]} # NavSatFix on node/gps_topic (/gps/fix)
