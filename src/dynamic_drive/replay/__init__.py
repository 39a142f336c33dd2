"""Recordings replayed through the cores: a user's bag (``replay_bag``) and the golden bags of the tests.

:mod:`robot_inputs` (a robot's ROS 1 or ROS 2 bag as the nodes' inputs), :mod:`offline` (the cores run on them
as the nodes would run, outputs and summary), :mod:`compare` (how two runs' outputs differ), :mod:`cli` (the
``replay_bag`` command), :mod:`plot` (replay.png), :mod:`ros1_bag` (the ROS 1 bag format, read and written),
:mod:`wire` (the messages' bytes, ROS 1 and CDR), :mod:`event_bags` (Events in ROS 1 bags: outputs.bag and the
golden bags), :mod:`events` (a run as plain numbers), :mod:`golden` (the golden bags, made from the simulator
in lockstep).
"""
