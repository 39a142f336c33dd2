"""dynamic_drive: keep a tracked or skid-steer robot on a straight line over rough, sloped terrain.

ROS-free cores (importable without rospy): :mod:`angles`, :mod:`orientation`, :mod:`heading_control`,
:mod:`params`, :mod:`kinematic`, :mod:`simulation`, :mod:`analysis`. ROS adapters live in :mod:`nodes`.
"""
__version__ = "0.1.0"
