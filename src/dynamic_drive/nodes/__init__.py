"""Thin rospy adapters around the ROS-free cores. Each module has ``main()``; scripts/ calls it."""
