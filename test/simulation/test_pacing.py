"""The simulator's pacing (simulation.pacing)."""
import math

import pytest

from dynamic_drive.control.states import STOP_REASONS, STOPPED
from dynamic_drive.simulation.pacing import DriveStates, InputPacer, PacingConfig, RunEnd

STATES = DriveStates(STOPPED, STOP_REASONS)


def test_an_input_lags_once_it_is_more_than_max_lag_behind():
    pacer = InputPacer(max_lag=0.1)
    assert pacer.lagging(5.0) == []                  # never heard: nothing to wait for
    pacer.heard("euler_angles", 1.00)
    assert pacer.lagging(1.09) == []
    assert pacer.lagging(1.11) == ["euler_angles"]
    pacer.heard("euler_angles", 1.05)
    assert pacer.lagging(1.11) == []


def test_out_of_order_stamps_never_move_an_input_back():
    pacer = InputPacer(max_lag=0.1)
    pacer.heard("euler_angles", 2.0)
    pacer.heard("euler_angles", 1.0)
    assert pacer.lagging(2.05) == []


def test_a_given_up_input_is_not_waited_for_until_heard_again():
    pacer = InputPacer(max_lag=0.1)
    pacer.heard("cmd_vel", 0.0)
    pacer.heard("euler_angles", 0.95)
    assert pacer.lagging(1.0) == ["cmd_vel"]
    pacer.give_up(["cmd_vel"])
    assert pacer.lagging(1.0) == [] and pacer.given_up == {"cmd_vel": 1}
    assert pacer.unheard(["cmd_vel", "euler_angles", "odom"]) == ["odom"]   # given up is not unheard
    pacer.heard("cmd_vel", 1.0)
    assert pacer.lagging(1.2) == ["cmd_vel", "euler_angles"]


def test_pacing_off_never_waits():
    pacer = InputPacer(max_lag=0.0)
    pacer.heard("cmd_vel", 0.0)
    assert pacer.lagging(100.0) == []


def test_end_on_stop_takes_stop_reasons_and_names_itself_for_any_other_word():
    from dynamic_drive.simulation.pacing import end_on_stop_reasons

    assert end_on_stop_reasons("", STOP_REASONS) == frozenset()
    assert end_on_stop_reasons(" distance_reached, tilt ,", STOP_REASONS) == {"distance_reached", "tilt"}
    with pytest.raises(ValueError, match=r"~end_on_stop = 'distance_reached,arrived': arrived is not a stop reason"):
        end_on_stop_reasons("distance_reached,arrived", STOP_REASONS)


def test_a_run_ends_end_settle_after_it_is_end_distance_along_its_start_line():
    run = RunEnd(PacingConfig(end_distance=10.0, end_settle=2.0), (1.0, 1.0, math.pi / 2), STATES)   # heading north
    assert run.update(5.0, (1.0, 10.9)) is None and not run.over(5.0)     # 9.9 m along
    assert run.update(6.0, (3.0, 11.0)) == "10.0 m along the start line at t = 6.0 s"   # sideways does not count
    assert not run.over(7.9) and run.over(8.0)
    assert run.update(7.0, (1.0, 30.0)) is None and run.end_at == 8.0   # set once
    assert run.ending == "end_distance"


def test_a_run_ends_end_settle_after_the_drives_stamp_of_its_first_stop_for_a_listed_reason():
    run = RunEnd(PacingConfig(end_on_stop="distance_reached", end_settle=2.0), (0.0, 0.0, 0.0), STATES)
    run.drive_state(3.0, "STOPPED", "no_yaw_initial")      # not a listed reason
    run.drive_state(3.5, "TRACKING", "distance_reached")   # not a stop
    assert run.update(4.0) is None and not run.over(100.0)
    run.drive_state(10.0, "STOPPED", "distance_reached")
    run.drive_state(11.0, "STOPPED", "distance_reached")   # only the first counts
    # Heard late (at 10.5 s): the end is still 2 s after the stop's stamp, whenever its message arrived.
    assert run.update(10.5) == "the drive ended (distance_reached) at t = 10.00 s; stopping at t = 12.00 s"
    assert not run.over(11.99) and run.over(12.0) and run.ending == "drive_ended"
    late = RunEnd(PacingConfig(end_on_stop="distance_reached", end_settle=2.0), (0.0, 0.0, 0.0), STATES)
    late.drive_state(10.0, "STOPPED", "distance_reached")
    late.update(15.0)                                      # heard after its settle: ends now, never in the past
    assert late.end_at == 15.0


def test_duration_ends_a_run_first_and_cuts_a_settle_short():
    run = RunEnd(PacingConfig(duration=20.0, end_distance=1.0, end_settle=5.0), (0.0, 0.0, 0.0), STATES)
    assert run.update(19.0, (1.0, 0.0)) == "1.0 m along the start line at t = 19.0 s"
    assert not run.over(19.99)
    assert run.update(20.0, (1.0, 0.0)) == "duration 20.0 s reached" and run.over(20.0)
    assert run.ending == "duration"   # the end that came first in sim time, not the one settled first


def test_a_run_end_refuses_an_unknown_stop_reason_by_name():
    with pytest.raises(ValueError, match="~end_on_stop"):
        RunEnd(PacingConfig(end_on_stop="arrived"), (0.0, 0.0, 0.0), STATES)
