"""The three private ROS 1 internals the nodes lean on, each for a reason written where it is used: these
fail when a ROS release changes one, before a node misbehaves with it."""
import inspect

import pytest


@pytest.mark.ros
def test_roslib_still_keeps_the_manifests_it_loaded_in_bootstrapped():
    # control2 marks dynamic_reconfigure's manifest loaded, so that dynamic_reconfigure.server's
    # roslib.load_manifest (a rosbuild relic) does not run rosdep at every start.
    import roslib.launcher

    assert isinstance(roslib.launcher._bootstrapped, list)
    assert "_bootstrapped" in inspect.getsource(roslib.launcher.load_manifest)


@pytest.mark.ros
def test_rospy_still_asks_is_use_simtime_whether_to_follow_clock():
    # pybullet_sim is the clock: it replaces this function so that rospy does not subscribe it to its own /clock.
    import rospy.impl.simtime

    assert callable(rospy.impl.simtime._is_use_simtime)
    assert "_is_use_simtime()" in inspect.getsource(rospy.impl.simtime.init_simtime)


@pytest.mark.ros
def test_an_anymsg_still_keeps_its_serialised_bytes_in_buff():
    # pybullet_sim reads a synchronised topic's header stamp from the raw bytes of an AnyMsg subscription.
    import struct

    import rospy

    message = rospy.AnyMsg()
    raw = struct.pack("<III", 7, 12, 500000000) + b"rest"
    message.deserialize(raw)
    assert message._buff == raw
    assert struct.unpack_from("<II", message._buff, 4) == (12, 500000000)
