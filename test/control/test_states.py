"""The phases and stop reasons are declared once (control.states): the .msg and .action comments list them."""
import pathlib
import re

from dynamic_drive.control import states

PACKAGE = pathlib.Path(__file__).resolve().parents[2]


def _comment_words(path: str, field: str) -> set:
    for line in (PACKAGE / path).read_text().splitlines():
        if re.match(r"string {}\s".format(field), line):
            return set(re.findall(r"[A-Za-z_]+", line.split("#", 1)[1]))
    raise AssertionError("{} has no string {} field".format(path, field))


def test_controller_state_msg_lists_every_phase():
    words = _comment_words("msg/ControllerState.msg", "phase")
    assert set(states.PHASES) == {word for word in words if word.isupper()}


def test_drive_straight_action_lists_every_stop_reason():
    assert set(states.STOP_REASONS) == _comment_words("action/DriveStraight.action", "stop_reason")


def test_the_replay_plot_draws_the_same_phases():
    from dynamic_drive.replay import plot

    assert plot.PHASES is states.PHASES
