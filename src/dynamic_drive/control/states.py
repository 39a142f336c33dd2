"""The words control2 reports: a tick's phase (ControllerState.phase), why it stopped (ControllerState.stop_reason,
DriveStraight's result) and a drive's state (diagnostics). msg/ControllerState.msg and action/DriveStraight.action
list these in their comments (test/control/test_states.py checks that they match)."""

# Phases of a tick. thesis and listing modes: STRAIGHT (on heading), DEVIATION (heading off, turning back),
# RECOVERING (turning towards the line), REALIGNING (thesis: turning back to yaw_initial once near the line);
# pid and line modes: TRACKING. Turning in place to a heading (a PIVOT drive, any mode): PIVOTING. A zero Twist:
# STOPPED. Idle (no drive): IDLE.
STRAIGHT = "STRAIGHT"
DEVIATION = "DEVIATION"
RECOVERING = "RECOVERING"
REALIGNING = "REALIGNING"
TRACKING = "TRACKING"
PIVOTING = "PIVOTING"
STOPPED = "STOPPED"
IDLE = "IDLE"
PHASES = (IDLE, STOPPED, STRAIGHT, DEVIATION, RECOVERING, REALIGNING, TRACKING, PIVOTING)

# Why a tick's command is a zero Twist, or why a drive ended.
DISTANCE_REACHED = "distance_reached"
HEADING_REACHED = "heading_reached"   # a PIVOT drive is within ~pivot_tolerance of its heading
E_STOP = "e_stop"
TILT = "tilt"                # |roll| or |pitch| beyond ~max_roll / ~max_pitch (control.tilt)
NO_YAW_INITIAL = "no_yaw_initial"
EULER_ANGLES_STALE = "euler_angles_stale"
ODOM_STALE = "odom_stale"
GNSS_STALE = "gnss_stale"    # pose_source gnss: no accepted fix for sensor_timeout
SPEED_ZERO = "speed_zero"
CANCELLED = "cancelled"      # the goal was cancelled
DISABLED = "disabled"        # ~enable false
PREEMPTED = "preempted"      # a new goal or ~enable replaced it
STOP_REASONS = (DISTANCE_REACHED, HEADING_REACHED, E_STOP, TILT, NO_YAW_INITIAL, EULER_ANGLES_STALE, ODOM_STALE,
                GNSS_STALE, SPEED_ZERO, CANCELLED, DISABLED, PREEMPTED)

# A drive's states: IDLE (none; silent), DRIVING, HOLDING (zero Twists for ~stop_hold after a stop). With
# ~autostart the controller is always DRIVING.
DRIVING = "DRIVING"
HOLDING = "HOLDING"
DRIVE_STATES = (IDLE, DRIVING, HOLDING)
