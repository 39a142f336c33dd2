"""The nodes' shared rospy helpers that hold logic of their own (nodes.common), without a ROS graph."""
import threading
import time

from dynamic_drive.nodes.common import WARN_PERIOD, LastWord, Throttle


def test_a_repeated_warning_is_due_first_then_once_a_period_and_again_when_the_clock_goes_back():
    throttle = Throttle()
    assert throttle.due(10.0)
    assert not throttle.due(10.0) and not throttle.due(10.0 + WARN_PERIOD - 1e-6)
    assert throttle.due(10.0 + WARN_PERIOD)
    assert not throttle.due(16.0)
    assert throttle.due(3.0)          # a bag looped, a simulation restarted
    assert not throttle.due(4.0) and throttle.due(8.0)


def test_the_last_word_is_last_even_when_a_tick_was_publishing_as_it_came():
    last_word, sent = LastWord(), []
    publishing = threading.Event()

    def slow_tick():
        publishing.set()
        time.sleep(0.2)   # the tick's messages still going out when the node is stopped
        sent.append("tick")

    tick = threading.Thread(target=last_word.send, args=(slow_tick,))
    tick.start()
    assert publishing.wait(5.0)
    last_word.say(lambda: sent.append("zero"))   # waits for the tick's publishing to end
    tick.join()
    assert not last_word.send(lambda: sent.append("late tick"))
    assert sent == ["tick", "zero"]
