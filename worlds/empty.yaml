# Flat ground: thesis section 5.1.3 (Table 2). location1: the origin facing +x, a 50 m run.
name: empty
description: flat ground, no slopes
size: [90.0, 30.0]
center: [30.0, 0.0]
cell: 0.1
features: []
# physics: Gazebo's empty.world (turtlebot3_gazebo's empty_world.launch): SDF's defaults, step 0.001 s,
# quick, 50 iterations, SOR 1.3.
physics: {step_size: 0.001, iterations: 50}
locations:
  location1: {x: 0.0, y: 0.0, yaw: 0.0, distance: 50.0, direction: forward}
