"""control2's ROS-free core: :mod:`.controller` (StraightLineController: one tick, the stop reasons' order),
:mod:`.laws` (one class per control law: thesis, pid, line, listing), :mod:`.shaping` (every law's output
limits), :mod:`.line_progress` (the driven line, distance and offset), :mod:`.drive` (a drive's requests and
lifecycle), :mod:`.inputs`, :mod:`.position` and :mod:`.gnss_pose` (the inputs and their freshness, the position
from odometry or GNSS), :mod:`.tilt`, :mod:`.slip`, :mod:`.speed_policy`, :mod:`.diagnosis`, :mod:`.states`
(phases and stop reasons), :mod:`.config` (its parameters)."""
