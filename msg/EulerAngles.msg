# Orientation of the robot (header.frame_id: euler_angles' ~base_frame, the IMU's orientation turned into it by
# its mount on /tf_static) as Euler angles, REP-103, radians; stamped with the IMU message it came from.
# Same convention as tf.transformations.euler_from_quaternion(q, axes='sxyz'): static X-Y-Z, i.e.
# R = Rz(yaw) * Ry(pitch) * Rx(roll). yaw is in [-pi, pi]; it is snapped to yaw_initial inside the
# deadband and held at yaw_initial while the robot is commanded to stand still (see euler_angles node).
std_msgs/Header header
float64 roll
float64 pitch
float64 yaw
