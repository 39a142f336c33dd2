# control2 gains that control.launch does not expose as args (units: see README, Parameters).
max_recovery_heading: 0.35
max_angular_accel: 4.0
kp: 1.5
ki: 0.3
kd: 0.05
integral_limit: 0.5
k_cross: 1.0
k_soft: 0.3
k_heading: 2.0
ki_cross: 0.1
k_roll: 0.3
