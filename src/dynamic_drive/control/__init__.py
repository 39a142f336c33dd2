"""control2's ROS-free core: :mod:`.controller` (StraightLineController: inputs, progress along the line,
output shaping), :mod:`.laws` (one class per control law: thesis, pid, line, listing), :mod:`.drive` (a drive's
requests and lifecycle), :mod:`.states` (phases and stop reasons), :mod:`.config` (its parameters)."""
