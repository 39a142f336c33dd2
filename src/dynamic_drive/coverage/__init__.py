"""Area coverage, ROS-free: a field (boundary and holes) planned as swaths and turns a skid-steer or tracked
robot can drive on a slope, and what a driven track covered of it. Built on shapely (1.7 and 1.8 as Debian and
Ubuntu ship it, 2.x as PyPI's wheels)."""
