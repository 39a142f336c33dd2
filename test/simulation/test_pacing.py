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


def test_ticks_fall_on_whole_nanosecond_periods_once_each():
    from dynamic_drive.simulation.pacing import TickCounter

    ticks = TickCounter(25.0)                      # 40 ms
    steps = [round(k * 1e9 / 240) for k in range(1, 241)]   # a second of 240 Hz physics steps, ns
    due = [t for t in steps if ticks.due(t)]
    assert len(due) == 25
    assert all(t >= (k + 1) * 40000000 - 1000 for k, t in enumerate(due))
    assert due[4] == 200000000                     # a step exactly on a period is that period's tick
    assert not ticks.due(due[-1])                  # once
    assert ticks.due(5 * 10 ** 9) and ticks.count == 125 and not ticks.due(5 * 10 ** 9 + 1)   # a jump: one tick
    assert TickCounter(25.0).due(40000000 - 999)   # 1 us of slack for a stamp that went through a float
