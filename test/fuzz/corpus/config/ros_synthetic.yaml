# Parameters for the synthetic test recording written by make_test_bag (synthetic_scene.hpp).
imu_topic: /imu
lidar_topic: /points
imu:
  accel_unit: "m/s^2"
  gyro_noise: 0.01
  accel_noise: 0.1
lidar:
  extrinsic_translation: [0.05, 0.0, 0.1]   # T_imu_lidar: the LiDAR origin in the IMU frame
  extrinsic_rotation: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
  min_range: 0.3
  downsample_voxel: 0.4
cloud:
  scan_period: 0.1
node:
  map_publish_period: 1.0
  path_min_spacing: 0.02
