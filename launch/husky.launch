<?xml version="1.0"?>
<!-- dynamic_drive on a Clearpath Husky, under husky_control's names:
     - control2 publishes on twist_mux's "external" input `cmd_vel` (priority 1, timeout 0.5 s), under the
       joystick's `joy_teleop/cmd_vel` (priority 10); twist_mux's `e_stop` lock (priority 255) stops both, and
       control2 ends its drive on it too. Idle, control2 publishes nothing, so it never holds the input.
     - euler_angles watches `husky_velocity_controller/cmd_vel`, the command the base receives (twist_mux's
       output), so a joystick drive never freezes its yaw.
     - IMU `/imu/data`; odometry `/odometry/filtered` (robot_localization's EKF; line mode keeps its line in
       that frame, whatever the EKF's yaw reference).
     Drive with the action: rostopic pub /control2/drive/goal ..., or rosservice call /control2/enable true. -->
<launch>
  <arg name="mode" default="thesis" doc="thesis | pid | line | listing"/>
  <arg name="speed" default="0.5" doc="m/s; negative drives in reverse"/>
  <arg name="gain" default="0.2"/>
  <arg name="tolerance" default="0.1"/>
  <arg name="deadband" default="1e-5"/>
  <arg name="distance" default="0.0" doc="m for ~enable drives; 0 = until disabled"/>
  <arg name="sensor_timeout" default="0.2"/>
  <arg name="stop_hold" default="0.5"/>
  <arg name="autostart" default="false"/>
  <arg name="imu_topic" default="/imu/data"/>
  <arg name="odom_topic" default="/odometry/filtered"/>
  <arg name="fix_topic" default="/navsat/fix" doc="the Husky's navsat driver's fix (pose_source gnss)"/>
  <arg name="pose_source" default="odom" doc="odom | gnss (docs/pose_sources.md)"/>
  <arg name="cmd_vel_topic" default="/cmd_vel" doc="twist_mux's external input"/>
  <arg name="cmd_vel_watch_topic" default="/husky_velocity_controller/cmd_vel" doc="twist_mux's output"/>
  <arg name="e_stop_topic" default="/e_stop" doc="twist_mux's lock"/>
  <arg name="rviz" default="false" doc="true: rviz with the robot (husky_description's robot_description), the line and the path"/>
  <arg name="coverage" default="false" doc="start the coverage node (~plan: a field's coverage plan, docs/coverage.md)"/>
  <arg name="datum" default="" doc="LAT,LON,ALT of odom's origin, for fields in WGS84 (the coverage node's ~datum)"/>

  <include file="$(find dynamic_drive)/launch/control.launch">
    <arg name="mode" value="$(arg mode)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="gain" value="$(arg gain)"/>
    <arg name="tolerance" value="$(arg tolerance)"/>
    <arg name="deadband" value="$(arg deadband)"/>
    <arg name="distance" value="$(arg distance)"/>
    <arg name="sensor_timeout" value="$(arg sensor_timeout)"/>
    <arg name="stop_hold" value="$(arg stop_hold)"/>
    <arg name="autostart" value="$(arg autostart)"/>
    <arg name="imu_topic" value="$(arg imu_topic)"/>
    <arg name="odom_topic" value="$(arg odom_topic)"/>
    <arg name="fix_topic" value="$(arg fix_topic)"/>
    <arg name="pose_source" value="$(arg pose_source)"/>
    <arg name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
    <arg name="cmd_vel_watch_topic" value="$(arg cmd_vel_watch_topic)"/>
    <arg name="e_stop_topic" value="$(arg e_stop_topic)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
  <node if="$(arg coverage)" pkg="dynamic_drive" type="coverage" name="coverage" output="screen">
    <param name="datum" value="$(arg datum)"/>
    <remap from="odom" to="$(arg odom_topic)"/>
    <remap from="drive" to="control2/drive"/>
  </node>
</launch>
