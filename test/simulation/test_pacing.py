"""The simulator's pacing (simulation.pacing)."""


from dynamic_drive.simulation.pacing import InputPacer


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
    import pytest

    from dynamic_drive.simulation.pacing import end_on_stop_reasons

    assert end_on_stop_reasons("") == frozenset()
    assert end_on_stop_reasons(" distance_reached, tilt ,") == {"distance_reached", "tilt"}
    with pytest.raises(ValueError, match=r"~end_on_stop = 'distance_reached,arrived': arrived is not a stop reason"):
        end_on_stop_reasons("distance_reached,arrived")
