# A synthetic stand-in for the thesis's agriculture world, made from its words before Clearpath's mesh was at
# hand; kept as extra terrain. The thesis's own world is agriculture.yaml.
# Slight slopes: thesis section 5.1.4 (Tables 3 and 7). location2 starts at (57.00, 13.00) heading +y
# (yaw 1.5786 rad) and drives about 77.6 m, crossing the map's steepest parts.
name: synthetic_agriculture
description: farmland with gentle rolling slopes and shallow furrows
size: [44.0, 100.0]
center: [57.0, 53.0]
cell: 0.1
features:
  - {type: plane, grade_x: 0.015, grade_y: 0.01}
  - {type: hill, x: 62.0, y: 32.0, sigma_x: 7.0, sigma_y: 9.0, height: 1.6}
  - {type: hill, x: 51.0, y: 58.0, sigma_x: 8.0, sigma_y: 10.0, height: 2.0}
  - {type: hill, x: 61.0, y: 80.0, sigma_x: 6.0, sigma_y: 7.0, height: 1.2}
  - {type: ridge, x0: 57.0, y0: 45.0, angle: 0.35, sigma: 2.5, height: 0.15}
  - {type: roughness, amplitude: 0.01, wavelength: 3.0, seed: 11}
locations:
  location2: {x: 57.0039, y: 12.9985, yaw: 1.5786, distance: 77.6, direction: forward}
