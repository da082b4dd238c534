<?xml version="1.0"?>
<!-- Plays a recorded bag (the simulator's own, a `simulate` tool bag, or `rosbag record`) with
     rosbag play's clock option into the visualizer and rviz, under simulated time.
       roslaunch vehicle_track_dynamics playback.launch bag:=/tmp/run.bag rate:=0.2
     The bag's latched scenario message gives the irregularity drawn into the rails;
     scenario:=FILE is only for a bag without one (e.g. `rosbag record` of other topics). -->
<launch>
  <!-- The nodes advertise the loopback address unless ROS_IP is set (docs/ROS.md, "Security"). -->
  <env name="ROS_IP" value="$(optenv ROS_IP 127.0.0.1)"/>
  <!-- The bag file (absolute path). -->
  <arg name="bag"/>
  <!-- Playback speed relative to the recorded simulation time. -->
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="true"/>
  <arg name="loop" default="false"/>
  <arg name="scenario" default=""/>
  <arg name="motion_scale" default="50"/>
  <arg name="tf_rate_hz" default="50"/>
  <!-- rviz view: vehicle_track (the overview) or cross_section; the cross-section's wheelset. -->
  <arg name="view" default="vehicle_track"/>
  <arg name="cross_section_wheelset" default="1"/>

  <param name="/use_sim_time" value="true"/>

  <!-- An $(eval) must be a whole attribute, so the loop flag is an argument of its own. -->
  <arg name="loop_flag" value="--loop" if="$(arg loop)"/>
  <arg name="loop_flag" value="" unless="$(arg loop)"/>
  <!-- The end of the bag ends the launch (scripts/end_launch says so, without the banner). -->
  <node name="player" pkg="rosbag" type="play" output="screen" required="true"
        launch-prefix="$(find vehicle_track_dynamics)/scripts/end_launch --what='playback of $(arg bag)' --"
        args="--clock --rate=$(arg rate) $(arg loop_flag) $(arg bag)"/>

  <group ns="vehicle_track">
    <node name="visualizer" pkg="vehicle_track_dynamics" type="visualizer" output="screen">
      <param name="scenario" value="$(arg scenario)"/>
      <param name="motion_scale" value="$(arg motion_scale)"/>
      <param name="tf_rate_hz" value="$(arg tf_rate_hz)"/>
      <param name="cross_section/wheelset" value="$(arg cross_section_wheelset)"/>
    </node>
  </group>

  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz"
        args="-d $(find vehicle_track_dynamics)/config/rviz/$(arg view).rviz"/>
</launch>
