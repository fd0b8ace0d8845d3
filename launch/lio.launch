<?xml version="1.0"?>
<!-- pointwise_lio on any setup: every per-setup launch file includes this one.
     mode: "node" (standalone process) or "nodelet" (loaded into a nodelet manager, started here
     unless start_manager is false). Parameters: the setup's config file, then extra_params
     (e.g. the pointwise_lio.yaml a simulated recording ships), then the topic and output
     arguments below (empty = keep the files' values); backend:=true turns the back-end on. -->
<launch>
  <arg name="config" default="$(find pointwise_lio)/config/demo.yaml"
       doc="setup parameter file (nested YAML)"/>
  <arg name="extra_params" default="" doc="optional parameter file loaded after config"/>
  <arg name="imu_topic" default="" doc="sensor_msgs/Imu topic (empty: from the config)"/>
  <arg name="lidar_topic" default="" doc="PointCloud2 / Livox CustomMsg topic (empty: config)"/>
  <arg name="output_dir" default="" doc="save map.pcd and trajectory.tum here on shutdown"/>
  <arg name="backend" default="" doc="true: loop closure + pose graph (empty: from the config)"/>
  <arg name="gps_topic" default="" doc="NavSatFix topic of the back-end (empty: config)"/>
  <arg name="mode" default="node" doc="node | nodelet"/>
  <arg name="manager" default="pointwise_lio_manager" doc="nodelet manager name (mode nodelet)"/>
  <arg name="start_manager" default="true" doc="start the nodelet manager here (mode nodelet)"/>
  <arg name="node_name" default="pointwise_lio"/>
  <arg name="use_sim_time" default="false" doc="true when playing a bag with rosbag play --clock"/>
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" default="$(find pointwise_lio)/rviz/odometry.rviz"/>
  <arg name="output" default="screen"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <!-- Private parameters of the node or nodelet, whichever runs. -->
  <rosparam command="load" file="$(arg config)" ns="$(arg node_name)" subst_value="true"/>
  <rosparam command="load" file="$(arg extra_params)" ns="$(arg node_name)"
            if="$(eval extra_params != '')"/>
  <param name="$(arg node_name)/imu_topic" value="$(arg imu_topic)"
         if="$(eval imu_topic != '')"/>
  <param name="$(arg node_name)/lidar_topic" value="$(arg lidar_topic)"
         if="$(eval lidar_topic != '')"/>
  <param name="$(arg node_name)/node/output_dir" value="$(arg output_dir)"
         if="$(eval output_dir != '')"/>
  <param name="$(arg node_name)/backend/enable" value="$(arg backend)"
         if="$(eval backend != '')"/>
  <param name="$(arg node_name)/node/gps_topic" value="$(arg gps_topic)"
         if="$(eval gps_topic != '')"/>

  <node if="$(eval mode == 'node')" pkg="pointwise_lio" type="lio_node" name="$(arg node_name)"
        output="$(arg output)" required="false"/>

  <group if="$(eval mode == 'nodelet')">
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
          args="manager" output="$(arg output)"/>
    <node pkg="nodelet" type="nodelet" name="$(arg node_name)"
          args="load pointwise_lio/LioNodelet $(arg manager)" output="$(arg output)"/>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
