"""dynamic_drive: keep a tracked or skid-steer robot on a straight line over rough, sloped terrain.

ROS-free cores (importable without rospy): :mod:`orientation` (euler_angles), :mod:`heading_control` (control2),
:mod:`teleop`, :mod:`pipeline`, :mod:`frames`, :mod:`geometry`, :mod:`markers`, :mod:`params`; the packages
:mod:`simulation` (the pybullet world, its robots, sensors and pacing), :mod:`replay` (bags through the cores)
and :mod:`campaign` (the experiments). The rospy nodes live in :mod:`nodes`.
"""
__version__ = "0.1.0"
