find_package(catkin REQUIRED COMPONENTS
  roscpp nodelet pluginlib sensor_msgs nav_msgs geometry_msgs std_msgs std_srvs
  tf2_ros tf2_eigen rosbag topic_tools diagnostic_updater diagnostic_msgs message_generation)

add_service_files(DIRECTORY srv FILES SaveMap.srv SaveTrajectory.srv)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pointwise_lio_core pointwise_lio_ros
  CATKIN_DEPENDS roscpp nodelet sensor_msgs nav_msgs geometry_msgs std_msgs std_srvs tf2_ros
                 rosbag topic_tools diagnostic_updater message_runtime
  DEPENDS EIGEN3)
