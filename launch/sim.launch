<?xml version="1.0"?>
<!-- The thesis's Gazebo + Husky setup in pybullet: the simulator, and either the controller (the thesis's
     "Code": mode thesis, pid or line) or a constant cmd_vel (its "Teleop": mode teleop). Everything runs on
     the simulator's /clock. -->
<launch>
  <arg name="world" default="empty" doc="empty | agriculture | inspection | synthetic_agriculture | synthetic_inspection"/>
  <arg name="location" default="" doc="start location of the world (empty: its first)"/>
  <arg name="start_pose" default="" doc="x,y,yaw to start from instead of the location's pose (its run stays)"/>
  <arg name="robot" default="husky" doc="husky | turtlebot3 | tracked"/>
  <arg name="gui" default="false" doc="the pybullet window"/>
  <arg name="rviz" default="false" doc="rviz: the robot model, TF, the terrain, control2's line and path, the IMU's frame"/>
  <arg name="coverage" default="false" doc="start the coverage node (~plan, ~cover: docs/coverage.md); control2 then waits for goals"/>
  <arg name="autostart" default="$(eval not arg('coverage'))" doc="control2 drives from the start (the thesis's runs); false: it waits for goals (~drive, the coverage node's)"/>
  <arg name="real_time_factor" default="1.0" doc="1 = real time, 0 = as fast as possible"/>
  <arg name="speed" default="0.5" doc="m/s; negative drives in reverse"/>
  <arg name="mode" default="thesis" doc="thesis | pid | line | listing: euler_angles + control2 (Code); teleop: a constant cmd_vel"/>
  <arg name="gain" default="0.2"/>
  <arg name="deadband" default="1e-5"/>
  <arg name="distance" default="0.0" doc="m to drive, then stop (0 = unlimited)"/>
  <arg name="duration" default="0.0" doc="sim s after which the simulator stops (0 = never)"/>
  <arg name="end_distance" default="0.0" doc="m along the start line after which the simulator stops (0 = never)"/>
  <arg name="end_on_stop" default="" doc="control2 stop reasons (e.g. distance_reached) after which the simulator stops (empty = never)"/>
  <arg name="teleop_duration" default="0.0" doc="Teleop: sim s to drive, then zero Twists (0 = forever)"/>
  <arg name="max_linear" default="0.0" doc="drive controller limit, m/s; 0 = the robot's own (husky_control: 1.0)"/>
  <arg name="seed" default="0"/>
  <arg name="pose_source" default="odom" doc="control2's position: odom (odometry/filtered, the Husky's EKF), gnss (navsat/fix from the gnss receiver, odometry/filtered between fixes) or ground_truth (odometry/ground_truth: no robot has it; for comparison only)"/>
  <arg name="gnss_tilt_correction" default="true" doc="control2 with pose_source gnss: the mast's lean taken out with roll and pitch"/>
  <arg name="speed_policy" default="constant" doc="control2's speed: constant (the thesis's) or terrain (docs/speed_policy.md)"/>
  <arg name="max_roll" default="0.57" doc="control2's tip-over guard, rad (its default: the Husky's; the campaign gives the tracked robot its own)"/>
  <arg name="max_pitch" default="0.62" doc="control2's tip-over guard, rad (its default: the Husky's)"/>
  <arg name="gnss_max_sigma" default="0.5" doc="control2 with pose_source gnss: fixes with a larger horizontal sigma (m) are refused (sps's is 1.27 m)"/>
  <arg name="gnss" default="rtk" doc="navsat/fix's receiver: rtk | float | sps (a u-blox F9P's solutions) | none (docs/pose_sources.md)"/>
  <arg name="clock_rate" default="100.0" doc="/clock messages per sim second"/>
  <arg name="odom_rate" default="50.0" doc="odometry and tf messages per sim second"/>
  <arg name="imu_rate" default="50.0" doc="imu/data messages per sim second"/>
  <arg name="physics_rate" default="0" doc="physics steps per sim second; 0 = the world's own (its Gazebo world's step)"/>
  <arg name="physics_engine" default="bullet" doc="bullet (pybullet) | ode (the Open Dynamics Engine, contacts as Gazebo's; docs/physics.md)"/>
  <arg name="control_rate" default="50.0" doc="control2's timer rate, Hz"/>
  <arg name="lockstep_teleop_rate" default="$(arg control_rate)" doc="the Teleop's rate in lockstep (it ticks with the simulator)"/>
  <arg name="sensor_timeout" default="0.5" doc="control2's stale-input stop, sim s (control.launch: 0.2; flat out
       at 20x real time, 0.2 s of sim time is 10 ms of wall time: a scheduling hiccup)"/>
  <arg name="lockstep" default="false" doc="true: the simulator and the driving node (control2 or Teleop) advance in lockstep, each tick's command before the next step: the same seed gives the same run (needs imu_rate = odom_rate = clock_rate = control_rate)"/>
  <arg name="sync_topics" default="euler_angles" doc="stamped topics the simulator waits for when it runs ahead"/>
  <arg name="max_lag" default="0.1" doc="sim s the simulator may run ahead of cmd_vel and sync_topics"/>
  <arg name="start_timeout" default="10.0" doc="wall s to hold t = 0 until the nodes (and the recorder) are connected"/>
  <arg name="record" default="" doc="bag path to record the run to (empty = none)"/>
  <arg name="trajectory_file" default="" doc="CSV the simulator writes the ground truth to at the end (empty = none)"/>
  <arg name="yaw_rate_bias" default="0.0" doc="rad/s of track difference added to the robot's own (docs/worlds.md)"/>
  <arg name="traction_asymmetry" default="0.0"/>
  <arg name="traction_noise" default="0.0" doc="1 s correlated traction asymmetry, 1 sigma (Monte Carlo's: ours, Gazebo has none)"/>
  <!-- Flat out, the simulator is the bottleneck, and each message it sends wakes a node, which Linux puts on
       the simulator's own core and lets preempt it. SCHED_BATCH nodes never preempt on wakeup (they wait for
       the other core or the next tick): docs/pacing.md. -->
  <arg name="batch_nodes" default="$(eval float(arg('real_time_factor')) == 0)"
       doc="run every node but the simulator SCHED_BATCH (default: when real_time_factor is 0)"/>
  <arg name="node_launch_prefix" default="$(eval 'chrt --batch 0' if arg('batch_nodes') else '')"
       doc="prefix of every node but the simulator (default: chrt --batch 0 if batch_nodes)"/>
  <arg name="sim_cpus" default="" doc="CPU list (taskset -c) for the simulator alone, e.g. 0; start roslaunch on
       the other CPUs (taskset -c 1 roslaunch ...) so that no other process of the graph runs there (docs/pacing.md)"/>

  <param name="/use_sim_time" value="true"/>

  <!-- numpy (imported by every rospy node through genpy) starts an OpenBLAS thread per core that these
       nodes never use: CPU time at every node start. -->
  <env name="OPENBLAS_NUM_THREADS" value="$(optenv OPENBLAS_NUM_THREADS 1)"/>

  <node pkg="dynamic_drive" type="pybullet_sim" name="pybullet_sim" output="screen" required="true"
        launch-prefix="$(eval ('taskset -c ' + str(arg('sim_cpus'))) if str(arg('sim_cpus')) else '')">
    <param name="world" value="$(arg world)"/>
    <param name="location" value="$(arg location)"/>
    <param name="start_pose" value="$(arg start_pose)"/>
    <param name="robot" value="$(arg robot)"/>
    <param name="gui" value="$(arg gui)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="clock_rate" value="$(arg clock_rate)"/>
    <param name="odom_rate" value="$(arg odom_rate)"/>
    <param name="imu_rate" value="$(arg imu_rate)"/>
    <param name="physics_rate" value="$(arg physics_rate)"/>
    <param name="physics_engine" value="$(arg physics_engine)"/>
    <param name="sync_topics" value="$(arg sync_topics)"/>
    <param name="max_lag" value="$(arg max_lag)"/>
    <param name="start_timeout" value="$(arg start_timeout)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="lockstep_rate" value="$(arg control_rate)"/>
    <param name="trajectory_file" value="$(arg trajectory_file)"/>
    <param name="gnss" value="$(arg gnss)"/>
    <!-- imu/data: euler_angles; control2's odometry (ground truth with pose_source ground_truth), or ground
         truth for the Teleop node when it drives a distance; each plus rosbag record if recording -->
    <param name="wait_for_subscribers" value="$(eval (
        'imu/data:{},odometry/ground_truth:{}'.format(1 + (1 if arg('record') else 0),
            (1 if arg('mode') == 'teleop' and float(arg('distance')) > 0 else 0)
            + (1 if arg('mode') != 'teleop' and arg('pose_source') == 'ground_truth' else 0)
            + (1 if arg('record') else 0))
        + (',odometry/filtered:1' if arg('mode') != 'teleop' and arg('pose_source') != 'ground_truth' else '')
        ).replace(',odometry/ground_truth:0', ''))"/>
    <param name="max_linear" value="$(arg max_linear)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="end_distance" value="$(arg end_distance)"/>
    <param name="end_on_stop" value="$(arg end_on_stop)"/>
    <remap from="drive_state" to="control2/state"/>
    <param name="yaw_rate_bias" value="$(arg yaw_rate_bias)"/>
    <param name="traction_asymmetry" value="$(arg traction_asymmetry)"/>
    <param name="traction_noise" value="$(arg traction_noise)"/>
  </node>

  <include if="$(eval arg('mode') != 'teleop')" file="$(find dynamic_drive)/launch/control.launch">
    <arg name="mode" value="$(arg mode)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="gain" value="$(arg gain)"/>
    <arg name="deadband" value="$(arg deadband)"/>
    <arg name="distance" value="$(arg distance)"/>
    <arg name="autostart" value="$(arg autostart)"/>
    <arg name="expected_imu_rate" value="$(arg imu_rate)"/>
    <arg name="odom_topic" value="$(eval 'odometry/ground_truth' if arg('pose_source') == 'ground_truth' else 'odometry/filtered')"/>
    <arg name="fix_topic" value="navsat/fix"/>
    <arg name="gnss_tilt_correction" value="$(arg gnss_tilt_correction)"/>
    <arg name="gnss_max_sigma" value="$(arg gnss_max_sigma)"/>
    <arg name="speed_policy" value="$(arg speed_policy)"/>
    <arg name="max_roll" value="$(arg max_roll)"/>
    <arg name="max_pitch" value="$(arg max_pitch)"/>
    <arg name="pose_source" value="$(eval 'gnss' if arg('pose_source') == 'gnss' else 'odom')"/>
    <arg name="rate" value="$(arg control_rate)"/>
    <arg name="sensor_timeout" value="$(arg sensor_timeout)"/>
    <arg name="synchronous_publish" value="true"/>
    <arg name="launch_prefix" value="$(arg node_launch_prefix)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
  </include>

  <group if="$(eval arg('mode') == 'teleop')">
    <node pkg="dynamic_drive" type="constant_cmd_vel" name="teleop" output="screen"
          launch-prefix="$(arg node_launch_prefix)">
      <param name="speed" value="$(arg speed)"/>
      <param name="duration" value="$(arg teleop_duration)"/>
      <param name="distance" value="$(arg distance)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <!-- in lockstep the Teleop ticks with the simulator at the control rate -->
      <param if="$(arg lockstep)" name="rate" value="$(arg lockstep_teleop_rate)"/>
      <remap from="odom" to="odometry/ground_truth"/>
    </node>
    <!-- euler_angles runs in Teleop too, so both kinds of run record the same topics. -->
    <node pkg="dynamic_drive" type="euler_angles" name="euler_angles" output="screen"
          launch-prefix="$(arg node_launch_prefix)">
      <param name="deadband" value="$(arg deadband)"/>
      <param name="synchronous_publish" value="true"/>
      <param name="lockstep" value="$(arg lockstep)"/>
    </node>
  </group>

  <!-- Coverage plans on request and drives them through control2, fields in odom's frame on level ground (no
       ~datum: the simulator's datum is the world's origin, not odom's, which is where the robot started). -->
  <node if="$(arg coverage)" pkg="dynamic_drive" type="coverage" name="coverage" output="screen">
    <remap from="odom" to="$(eval 'odometry/ground_truth' if arg('pose_source') == 'ground_truth' else 'odometry/filtered')"/>
    <remap from="drive" to="control2/drive"/>
  </node>

  <!-- rviz: the robot's model (the simulator's own URDF) through robot_state_publisher; the simulator owns
       world -> odom -> base_link and the sensors' mounts. -->
  <group if="$(arg rviz)">
    <param name="robot_description" textfile="$(find dynamic_drive)/urdf/$(arg robot).urdf"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
    <node pkg="rviz" type="rviz" name="rviz" required="false" args="-d $(find dynamic_drive)/rviz/dynamic_drive.rviz"/>
  </group>

  <node if="$(eval arg('record') != '')" pkg="rosbag" type="record" name="record" output="log"
        launch-prefix="$(arg node_launch_prefix)"
        args="-O $(arg record) /imu/data /cmd_vel /euler_angles /yaw_initial /control2/state /control2/slip /odometry/ground_truth /odometry/filtered /navsat/fix /pybullet_sim/start_pose"/>
</launch>
