<?xml version="1.0"?>
<!-- Spot with a Velodyne VLP-16 (no per-point time) and a VectorNav VN-100.
     roslaunch pointwise_lio spot_vlp16_vectornav.launch [mode:=nodelet] [imu_topic:=...] [lidar_topic:=...]
       [output_dir:=DIR] [backend:=true] [use_sim_time:=true] [rviz:=true]
     Parameters: config/spot_vlp16_vectornav.yaml (docs/sensors/spot_vlp16_vectornav.md). -->
<launch>
  <arg name="imu_topic" default="" doc="empty: /vectornav/IMU from config/spot_vlp16_vectornav.yaml or extra_params"/>
  <arg name="lidar_topic" default="" doc="empty: /velodyne_points from config/spot_vlp16_vectornav.yaml or extra_params"/>
  <arg name="mode" default="node" doc="node | nodelet"/>
  <arg name="manager" default="pointwise_lio_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="extra_params" default="" doc="parameter file loaded after the setup config"/>
  <arg name="output_dir" default="" doc="save map.pcd and trajectory.tum here on shutdown"/>
  <arg name="backend" default="" doc="true: loop closure + pose graph (empty: from the config)"/>
  <arg name="gps_topic" default="" doc="NavSatFix topic of the back-end (empty: config)"/>
  <arg name="use_sim_time" default="false"/>
  <arg name="rviz" default="false"/>

  <include file="$(find pointwise_lio)/launch/lio.launch">
    <arg name="config" value="$(find pointwise_lio)/config/spot_vlp16_vectornav.yaml"/>
    <arg name="extra_params" value="$(arg extra_params)"/>
    <arg name="imu_topic" value="$(arg imu_topic)"/>
    <arg name="lidar_topic" value="$(arg lidar_topic)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="$(arg start_manager)"/>
    <arg name="output_dir" value="$(arg output_dir)"/>
    <arg name="backend" value="$(arg backend)"/>
    <arg name="gps_topic" value="$(arg gps_topic)"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="rviz_config" value="$(find pointwise_lio)/rviz/spot.rviz"/>
  </include>
</launch>
