<?xml version="1.0"?>
<package format="3">
  <name>dynamic_drive</name>
  <version>0.1.0</version>
  <description>
    Keeps a tracked or differential-drive robot on a straight line over rough, sloped terrain: IMU orientation
    to roll/pitch/yaw (euler_angles), straight-line control (control2: thesis, pid and line modes), a pybullet
    stand-in for Gazebo + Husky with the thesis's worlds, and the thesis's experiment campaign.
  </description>
  <maintainer email="dynamic-drive@example.com">dynamic_drive developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend condition="$ROS_PYTHON_VERSION == 3">python3-setuptools</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_depend>dynamic_reconfigure</build_depend>
  <build_depend>roslaunch</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>actionlib_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>std_srvs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2_msgs</depend>
  <exec_depend>visualization_msgs</exec_depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>dynamic_reconfigure</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <build_depend>angles</build_depend>
  <exec_depend>angles</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-numpy</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-yaml</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-matplotlib</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-tqdm</exec_depend>
  <!-- the coverage planner: shapely 1.7 (Ubuntu 20.04), 1.8 (Debian 12) and 2.x (PyPI) are all supported -->
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-shapely</exec_depend>
  <!-- the simulator's ODE physics (~physics_engine ode) loads libode.so.8: libode8 on Debian 12 and Ubuntu 20.04,
       libode8t64 on Debian 13; libode-dev depends on whichever the release has -->
  <exec_depend>libode-dev</exec_depend>
  <exec_depend>roslib</exec_depend>
  <exec_depend>rospkg</exec_depend>
  <!-- pip packages by their rosdep keys (rosdep install uses pip for them); requirements.txt lists them too. -->
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-pybullet-pip</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-rosbags-pip</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>tf</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>scrot</test_depend>
  <test_depend condition="$ROS_PYTHON_VERSION == 3">python3-collada</test_depend>
  <!-- test_geodesy checks geodesy against it -->
  <test_depend condition="$ROS_PYTHON_VERSION == 3">python3-pymap3d</test_depend>
  <test_depend condition="$ROS_PYTHON_VERSION == 3">python3-pytest-xdist</test_depend>
  <test_depend condition="$ROS_PYTHON_VERSION == 3">python3-pytest</test_depend>
  <test_depend condition="$ROS_PYTHON_VERSION == 3">python3-hypothesis</test_depend>

  <export/>
</package>
