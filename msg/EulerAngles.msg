# Orientation of the IMU frame (header.frame_id) as Euler angles, REP-103, radians.
# Same convention as tf.transformations.euler_from_quaternion(q, axes='sxyz'): static X-Y-Z, i.e.
# R = Rz(yaw) * Ry(pitch) * Rx(roll). yaw is in [-pi, pi]; it is snapped to yaw_initial inside the
# deadband and held at yaw_initial while the robot is commanded to stand still (see euler_angles node).
std_msgs/Header header
float64 roll
float64 pitch
float64 yaw
