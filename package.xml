<?xml version="1.0"?>
<package format="2">
  <name>pointwise_lio</name>
  <version>0.1.0</version>
  <description>
    Point-wise LiDAR-inertial odometry: a manifold EKF that fuses every LiDAR point and every
    IMU sample at its own timestamp, with IMU saturation handling and an incremental k-d tree map.
  </description>
  <maintainer email="maintainers@pointwise-lio.invalid">pointwise_lio maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rviz</exec_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>rosbag</depend>
  <depend>topic_tools</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>eigen</depend>
  <depend>libceres-dev</depend>
  <depend>geographiclib</depend>

  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
