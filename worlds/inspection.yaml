# Clearpath's inspection world as the thesis ran it (cpr_inspection_gazebo at commit 417815e, BSD-3:
# LICENSE.clearpath.txt): both collision meshes Gazebo loaded, at the origin, unrotated, scale 1, converted by
# tools/convert_worlds.py into inspection.npz. Start poses: the mean over the six columns of the thesis's
# Tables 4 and 5 (the campaign's --thesis grid uses each column's own).
# location3: a flat start, slight slopes, then the steep climb at its west end; driven in reverse (x falls
#   from 15.98 to about -25 while yaw stays near 0, Tables 4 and 8).
# location4: average slopes all the way, about 39 m forward along yaw 0.04 rad (Tables 5 and 9).
name: inspection
description: Clearpath's inspection site (hills, a steep embankment, a pond)
mesh: inspection.npz
# physics: inspection_world.world's <physics>: ODE quick, 50 iterations, SOR 0.5, step 0.002 s.
physics: {step_size: 0.002, iterations: 50, sor: 0.5}
locations:
  location3: {x: 15.9784, y: -10.4597, yaw: -0.030255, distance: 41.0, direction: reverse}
  location4: {x: -23.0647, y: -27.5009, yaw: 0.040873, distance: 39.0, direction: forward}
