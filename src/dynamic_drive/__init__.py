"""dynamic_drive: keep a tracked or skid-steer robot on a straight line over rough, sloped terrain.

ROS-free cores (importable without rospy): :mod:`orientation` (euler_angles), :mod:`teleop`, :mod:`pipeline`,
:mod:`frames`, :mod:`geometry`, :mod:`markers`, :mod:`params`; the packages :mod:`control` (control2's core: its
laws, drives and states), :mod:`simulation` (the pybullet world, its robots, sensors and pacing), :mod:`replay`
(bags through the cores) and :mod:`campaign` (the experiments). The rospy nodes live in :mod:`nodes`.
"""
__version__ = "0.1.0"
