"""Runs as events, bags, and replays of them through the cores (the offline half of the bag regression tests).

:mod:`events` (a run as plain numbers), :mod:`bagio` (ROS 1 bags <-> events, with rosbags and ROS's message
classes), :mod:`compare` (replay through fresh cores, compare with the recording), :mod:`golden` (the golden
bags, made from the simulator in lockstep).
"""
