"""Recordings replayed through the cores: a user's bag (``replay_bag``) and the golden bags of the tests.

:mod:`bagread` (a robot's ROS 1 or ROS 2 bag as the nodes' inputs), :mod:`offline` (the cores run on them as
the nodes would run, outputs and summary), :mod:`compare` (how two runs' outputs differ), :mod:`cli` (the
``replay_bag`` command), :mod:`plot` (replay.png), :mod:`bag1` (ROS 1 bags read and written directly),
:mod:`bagio` (Events <-> ROS 1 bags with ROS's message definitions), :mod:`events` (a run as plain numbers),
:mod:`golden` (the golden bags, made from the simulator in lockstep).
"""
