<?xml version="1.0"?>
<!-- What a real robot runs: euler_angles + control2. Every parameter and topic name is an arg. -->
<launch>
  <arg name="imu_topic" default="imu/data"/>
  <arg name="cmd_vel_topic" default="cmd_vel" doc="where control2 publishes its command"/>
  <arg name="cmd_vel_watch_topic" default="$(arg cmd_vel_topic)" doc="the command the base receives (twist_mux's output), for euler_angles' stand-still hold"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="fix_topic" default="fix" doc="sensor_msgs/NavSatFix, with pose_source gnss"/>
  <arg name="pose_source" default="odom" doc="odom | gnss: where line mode's position comes from (docs/pose_sources.md)"/>
  <arg name="gnss_tilt_correction" default="true" doc="pose_source gnss: the antenna's lever arm taken out with roll and pitch too"/>
  <arg name="gnss_max_sigma" default="0.5" doc="pose_source gnss: fixes with a larger horizontal sigma (m) are refused"/>
  <arg name="speed_policy" default="constant" doc="constant | terrain: the speed scaled down with the slope, roll, slip and roughness (docs/speed_policy.md)"/>
  <arg name="max_roll" default="0.57" doc="the tip-over guard's roll limit, rad (control2's default: the Husky's)"/>
  <arg name="max_pitch" default="0.62" doc="the tip-over guard's pitch limit, rad (control2's default: the Husky's)"/>
  <arg name="e_stop_topic" default="e_stop"/>
  <arg name="mode" default="thesis" doc="thesis | pid | line | listing"/>
  <arg name="speed" default="0.5" doc="m/s; negative drives in reverse"/>
  <arg name="gain" default="0.2"/>
  <arg name="tolerance" default="0.1"/>
  <arg name="deadband" default="1e-5"/>
  <arg name="hold_when_stopped" default="true"/>
  <arg name="distance" default="0.0" doc="m for ~enable and autostart drives; 0 = unlimited"/>
  <arg name="autostart" default="false" doc="true: drive from the first IMU message (the thesis's behaviour); false: idle until ~drive or ~enable"/>
  <arg name="stop_hold" default="0.5" doc="s of zero Twists after every stop, then silence"/>
  <arg name="expected_imu_rate" default="50.0" doc="Hz, for euler_angles' diagnostics"/>
  <arg name="rate" default="50.0"/>
  <arg name="max_angular" default="1.0"/>
  <arg name="sensor_timeout" default="0.2"/>
  <arg name="synchronous_publish" default="false" doc="true only where no subscriber can block (README)"/>
  <arg name="config" default="$(find dynamic_drive)/config/control2.yaml" doc="YAML with the remaining gains"/>
  <arg name="lockstep" default="false" doc="with a simulator in lockstep (sim.launch lockstep:=true)"/>
  <arg name="rviz" default="false" doc="true: rviz with rviz/dynamic_drive.rviz (the robot's own bringup loads robot_description)"/>
  <arg name="rviz_fixed_frame" default="odom" doc="rviz's fixed frame: where control2's line and path live (odometry's frame)"/>
  <arg name="launch_prefix" default="" doc="prefix of both nodes' command lines (sim.launch: chrt --batch 0 when flat out)"/>

  <!-- numpy (imported by every rospy node through genpy) starts an OpenBLAS thread per core that these
       nodes never use: CPU time at every node start. -->
  <env name="OPENBLAS_NUM_THREADS" value="$(optenv OPENBLAS_NUM_THREADS 1)"/>

  <node pkg="dynamic_drive" type="euler_angles" name="euler_angles" output="screen" launch-prefix="$(arg launch_prefix)">
    <remap from="imu/data" to="$(arg imu_topic)"/>
    <remap from="cmd_vel_watch" to="$(arg cmd_vel_watch_topic)"/>
    <param name="deadband" value="$(arg deadband)"/>
    <param name="expected_rate" value="$(arg expected_imu_rate)"/>
    <param name="hold_when_stopped" value="$(arg hold_when_stopped)"/>
    <param name="synchronous_publish" value="$(arg synchronous_publish)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
  </node>

  <node pkg="dynamic_drive" type="control2" name="control2" output="screen" required="false"
        launch-prefix="$(arg launch_prefix)">
    <rosparam command="load" file="$(arg config)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <remap from="odom" to="$(arg odom_topic)"/>
    <remap from="fix" to="$(arg fix_topic)"/>
    <remap from="e_stop" to="$(arg e_stop_topic)"/>
    <param name="pose_source" value="$(arg pose_source)"/>
    <param name="gnss_tilt_correction" value="$(arg gnss_tilt_correction)"/>
    <param name="gnss_max_sigma" value="$(arg gnss_max_sigma)"/>
    <param name="speed_policy" value="$(arg speed_policy)"/>
    <param name="max_roll" value="$(arg max_roll)"/>
    <param name="max_pitch" value="$(arg max_pitch)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="gain" value="$(arg gain)"/>
    <param name="tolerance" value="$(arg tolerance)"/>
    <param name="distance" value="$(arg distance)"/>
    <param name="autostart" value="$(arg autostart)"/>
    <param name="stop_hold" value="$(arg stop_hold)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="max_angular" value="$(arg max_angular)"/>
    <param name="sensor_timeout" value="$(arg sensor_timeout)"/>
    <param name="synchronous_publish" value="$(arg synchronous_publish)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" required="false"
        args="-d $(find dynamic_drive)/rviz/dynamic_drive.rviz -f $(arg rviz_fixed_frame)"/>
</launch>
