"""The nodes' shared rospy helpers that hold logic of their own (nodes.common), without a ROS graph."""
from dynamic_drive.nodes.common import WARN_PERIOD, Throttle


def test_a_repeated_warning_is_due_first_then_once_a_period_and_again_when_the_clock_goes_back():
    throttle = Throttle()
    assert throttle.due(10.0)
    assert not throttle.due(10.0) and not throttle.due(10.0 + WARN_PERIOD - 1e-6)
    assert throttle.due(10.0 + WARN_PERIOD)
    assert not throttle.due(16.0)
    assert throttle.due(3.0)          # a bag looped, a simulation restarted
    assert not throttle.due(4.0) and throttle.due(8.0)
