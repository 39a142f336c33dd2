# Clearpath's agriculture world as the thesis ran it (cpr_agriculture_gazebo at commit 417815e, BSD-3:
# LICENSE.clearpath.txt): its collision mesh whole (ground, barn, solar panels, fences), at the origin,
# unrotated, scale 1, converted by tools/convert_worlds.py into agriculture.npz. Start pose: the mean over the
# six columns of the thesis's Table 3 (the campaign's --thesis grid uses each column's own).
# location2: from (57.00, 13.00) heading +y (yaw 1.5786 rad) about 77.5 m across the map's steepest parts.
name: agriculture
description: Clearpath's farm (gentle slopes, a barn, solar panels, fences)
mesh: agriculture.npz
# physics: actually_empty_world.world's <physics>: step 0.001 s (the solver's defaults: quick, 50 iterations, SOR 1.3).
physics: {step_size: 0.001, iterations: 50}
locations:
  location2: {x: 57.0039, y: 12.99845, yaw: 1.578636, distance: 77.5, direction: forward}
