"""The thesis's chapter 5 campaign in the simulator, through the real ROS graph (``rosrun dynamic_drive
experiments``): :mod:`grid` (what runs), :mod:`graph` (a private ROS master per run, its processes),
:mod:`runner` (runs and reads back a run), :mod:`results` (summaries and their files), :mod:`montecarlo` (seeds
and their statistics), :mod:`thesis` (the thesis's tables and formulas), :mod:`validation` (ours against them),
:mod:`report`, :mod:`pose_report` and :mod:`policy_report` (tables and plots), :mod:`cli` (the command line).
The benchmarks (bench/) use the same graph helpers.
"""
