#!/usr/bin/env python3
"""Benchmark probe run inside a ROS graph by bench/run.py (not a node of the package).

``euler RATE SECONDS``: publish imu/data at RATE Hz (stamp = send time), receive euler_angles, print JSON
latencies. ``control RATE SECONDS``: publish euler_angles + yaw_initial at 100 Hz with step changes of yaw,
receive cmd_vel (control2 in pid mode), print JSON reaction latencies and cmd_vel inter-arrival times.
``stall RATE SECONDS``: euler_angles at RATE Hz that stops for 1 s every 2 s: time to control2's zero Twist.
"""
import json
import math
import sys
import threading
import time

import rospy
from geometry_msgs.msg import Twist
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64

from dynamic_drive.msg import EulerAngles

LOAD_START, LOAD_END = "LOAD_START", "LOAD_END"   # stdout lines around the load: bench/run.py's CPU window


def paced(rate, seconds, body):
    """Call body(k) at `rate` Hz for `seconds` (sleep-paced on the wall clock; this is the load generator),
    between a LOAD_START and a LOAD_END line on stdout."""
    period = 1.0 / rate
    print(LOAD_START, flush=True)
    start = time.perf_counter()
    k = 0
    while k < rate * seconds and not rospy.is_shutdown():
        body(k)
        k += 1
        delay = start + k * period - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
    print(LOAD_END, flush=True)
    return k


def controller_io(on_cmd):
    """Wire up to control2: latched yaw_initial 0, an euler_angles publisher (returned), cmd_vel -> on_cmd;
    returns once control2 is connected, after 1 s of warm-up."""
    yaw0 = rospy.Publisher("yaw_initial", Float64, queue_size=1, latch=True)
    pub = rospy.Publisher("euler_angles", EulerAngles, queue_size=100, tcp_nodelay=True)
    rospy.Subscriber("cmd_vel", Twist, on_cmd, queue_size=1000, tcp_nodelay=True)
    yaw0.publish(Float64(0.0))
    while pub.get_num_connections() == 0:
        time.sleep(0.05)
    time.sleep(1.0)
    return pub


def euler(rate, seconds):
    latencies = []
    lock = threading.Lock()

    def on_euler(msg):
        now = time.time()
        with lock:
            latencies.append(now - msg.header.stamp.to_sec())

    pub = rospy.Publisher("imu/data", Imu, queue_size=1000, tcp_nodelay=True)
    rospy.Subscriber("euler_angles", EulerAngles, on_euler, queue_size=10000, tcp_nodelay=True)
    while pub.get_num_connections() == 0:
        time.sleep(0.05)
    time.sleep(1.0)
    msg = Imu()
    msg.orientation.w = 1.0

    def send(k):
        yaw = 0.001 * math.sin(k / 50.0)
        msg.orientation.z, msg.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        msg.header.stamp = rospy.Time.from_sec(time.time())
        pub.publish(msg)

    sent = paced(rate, seconds, send)
    time.sleep(1.0)
    with lock:
        got = list(latencies)
    print(json.dumps({"sent": sent, "received": len(got), "latency_s": got}))


def control(rate, seconds):
    changes = {}     # send time of each yaw step, by its sign
    reactions = []
    arrivals = []
    state = {"target": 0.0, "last_angular": 0.0}
    lock = threading.Lock()

    def on_cmd(msg):
        now = time.perf_counter()
        with lock:
            arrivals.append(now)
            # pid: a yaw step to +0.05 drives the command down (and to -0.05 up); the first cmd_vel that
            # moves that way reflects the new yaw (the rate limit spreads the rest over later ticks).
            change = msg.angular.z - state["last_angular"]
            toward = change < -1e-9 if state["target"] > 0 else change > 1e-9
            if toward and state["target"] in changes:
                reactions.append(now - changes.pop(state["target"]))
            state["last_angular"] = msg.angular.z

    pub = controller_io(on_cmd)

    def send(k):
        if k % 50 == 25:                  # a step every 0.5 s, alternating sign
            with lock:
                state["target"] = 0.05 if (k // 50) % 2 == 0 else -0.05
                changes[state["target"]] = time.perf_counter()
        pub.publish(EulerAngles(yaw=state["target"]))

    paced(100.0, seconds, send)
    time.sleep(0.5)
    with lock:
        gaps = [b - a for a, b in zip(arrivals, arrivals[1:])]
        print(json.dumps({"reaction_s": reactions, "period_s": 1.0 / rate, "gaps_s": gaps}))


def stall(rate, seconds):
    """euler_angles at `rate` Hz that stops every 2 s for 1 s: time from the last message to a zero Twist."""
    zero_after = []
    state = {"stalled_at": None}
    lock = threading.Lock()

    def on_cmd(msg):
        now = time.perf_counter()
        with lock:
            if state["stalled_at"] is not None and msg.linear.x == 0.0:
                zero_after.append(now - state["stalled_at"])
                state["stalled_at"] = None

    pub = controller_io(on_cmd)
    cycles = int(seconds / 3.0)
    sent = {"last": None}

    def send(_k):
        pub.publish(EulerAngles(yaw=0.0))
        sent["last"] = time.perf_counter()

    for _ in range(cycles):
        paced(rate, 2.0, send)
        with lock:
            state["stalled_at"] = sent["last"]   # when the last message went out (paced() sleeps after it)
        time.sleep(1.0)
    print(json.dumps({"zero_after_s": zero_after, "cycles": cycles}))


if __name__ == "__main__":
    rospy.init_node("bench_probe", anonymous=True, disable_signals=True)
    {"euler": euler, "control": control, "stall": stall}[sys.argv[1]](float(sys.argv[2]), float(sys.argv[3]))
