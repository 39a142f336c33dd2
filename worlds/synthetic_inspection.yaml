# A synthetic stand-in for the thesis's inspection world, made from its words before Clearpath's meshes were
# at hand; kept as extra terrain. The thesis's own world is inspection.yaml.
# Steep slopes: thesis section 5.1.5 (Tables 4, 5, 8, 9).
# location3: flat start, slight slopes, then a steep final slope, about 41 m. The thesis drove it in reverse
#   (x falls from 15.98 to about -25 while yaw stays near 0).
# location4: average slopes all the way, about 39 m forward from (-23.07, -27.50) along yaw 0.04 rad.
name: synthetic_inspection
description: hilly inspection site with a steep embankment in the west
size: [62.0, 38.0]
center: [-5.0, -19.0]
cell: 0.1
features:
  - {type: plane, grade_x: 0.0, grade_y: 0.012}
  # location 3: gentle bumps in the middle, then the steep embankment at its west end
  - {type: hill, x: 0.0, y: -13.5, sigma_x: 5.0, sigma_y: 4.0, height: 0.5}
  - {type: hill, x: -32.0, y: -9.0, sigma_x: 7.5, sigma_y: 6.0, height: 3.6}
  # location 4: a wavy slope crossed all the way, with cross-slope from hills beside the track
  - {type: ridge, x0: -15.0, y0: -27.5, angle: 1.2, sigma: 3.0, height: 0.9}
  - {type: ridge, x0: -2.0, y0: -27.5, angle: 1.9, sigma: 3.5, height: 1.1}
  - {type: ridge, x0: 9.0, y0: -27.5, angle: 1.4, sigma: 2.5, height: 0.7}
  - {type: hill, x: -8.0, y: -33.0, sigma_x: 9.0, sigma_y: 4.0, height: 1.5}
  - {type: hill, x: 6.0, y: -21.0, sigma_x: 8.0, sigma_y: 3.5, height: 1.2}
  - {type: roughness, amplitude: 0.02, wavelength: 2.5, seed: 7}
locations:
  location3: {x: 15.98, y: -10.46, yaw: 0.0, distance: 41.0, direction: reverse}
  location4: {x: -23.07, y: -27.50, yaw: 0.04, distance: 39.0, direction: forward}
