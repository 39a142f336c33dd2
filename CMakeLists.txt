cmake_minimum_required(VERSION 3.0.2)
project(dynamic_drive)

find_package(catkin REQUIRED COMPONENTS
  actionlib_msgs
  diagnostic_msgs
  dynamic_reconfigure
  geometry_msgs
  message_generation
  nav_msgs
  rosgraph_msgs
  sensor_msgs
  std_msgs
  std_srvs
  tf2_msgs
)

# Must come before message generation so the generated msg module merges into our Python package.
catkin_python_setup()

add_message_files(FILES
  ControllerState.msg
  EulerAngles.msg
  SlipEstimate.msg
)
add_service_files(FILES
  PlanCoverage.srv
)
add_action_files(DIRECTORY action FILES
  CoverArea.action
  DriveStraight.action
)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs nav_msgs std_msgs)

generate_dynamic_reconfigure_options(cfg/Control2.cfg)

catkin_package(CATKIN_DEPENDS
  actionlib_msgs
  diagnostic_msgs
  geometry_msgs
  message_runtime
  nav_msgs
  rosgraph_msgs
  sensor_msgs
  std_msgs
  std_srvs
  tf2_msgs
)

catkin_install_python(PROGRAMS
  scripts/euler_angles
  scripts/control2
  scripts/constant_cmd_vel
  scripts/pybullet_sim
  scripts/experiments
  scripts/record_golden
  scripts/replay_bag
  scripts/plan_coverage
  scripts/coverage
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(DIRECTORY config launch rviz urdf worlds
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)
  roslaunch_add_file_check(launch)
  file(GLOB DYNAMIC_DRIVE_ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} test/nodes/*.test)
  foreach(test_file ${DYNAMIC_DRIVE_ROSTESTS})
    add_rostest(${test_file})
  endforeach()
endif()
