# Cases of the bag regression suite (test/regression/bags, docs/REGRESSION.md).
#
# simulated: each case is written as a .bag by the simulator (scripts/simulate with `simulate`
#   below, plus --seed N and --output), one recording per seed, cached in the build tree, and
#   replayed through the offline runner's library with config/<setup>.yaml plus what a user of
#   that setup knows (topics, nominal extrinsic, datasheet ranges and units: the user-known keys
#   of the recording's pointwise_lio.yaml; never the IMU noise or the clock offset it drew).
#   ground_truth.tum only scores the output. One case per supported setup and message layout.
# real: clips of the shared data folder (data/real, found beside the checkout or through
#   PWLIO_SHARED; a missing clip fails in CI), replayed the same way; their counts and point-time
#   layout are checked (they are too short to score a trajectory).
# The figures each case is held to are in test/regression/baseline.yaml: after changing this
# file, run `scripts/test --update-baseline` and commit both with the reason.
simulated:
  - name: handheld_os1_64
    about: Ouster OS1-64 (ouster_ros PointCloud2, t uint32 ns) handheld in the campus, jittery IMU stamps
    setup: ouster_os1
    simulate: --scene campus --trajectory handheld --lidar ouster_os1_64 --columns 512 --duration 20 --imu-jitter 0.0005 --compression lz4
    seeds: [1, 2, 3, 4, 5]

  - name: legged_vlp16_xyzir
    about: Spot + VLP-16 (velodyne XYZIR, no time field) + VectorNav trotting in the warehouse (simulator defaults, legged_vibrating IMU, calibration errors, clutter, movers)
    setup: spot_vlp16_vectornav
    simulate: --scene warehouse --trajectory legged --lidar velodyne_vlp16 --duration 30 --no-time-field --compression lz4
    seeds: [1, 2, 3, 4, 5]

  - name: legged_vlp16_xyz_only
    about: Spot's custom driver, x y z only (no ring, no time), VectorNav mounted upside down and yawed 90 deg
    setup: spot_vlp16_vectornav
    simulate: --scene warehouse --trajectory legged --lidar velodyne_vlp16 --duration 30 --cloud-fields xyz --imu-mount upside_down_yaw90 --compression lz4
    requires_option: --cloud-fields
    seeds: [1, 2, 3, 4, 5]

  - name: corridor_vlp16_xyzirt
    about: VLP-16 (velodyne XYZIRT, time float32 s) handheld in the degenerate corridor
    setup: velodyne_vlp16
    simulate: --scene corridor --trajectory handheld --lidar velodyne_vlp16 --duration 40 --compression lz4
    seeds: [1, 2, 3, 4, 5]

  - name: drone_avia_pointcloud2
    about: Livox Avia (livox_ros_driver2 PointCloud2, absolute ns) on a drone over the campus, accel in g
    setup: livox_avia
    simulate: --scene campus --trajectory drone --lidar livox_avia --accel-in-g --duration 30 --compression lz4
    seeds: [1, 2, 3, 4, 5]

  - name: handheld_mid360_custom_msg
    about: Livox Mid-360 (livox_ros_driver2/CustomMsg) handheld in the warehouse, accel in g, IMU dropouts
    setup: livox_mid360
    simulate: --scene warehouse --trajectory handheld --lidar livox_mid360 --accel-in-g --livox-custom-msg --imu-dropout 0.002 --duration 30 --compression lz4
    seeds: [1, 2, 3, 4, 5]

  - name: aggressive_avia_custom_msg
    about: Livox Avia (livox_ros_driver/CustomMsg) spun to 60 rad/s, gyro clipped at 35 rad/s, accelerometer saturating
    setup: livox_avia
    simulate: --scene campus --trajectory aggressive --lidar livox_avia --accel-in-g --gyro-range 35 --livox-custom-msg --livox-driver 1 --duration 30 --compression lz4
    seeds: [1, 2, 3, 4, 5]

  - name: legged_stand_then_trot_100hz
    about: Spot stands 2 s, then trots (issue 17); VLP-16 XYZIRT, a 100 Hz vibrating IMU, the start must not jump
    setup: spot_vlp16_vectornav
    simulate: --scene campus --trajectory legged --lidar velodyne_vlp16 --static-start 2 --imu-rate 100 --duration 30 --compression lz4
    seeds: [1, 2, 3]

# The case and seed test/ros/bag_live.test also replays live (roslaunch + rosbag play).
live:
  case: handheld_os1_64
  seed: 1

real:
  - name: real_os1_64_driver_2scans
    about: ouster_ros driver layout (point_step 48); IMU on the sensor clock, clouds on Unix time
    clip: ouster/os1_64_driver_2scans.bag
    setup: ouster_os1
    set: [imu_topic=/os1_cloud_node/imu, lidar_topic=/os1_cloud_node/points, time_source=receive, init/static_duration=0.1]
  - name: real_os0_32_1scan
    about: ouster-sdk layout (point_step 32), 32 x 1024
    clip: ouster/os0_32_1scan.bag
    setup: ouster_os1
    set: [imu_topic=/os_cloud_node/imu, lidar_topic=/os_cloud_node/points, init/static_duration=0.05]
  - name: real_os0_128_1scan
    about: ouster-sdk layout, 128 x 1024
    clip: ouster/os0_128_1scan.bag
    setup: ouster_os1
    set: [imu_topic=/os_cloud_node/imu, lidar_topic=/os_cloud_node/points, init/static_duration=0.05]
  - name: real_os2_128_1scan
    about: ouster-sdk layout, OS2-128
    clip: ouster/os2_128_1scan.bag
    setup: ouster_os1
    set: [imu_topic=/os_cloud_node/imu, lidar_topic=/os_cloud_node/points, init/static_duration=0.05]
  - name: real_os1_128_3scans
    about: ouster-sdk layout, OS1-128, 3 scans
    clip: ouster/os1_128_3scans.bag
    setup: ouster_os1
    set: [imu_topic=/os_cloud_node/imu, lidar_topic=/os_cloud_node/points, init/static_duration=0.05]
