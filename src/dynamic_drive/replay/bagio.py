"""Bags <-> replay Events: ROS 1 bags written and read with ``rosbags`` (no master, no rospy).

Each connection carries genpy's full message definition and md5, so what is written is what rosbag, rostopic
and ``rosbag check`` expect. The messages themselves are packed with :mod:`struct` in ROS 1's layout (the
tests check every kind byte for byte against genpy's ``serialize``): a replay writes tens of thousands of them.
"""
import io
import os
import struct
from typing import Callable, Dict, Iterable, List, Tuple, Type

import genpy
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import Odometry
from rosbags.rosbag1 import Reader
from sensor_msgs.msg import Imu
from std_msgs.msg import Bool, Float64
from tf2_msgs.msg import TFMessage

from dynamic_drive.geometry import GRAVITY
from dynamic_drive.msg import ControllerState, EulerAngles
from dynamic_drive.replay.bag1 import Bag1Writer
from dynamic_drive.replay.events import Event

# kind -> (topic, message class)
TOPICS: Dict[str, Tuple[str, Type[genpy.Message]]] = {
    "imu": ("/imu/data", Imu),
    "cmd_vel": ("/cmd_vel", Twist),
    "euler": ("/euler_angles", EulerAngles),
    "state": ("/control2/state", ControllerState),
    "yaw_initial": ("/yaw_initial", Float64),
    "odom": ("/odometry/ground_truth", Odometry),
    "e_stop": ("/e_stop", Bool),
    "tf_static": ("/tf_static", TFMessage),
}
KIND_OF_TOPIC = {topic: kind for kind, (topic, _) in TOPICS.items()}
LATCHED = ("yaw_initial", "tf_static")   # published latched by the nodes (and so recorded)
DEFAULT_FRAMES = {"imu": "imu_link", "euler": "base_link", "odom": "world"}

_U32 = struct.Struct("<I")
_HEADER = struct.Struct("<III")
_D = {n: struct.Struct("<" + "d" * n) for n in (1, 3, 5, 6, 7, 13)}
_ZEROS = {n: bytes(8 * n) for n in (3, 9, 36)}


def _event_stamp(event: Event) -> Tuple[int, int]:
    """(secs, nsecs) of an event's header stamp: its stamp, else its receive time (exact where known, else the
    seconds rounded to ns)."""
    nanoseconds = event.stamp_ns
    if nanoseconds is None:
        if event.stamp is None and event.time_ns is not None:
            nanoseconds = event.time_ns
        else:
            seconds = event.time if event.stamp is None else event.stamp
            nanoseconds = int(round(seconds * 1e9)) if seconds > 0.0 else 0
    return divmod(nanoseconds, 1000000000)


_STRINGS: Dict[str, bytes] = {}   # the few strings a run repeats (frames, phases, stop reasons), serialised


def _string(text: str) -> bytes:
    data = _STRINGS.get(text)
    if data is None:
        encoded = text.encode("utf-8")
        data = _U32.pack(len(encoded)) + encoded
        if len(_STRINGS) < 1000:
            _STRINGS[text] = data
    return data


def _header(event: Event, frame: str) -> bytes:
    secs, nsecs = _event_stamp(event)
    return _HEADER.pack(0, secs, nsecs) + _string(frame)


def _imu(event: Event) -> bytes:
    v = event.values
    cov = (v[4], 0.0, 0.0, 0.0, v[4], 0.0, 0.0, 0.0, v[4]) if v[4] != -1.0 else (-1.0,) + (0.0,) * 8
    return b"".join((_header(event, event.frame or DEFAULT_FRAMES["imu"]), _D[13].pack(*v[:4], *cov),
                     _ZEROS[3], _ZEROS[9], _D[3].pack(0.0, 0.0, GRAVITY), _ZEROS[9]))


def _euler(event: Event) -> bytes:
    return _header(event, event.frame or DEFAULT_FRAMES["euler"]) + _D[3].pack(*event.values)


def _state(event: Event, mode: bytes) -> bytes:
    """``mode``: ControllerState.mode, serialised (_string)."""
    linear, angular, yaw_error, lateral, distance = event.values
    return b"".join((_header(event, ""), mode, _string(event.text), _string(event.reason),
                     _D[5].pack(yaw_error, lateral, distance, linear, angular)))


def _cmd_vel(event: Event) -> bytes:
    return _D[6].pack(event.values[0], 0.0, 0.0, 0.0, 0.0, event.values[1])


def _odom(event: Event) -> bytes:
    x, y = event.values[:2]
    return b"".join((_header(event, event.frame or DEFAULT_FRAMES["odom"]), _string("base_link"),
                     _D[7].pack(x, y, 0.0, 0.0, 0.0, 0.0, 1.0), _ZEROS[36], _ZEROS[3], _ZEROS[3], _ZEROS[36]))


def _tf_static(event: Event) -> bytes:
    transform = TransformStamped()
    transform.header.stamp = genpy.Time(*_event_stamp(event))
    transform.header.frame_id, transform.child_frame_id = event.text, event.frame
    t, r = transform.transform.translation, transform.transform.rotation
    t.x, t.y, t.z, r.x, r.y, r.z, r.w = event.values
    buffer = io.BytesIO()
    TFMessage([transform]).serialize(buffer)
    return buffer.getvalue()


def serialize(event: Event, mode: str = "replay") -> bytes:
    """The ROS 1 serialisation of an Event's message (header stamp: the event's stamp, else its time;
    ``mode``: ControllerState.mode of a state event)."""
    if event.kind == "state":
        return _state(event, _string(mode))
    packer = _PACKERS.get(event.kind)
    if packer is None:
        raise ValueError("unknown event kind " + event.kind)
    return packer(event)


_PACKERS: Dict[str, Callable[[Event], bytes]] = {
    "imu": _imu, "euler": _euler, "cmd_vel": _cmd_vel, "odom": _odom, "tf_static": _tf_static,
    "yaw_initial": lambda e: _D[1].pack(e.values[0]), "e_stop": lambda e: b"\x01" if e.values[0] else b"\x00",
}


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
        return Event(time, kind, (msg.roll, msg.pitch, msg.yaw), stamp=msg.header.stamp.to_sec(),
                     frame=msg.header.frame_id)
    if kind == "state":
        return Event(time, kind, (msg.linear, msg.angular, msg.yaw_error, msg.lateral_offset, msg.distance),
                     msg.phase, reason=msg.stop_reason)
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
        self._mode = _string(mode)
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
        data = _state(event, self._mode) if event.kind == "state" else _PACKERS[event.kind](event)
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
    with Reader(path) as reader:
        connections = [c for c in (reader.connections.values() if isinstance(reader.connections, dict)
                                   else reader.connections) if c.topic in wanted]
        for connection, timestamp, raw in reader.messages(connections=connections):
            kind = KIND_OF_TOPIC[connection.topic]
            msg = TOPICS[kind][1]().deserialize(raw)
            event = from_message(kind, msg, timestamp / 1e9)
            event.time_ns = timestamp
            events.append(event)
    return events
