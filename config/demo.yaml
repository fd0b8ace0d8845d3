# Simulated recordings (scripts/simulate). A recording folder also holds pointwise_lio.yaml with
# its topics, extrinsic and IMU settings; pass it as extra_params to demo.launch.
imu_topic: /imu
lidar_topic: /points
imu:
  accel_unit: auto
node:
  map_publish_period: 1.0
# Back-end (loop closure, pose graph; docs/BACKEND.md): off, pure odometry (backend:=true).
backend:
  enable: false
