# One control2 cycle, published on ~state every timer tick.
std_msgs/Header header
string mode              # thesis | pid | line | listing
string phase             # STRAIGHT | DEVIATION | RECOVERING | REALIGNING (thesis, listing) | TRACKING (pid, line) | PIVOTING (turning in place) | STOPPED | IDLE
string stop_reason       # why the command is zero when phase == STOPPED (empty otherwise)
float64 yaw_error        # rad, shortest signed yaw - yaw_initial, (-pi, pi]
float64 lateral_offset   # m, estimated offset from the intended line, positive to the left of it
float64 distance         # m travelled along the intended line since the start
float64 linear           # m/s commanded (cmd_vel linear.x)
float64 angular          # rad/s commanded (cmd_vel angular.z)
