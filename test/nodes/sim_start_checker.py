#!/usr/bin/env python3
"""rostest checker for sim_start.test: sim time waits for the subscribers; bad ~wait_for_subscribers is refused."""
import subprocess
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu


class SimHoldsStart(unittest.TestCase):
    def test_late_subscriber_sees_time_zero_then_time_runs(self):
        time.sleep(3.0)   # wall: flat out, the simulator would be tens of seconds in by now
        clock = rospy.wait_for_message("/clock", Clock, timeout=10.0)
        self.assertEqual(clock.clock.to_sec(), 0.0, "sim time ran before imu/data had its subscriber")
        stamps = []
        rospy.Subscriber("imu/data", Imu, lambda m: stamps.append(m.header.stamp.to_sec()), queue_size=100)
        deadline = time.monotonic() + 30.0
        while (not stamps or stamps[-1] <= 1.0) and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertTrue(stamps, "no imu/data")
        self.assertEqual(stamps[0], 0.0, "the first reading this subscriber got was not the start's")
        self.assertGreater(stamps[-1], 1.0, "sim time did not start once the subscriber was there")

    def test_bad_pacing_parameters_are_refused_naming_them(self):
        cases = ((["_wait_for_subscribers:=imu/data:2,cmd_vel:1"], "~wait_for_subscribers"),
                 (["_clock_rate:=5", "_max_lag:=0.1"], "~clock_rate"),
                 (["_physics_engine:=gazebo"], "~physics_engine"),
                 (["_physics_engine:=ode", "_gui:=true"], "~gui"),
                 # ODE's contacts cannot carry the Husky at 2000 Hz: refused while it settles, not sunk
                 (["_physics_engine:=ode", "_world:=agriculture", "_location:=location2", "_physics_rate:=2000"],
                  "physics_rate"))
        for index, (params, fragment) in enumerate(cases):
            proc = subprocess.run(["rosrun", "dynamic_drive", "pybullet_sim", "__name:=bad_sim_{}".format(index)]
                                  + params, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
            self.assertEqual(proc.returncode, 2, proc.stdout)
            self.assertIn(fragment, proc.stdout)
            self.assertIn("allowed", proc.stdout)

    def test_the_ode_physics_runs_a_husky_through_the_node(self):
        proc = subprocess.run(["rosrun", "dynamic_drive", "pybullet_sim", "__name:=ode_sim", "_physics_engine:=ode",
                               "_world:=inspection", "_location:=location3", "_duration:=2.0",
                               "_real_time_factor:=0.0"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              timeout=120)
        self.assertEqual(proc.returncode, 0, proc.stdout)
        self.assertIn("simulated", proc.stdout)


if __name__ == "__main__":
    rospy.init_node("sim_start_checker")
    rostest.rosrun("dynamic_drive", "sim_holds_start", SimHoldsStart)
