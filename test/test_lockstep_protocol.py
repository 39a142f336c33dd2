"""The lockstep handshake's schedule and bookkeeping (dynamic_drive.lockstep)."""
from dynamic_drive.lockstep import FixSchedule, StampedCommands, TickCounter


def test_ticks_fall_on_whole_nanosecond_periods_once_each():
    ticks = TickCounter(25.0)                      # 40 ms
    steps = [round(k * 1e9 / 240) for k in range(1, 241)]   # a second of 240 Hz physics steps, ns
    due = [t for t in steps if ticks.due(t)]
    assert len(due) == 25
    assert all(t >= (k + 1) * 40000000 - 1000 for k, t in enumerate(due))
    assert due[4] == 200000000                     # a step exactly on a period is that period's tick
    assert not ticks.due(due[-1])                  # once
    assert ticks.due(5 * 10 ** 9) and ticks.count == 125 and not ticks.due(5 * 10 ** 9 + 1)   # a jump: one tick
    assert TickCounter(25.0).due(40000000 - 999)   # 1 us of slack for a stamp that went through a float


def test_the_simulator_takes_the_command_of_its_tick_and_not_an_older_one():
    commands = StampedCommands()
    assert not commands.any_heard()
    commands.heard(0, (0.0, 0.0))                  # the driving node's hello
    assert commands.any_heard() and commands.take(40000000) is None   # tick 1's has not come
    commands.heard(40000000 - 999, (0.5, 0.1))     # tick 1's, its stamp through a float
    commands.heard(80000000, (0.5, 0.2))           # tick 2's, already there
    assert commands.take(40000000) == (0.5, 0.1)   # its own, not the hello, not the next
    assert commands.take(80000000) == (0.5, 0.2)
    assert commands.take(120000000) is None        # every older one is no stand-in


def test_a_tick_takes_exactly_the_fixes_the_simulator_had_sent_by_then():
    schedule = FixSchedule()
    schedule.received("a")
    assert not schedule.ready(40000000)            # its count has not come: wait
    schedule.sent(40000000, 2)
    assert not schedule.ready(40000000)            # one of its two fixes is still on its way
    schedule.received("b")
    schedule.received("c")                         # sent after the tick: the next one's
    assert schedule.ready(40000000) and schedule.take(40000000) == ["a", "b"]
    schedule.sent(80000000, 3)
    assert schedule.ready(80000000) and schedule.take(80000000) == ["c"]
    assert schedule.take(120000000) == []          # no count: what has arrived (nothing)
