"""The pybullet stand-in for Gazebo + Husky: terrain worlds, robots, drive controller, sensors. ROS-free.

:mod:`terrain` and :mod:`drive` and :mod:`sensors` need only numpy; :mod:`world` needs pybullet.
"""
