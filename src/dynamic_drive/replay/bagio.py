"""Bags <-> replay Events: ROS 1 bags written and read with ``rosbags`` (no master, no rospy), messages
(de)serialised by ROS's own generated classes, so what is written is exactly what rosbag/rostopic expect:
the connection carries genpy's full message definition and md5 (``rosbag check``: no migration needed).
"""
import io
import os
from typing import Dict, Iterable, List, Tuple, Type

import genpy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosbags.rosbag1 import Reader, Writer
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64

from dynamic_drive.msg import ControllerState, EulerAngles
from dynamic_drive.replay.events import Event

# kind -> (topic, message class)
TOPICS: Dict[str, Tuple[str, Type[genpy.Message]]] = {
    "imu": ("/imu/data", Imu),
    "cmd_vel": ("/cmd_vel", Twist),
    "euler": ("/euler_angles", EulerAngles),
    "state": ("/control2/state", ControllerState),
    "yaw_initial": ("/yaw_initial", Float64),
    "odom": ("/odometry/ground_truth", Odometry),
}
KIND_OF_TOPIC = {topic: kind for kind, (topic, _) in TOPICS.items()}


def to_message(event: Event) -> genpy.Message:
    """The ROS message of an Event (header stamps = event.stamp, else event.time)."""
    seconds = event.time if event.stamp is None else event.stamp
    stamp = genpy.Time.from_sec(seconds) if seconds >= 0 else genpy.Time()
    v = event.values
    if event.kind == "imu":
        msg = Imu()
        msg.header.stamp, msg.header.frame_id = stamp, "imu_link"
        msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = v[:4]
        msg.orientation_covariance = [v[4], 0, 0, 0, v[4], 0, 0, 0, v[4]] if v[4] != -1.0 else [-1.0] + [0.0] * 8
        msg.linear_acceleration.z = 9.80665
        return msg
    if event.kind == "cmd_vel":
        msg = Twist()
        msg.linear.x, msg.angular.z = v
        return msg
    if event.kind == "euler":
        msg = EulerAngles()
        msg.header.stamp, msg.header.frame_id = stamp, "imu_link"
        msg.roll, msg.pitch, msg.yaw = v
        return msg
    if event.kind == "state":
        msg = ControllerState()
        msg.header.stamp = stamp
        msg.linear, msg.angular, msg.yaw_error, msg.lateral_offset, msg.distance = v
        msg.phase = event.text
        msg.mode = "replay"
        return msg
    if event.kind == "yaw_initial":
        return Float64(v[0])
    if event.kind == "odom":
        msg = Odometry()
        msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, "world", "base_link"
        msg.pose.pose.position.x, msg.pose.pose.position.y = v
        msg.pose.pose.orientation.w = 1.0
        return msg
    raise ValueError("unknown event kind " + event.kind)


def from_message(kind: str, msg: genpy.Message, time: float) -> Event:
    """The Event of a ROS message received at ``time`` (s)."""
    if kind == "imu":
        o = msg.orientation
        stamp = msg.header.stamp.to_sec()
        return Event(time, kind, (o.x, o.y, o.z, o.w, msg.orientation_covariance[0]),
                     stamp=None if abs(stamp - time) < 1e-6 else stamp)
    if kind == "cmd_vel":
        return Event(time, kind, (msg.linear.x, msg.angular.z))
    if kind == "euler":
        return Event(time, kind, (msg.roll, msg.pitch, msg.yaw))
    if kind == "state":
        return Event(time, kind, (msg.linear, msg.angular, msg.yaw_error, msg.lateral_offset, msg.distance),
                     msg.phase)
    if kind == "yaw_initial":
        return Event(time, kind, (msg.data,))
    if kind == "odom":
        p = msg.pose.pose.position
        return Event(time, kind, (p.x, p.y))
    raise ValueError("unknown event kind " + kind)


def write_events(path: str, events: Iterable[Event]) -> int:
    """Write events as a ROS 1 bag (receive time = event time). Returns the number of messages.

    The bag is written next to ``path`` under a temporary name and renamed when complete: an interrupted
    write never leaves a half-written bag at ``path``.
    """
    partial = path + ".partial"
    if os.path.exists(partial):
        os.remove(partial)   # rosbags' Writer refuses an existing file
    count = 0
    with Writer(partial) as writer:
        connections = {}
        for event in sorted(events, key=lambda e: e.time):
            topic, cls = TOPICS[event.kind]
            if topic not in connections:
                latching = 1 if event.kind == "yaw_initial" else None
                package, name = cls._type.split("/")
                # rosbags names types the ROS 2 way (pkg/msg/Name) and writes them back as pkg/Name.
                connections[topic] = writer.add_connection(topic, package + "/msg/" + name, msgdef=cls._full_text,
                                                           md5sum=cls._md5sum, latching=latching)
            msg = to_message(event)
            buffer = io.BytesIO()
            msg.serialize(buffer)
            writer.write(connections[topic], max(0, int(round(event.time * 1e9))), buffer.getvalue())
            count += 1
    os.replace(partial, path)
    return count


def read_events(path: str, kinds: Iterable[str] = tuple(TOPICS)) -> List[Event]:
    """Events of the known topics in a bag, in bag order, timed by receive time."""
    wanted = {TOPICS[k][0] for k in kinds}
    events: List[Event] = []
    with Reader(path) as reader:
        connections = [c for c in (reader.connections.values() if isinstance(reader.connections, dict)
                                   else reader.connections) if c.topic in wanted]
        for connection, timestamp, raw in reader.messages(connections=connections):
            kind = KIND_OF_TOPIC[connection.topic]
            msg = TOPICS[kind][1]().deserialize(raw)
            events.append(from_message(kind, msg, timestamp * 1e-9))
    return events

