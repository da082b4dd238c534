<?xml version="1.0"?>
<!-- Runs a scenario with the simulator node, the visualizer (TF and markers) and optionally rviz.
     Starts a ROS master when none runs (roslaunch's own behaviour). Ends, with every node, when
     the scenario ends: scripts/end_launch says what finished and stops the launch; a failing
     simulator (it is required) stops it with roslaunch's banner. Parameters: docs/ROS.md.
       roslaunch vehicle_track_dynamics simulate.launch method:=direct duration_s:=5 rviz:=true
       roslaunch vehicle_track_dynamics simulate.launch record:=true bag:=/tmp/run.bag
         real_time_factor:=0 overrides:="{speed_kmh: 200, irregularity: {wavelength_m: 30}}" -->
<launch>
  <!-- The nodes advertise the loopback address unless ROS_IP is set (docs/ROS.md, "Security"). -->
  <env name="ROS_IP" value="$(optenv ROS_IP 127.0.0.1)"/>
  <!-- Scenario file (YAML, docs/PARAMETERS.md). -->
  <arg name="scenario" default="$(find vehicle_track_dynamics)/config/scenarios/periodic_alignment.yaml"/>
  <!-- Simulated seconds per wall second: 1 real time, k > 1 faster, 0 as fast as possible. -->
  <arg name="real_time_factor" default="1.0"/>
  <!-- Scenario overrides: duration_s (s) and solver.method (direct | conventional | wlse);
       empty keeps the scenario's value. -->
  <arg name="duration_s" default=""/>
  <arg name="method" default=""/>
  <!-- Any further scenario keys as a YAML map, e.g. "{speed_kmh: 200, solver: {relaxation: 0.5}}". -->
  <arg name="overrides" default="{}"/>
  <!-- Restart the scenario at its end instead of exiting. -->
  <arg name="loop" default="false"/>
  <!-- The node's own lossless recording (rosbag C++ API) at bag_rate_hz per simulated second. -->
  <arg name="record" default="false"/>
  <arg name="bag" default="$(env HOME)/.ros/vehicle_track.bag"/>
  <arg name="bag_rate_hz" default="2000"/>
  <arg name="lz4" default="false"/>
  <!-- Live topic rates, per simulated second (Hz). -->
  <arg name="wheelsets_rate_hz" default="100"/>
  <arg name="contacts_rate_hz" default="100"/>
  <arg name="vehicle_rate_hz" default="100"/>
  <arg name="solver_rate_hz" default="10"/>
  <!-- Visualisation: the visualizer node (TF, markers) and rviz. -->
  <arg name="visualize" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="motion_scale" default="50"/>
  <arg name="tf_rate_hz" default="50"/>
  <!-- rviz view: vehicle_track (the overview) or cross_section (one wheelset's wheel and rail
       profiles); the wheelset drawn in the cross-section (1 = leading). -->
  <arg name="view" default="vehicle_track"/>
  <arg name="cross_section_wheelset" default="1"/>
  <!-- ROS time follows the simulator's /clock (as with Gazebo); false keeps wall time. -->
  <arg name="use_sim_time" default="true"/>
  <arg name="ns" default="vehicle_track"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <!-- What end_launch reports as the run's outputs (an $(eval) must be a whole attribute). -->
  <arg name="outputs" value="bag $(arg bag)" if="$(arg record)"/>
  <arg name="outputs" value="none recorded (record:=true writes a bag)" unless="$(arg record)"/>

  <group ns="$(arg ns)">
    <node name="simulator" pkg="vehicle_track_dynamics" type="simulator" output="screen"
          required="true"
          launch-prefix="$(find vehicle_track_dynamics)/scripts/end_launch --what='the scenario $(arg scenario)' --outputs='$(arg outputs)' --">
      <param name="scenario" value="$(arg scenario)"/>
      <param name="real_time_factor" value="$(arg real_time_factor)"/>
      <param name="loop" value="$(arg loop)"/>
      <param name="record" value="$(arg record)"/>
      <param name="bag" value="$(arg bag)"/>
      <param name="bag_rate_hz" value="$(arg bag_rate_hz)"/>
      <param name="bag_lz4" value="$(arg lz4)"/>
      <param name="wheelsets_rate_hz" value="$(arg wheelsets_rate_hz)"/>
      <param name="contacts_rate_hz" value="$(arg contacts_rate_hz)"/>
      <param name="vehicle_rate_hz" value="$(arg vehicle_rate_hz)"/>
      <param name="solver_rate_hz" value="$(arg solver_rate_hz)"/>
      <!-- Scenario overrides are private parameters named like the keys, '/' for '.'. -->
      <param if="$(eval duration_s != '')" name="duration_s" value="$(arg duration_s)"/>
      <param if="$(eval method != '')" name="solver/method" value="$(arg method)"/>
      <rosparam subst_value="true">$(arg overrides)</rosparam>
    </node>

    <node if="$(arg visualize)" name="visualizer" pkg="vehicle_track_dynamics" type="visualizer"
          output="screen">
      <!-- Takes the simulator's scenario and overrides, to draw the irregularity in the rails. -->
      <param name="simulator" value="simulator"/>
      <param name="motion_scale" value="$(arg motion_scale)"/>
      <param name="tf_rate_hz" value="$(arg tf_rate_hz)"/>
      <param name="cross_section/wheelset" value="$(arg cross_section_wheelset)"/>
    </node>
  </group>

  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz"
        args="-d $(find vehicle_track_dynamics)/config/rviz/$(arg view).rviz"/>
</launch>
