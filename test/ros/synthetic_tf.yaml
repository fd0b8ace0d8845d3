# node_tf.test: loaded after synthetic.yaml. T_imu_lidar must come from TF (node/imu_frame <-
# node/lidar_frame); the parameters below are wrong on purpose (90 deg of yaw, no lever arm), so
# odometry that follows the ground truth shows they were not used.
lidar:
  extrinsic_from_tf: true
  extrinsic_translation: [0.0, 0.0, 0.0]
  extrinsic_rotation: [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
