"""The rospy nodes: thin adapters around the ROS-free cores, one per executable in scripts/, each with main();
common.py holds the rospy helpers they share."""
