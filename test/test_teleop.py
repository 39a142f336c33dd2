"""The Teleop core (teleop): a constant command until its duration or distance."""
import math

from dynamic_drive import params
from dynamic_drive.teleop import DRIVERS, TELEOP, ConstantCommand, TeleopConfig


def test_drives_until_the_duration_then_stops_and_restarts_when_the_clock_jumps_back():
    core = ConstantCommand(params.load(TeleopConfig, {"speed": 0.5, "angular": 0.1, "duration": 2.0}))
    assert core.command(10.0) == (0.5, 0.1)
    assert core.command(11.9) == (0.5, 0.1)
    assert core.command(12.0) == (0.0, 0.0)
    assert core.command(3.0) == (0.5, 0.1)     # a bag loop or sim reset: a new start


def test_drives_until_the_distance_along_the_start_heading():
    core = ConstantCommand(params.load(TeleopConfig, {"speed": -0.3, "distance": 1.0}))
    core.on_odom(float("nan"), 0.0, 0.0)       # ignored: never becomes the start
    core.on_odom(2.0, 1.0, math.pi / 2)        # the start: heading +y
    core.on_odom(5.0, 1.9, 0.0)                # 0.9 m along +y (sideways motion does not count)
    assert core.command(0.0) == (-0.3, 0.0)
    core.on_odom(5.0, -0.5, 0.0)               # 1.5 m behind the start: reversing counts too
    assert core.command(0.1) == (0.0, 0.0)


def test_teleop_is_one_of_the_drivers_and_not_a_control_mode():
    assert DRIVERS[0] == TELEOP == "teleop" and len(set(DRIVERS)) == len(DRIVERS)
