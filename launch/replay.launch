<?xml version="1.0"?>
<!-- A recording played into the real nodes: rosbag play (with its clock option) drives /clock (use_sim_time), euler_angles and
     control2 run as on the robot (control2 with ~autostart: it drives from the first IMU message), and whatever
     outputs the nodes recorded in the bag are played aside under /recorded/ so that they never mix with the
     live ones. The offline twin, with no master: `rosrun dynamic_drive replay_bag BAG` (README). -->
<launch>
  <arg name="bag" doc="the recording (ROS 1 .bag; several: space-separated paths)"/>
  <arg name="rate" default="1.0" doc="playback speed factor (rosbag play -r)"/>
  <arg name="start" default="0" doc="s into the bag to start from (rosbag play -s)"/>
  <arg name="delay" default="2" doc="s to wait for the nodes before playing (rosbag play -d)"/>
  <arg name="imu_topic" default="/imu/data"/>
  <arg name="odom_topic" default="/odom"/>
  <arg name="cmd_topic" default="/cmd_vel" doc="the command the base received in the recording: euler_angles' stand-still hold watches it"/>
  <arg name="e_stop_topic" default="/e_stop"/>
  <arg name="live_cmd_topic" default="/replay/cmd_vel" doc="where the live control2 publishes (not the recorded command's topic)"/>
  <arg name="mode" default="thesis" doc="thesis | pid | line | listing"/>
  <arg name="speed" default="0.5"/>
  <arg name="gain" default="0.2"/>
  <arg name="tolerance" default="0.1"/>
  <arg name="rate_hz" default="50.0" doc="control2's ~rate"/>
  <arg name="sensor_timeout" default="0.2"/>
  <arg name="config" default="$(find dynamic_drive)/config/control2.yaml"/>
  <arg name="record" default="" doc="a path: rosbag record the live outputs there"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="player" required="true" output="screen"
        args="--clock -d $(arg delay) -r $(arg rate) -s $(arg start) $(arg bag)
              /euler_angles:=/recorded/euler_angles /yaw_initial:=/recorded/yaw_initial
              /control2/state:=/recorded/control2/state /diagnostics:=/recorded/diagnostics"/>

  <include file="$(find dynamic_drive)/launch/control.launch">
    <arg name="imu_topic" value="$(arg imu_topic)"/>
    <arg name="odom_topic" value="$(arg odom_topic)"/>
    <arg name="e_stop_topic" value="$(arg e_stop_topic)"/>
    <arg name="cmd_vel_topic" value="$(arg live_cmd_topic)"/>
    <arg name="cmd_vel_watch_topic" value="$(arg cmd_topic)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="gain" value="$(arg gain)"/>
    <arg name="tolerance" value="$(arg tolerance)"/>
    <arg name="rate" value="$(arg rate_hz)"/>
    <arg name="sensor_timeout" value="$(arg sensor_timeout)"/>
    <arg name="autostart" value="true"/>
    <arg name="config" value="$(arg config)"/>
  </include>

  <node if="$(eval record != '')" pkg="rosbag" type="record" name="recorder"
        args="-O $(arg record) /euler_angles /yaw_initial /control2/state $(arg live_cmd_topic)"/>
</launch>
