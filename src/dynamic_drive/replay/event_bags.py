"""Events in ROS 1 bags: what a replay writes (outputs.bag) and what the golden bags hold, written and read
back by :mod:`.ros1_bag` (no master, no rospy).

Each connection carries genpy's full message definition and md5, so what is written is what rosbag, rostopic
and ``rosbag check`` expect; the messages are encoded by :mod:`.wire` (byte for byte genpy's).
"""
import os
from typing import Dict, Iterable, List, Tuple, Type

import genpy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu
from std_msgs.msg import Bool, Float64
from tf2_msgs.msg import TFMessage

from dynamic_drive.msg import ControllerState, EulerAngles, SlipEstimate
from dynamic_drive.replay import wire
from dynamic_drive.replay.events import Event
from dynamic_drive.replay.ros1_bag import Bag1Reader, Bag1Writer

# kind -> (topic, message class)
TOPICS: Dict[str, Tuple[str, Type[genpy.Message]]] = {
    "imu": ("/imu/data", Imu),
    "cmd_vel": ("/cmd_vel", Twist),
    "euler": ("/euler_angles", EulerAngles),
    "state": ("/control2/state", ControllerState),
    "slip": ("/control2/slip", SlipEstimate),
    "yaw_initial": ("/yaw_initial", Float64),
    "odom": ("/odometry/ground_truth", Odometry),
    "e_stop": ("/e_stop", Bool),
    "tf_static": ("/tf_static", TFMessage),
}
KIND_OF_TOPIC = {topic: kind for kind, (topic, _) in TOPICS.items()}
LATCHED = ("yaw_initial", "tf_static")   # published latched by the nodes (and so recorded)


def from_message(kind: str, msg: genpy.Message, time: float) -> Event:
    """The Event of a ROS message received at ``time`` (s)."""
    if kind == "imu":
        o = msg.orientation
        stamp = msg.header.stamp.to_sec()
        return Event(time, kind, (o.x, o.y, o.z, o.w, msg.orientation_covariance[0]),
                     stamp=None if abs(stamp - time) < 1e-6 else stamp, frame=msg.header.frame_id)
    if kind == "cmd_vel":
        return Event(time, kind, (msg.linear.x, msg.angular.z))
    if kind == "euler":
        # An older euler_angles' recording has no yaw_measured: its yaw (the held one) is all there is.
        return Event(time, kind, (msg.roll, msg.pitch, msg.yaw, getattr(msg, "yaw_measured", msg.yaw)),
                     stamp=msg.header.stamp.to_sec(), frame=msg.header.frame_id)
    if kind == "state":
        return Event(time, kind, (msg.linear, msg.angular, msg.yaw_error, msg.lateral_offset, msg.distance),
                     msg.phase, reason=msg.stop_reason)
    if kind == "slip":
        return Event(time, kind, (msg.lateral_velocity, msg.slip_angle, msg.longitudinal_slip,
                                  1.0 if msg.valid else 0.0), msg.source, stamp=msg.header.stamp.to_sec(),
                     frame=msg.header.frame_id)
    if kind == "yaw_initial":
        return Event(time, kind, (msg.data,))
    if kind == "odom":
        p = msg.pose.pose.position
        return Event(time, kind, (p.x, p.y), frame=msg.header.frame_id)
    if kind == "e_stop":
        return Event(time, kind, (1.0 if msg.data else 0.0,))
    if kind == "tf_static":
        transform = msg.transforms[0]
        t, r = transform.transform.translation, transform.transform.rotation
        return Event(time, kind, (t.x, t.y, t.z, r.x, r.y, r.z, r.w), transform.header.frame_id,
                     frame=transform.child_frame_id)
    raise ValueError("unknown event kind " + kind)


class EventWriter:
    """A ROS 1 bag written event by event (receive time = the event's), under a temporary name renamed to
    ``path`` by :meth:`close`: an interrupted write never leaves a half-written bag at ``path``.
    ``mode`` is ControllerState.mode; ``compress``: bz2 chunks."""

    def __init__(self, path: str, mode: str = "replay", compress: bool = False) -> None:
        self.path = path
        self.partial = path + ".partial"
        self.mode = mode
        self._mode = wire.encoded_string(mode)
        self.count = 0
        self._writer = Bag1Writer(self.partial, compress)
        self._connections: Dict[str, int] = {}

    def write(self, event: Event) -> None:
        connection = self._connections.get(event.kind)
        if connection is None:
            topic, cls = TOPICS[event.kind]
            connection = self._writer.add_connection(topic, cls._type, cls._full_text, cls._md5sum,
                                                     event.kind in LATCHED)
            self._connections[event.kind] = connection
        time_ns = event.time_ns if event.time_ns is not None else max(0, int(round(event.time * 1e9)))
        data = wire.encode_state(event, self._mode) if event.kind == "state" else wire.ENCODERS[event.kind](event)
        self._writer.write(connection, time_ns, data)
        self.count += 1

    def close(self) -> None:
        """Finish the bag and move it into place."""
        self._writer.close()
        os.replace(self.partial, self.path)

    def abort(self) -> None:
        """Drop the partial bag."""
        try:
            self._writer.abort()
        finally:
            if os.path.exists(self.partial):
                os.remove(self.partial)


def write_events(path: str, events: Iterable[Event], compress: bool = False) -> int:
    """Write events as a ROS 1 bag, in time order (atomically, see EventWriter). Returns the number of
    messages."""
    writer = EventWriter(path, compress=compress)
    try:
        for event in sorted(events, key=lambda e: e.time):
            writer.write(event)
    except BaseException:
        writer.abort()
        raise
    writer.close()
    return writer.count


def read_events(path: str, kinds: Iterable[str] = tuple(TOPICS)) -> List[Event]:
    """Events of the known topics in a bag, in bag order, timed by receive time."""
    wanted = {TOPICS[k][0] for k in kinds}
    events: List[Event] = []
    with Bag1Reader(path) as reader:
        topics = {c.id: c.topic for c in reader.connections if c.topic in wanted}
        for connection, timestamp, raw in reader.messages(list(topics)):
            kind = KIND_OF_TOPIC[topics[connection]]
            msg = TOPICS[kind][1]().deserialize(raw)
            event = from_message(kind, msg, timestamp / 1e9)
            event.time_ns = timestamp
            events.append(event)
    return events
